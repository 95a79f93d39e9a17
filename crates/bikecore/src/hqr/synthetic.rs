//! Synthetic state spaces with the structure of the extended model, for tests and
//! benchmarks of the dense eigenvalue kernels (no physics: fixed pseudo-random couplings
//! of realistic size).

use crate::model::StateSpace;

/// Rear and front relaxation length of the synthetic tyre rows, in m
/// (`sigma_gamma = 0.1 sigma_alpha`).
pub const SIGMA_ALPHA: f64 = 0.075;
/// Camber relaxation length, in m.
pub const SIGMA_GAMMA: f64 = 0.0075;

/// A 12-state `A(v) = A0 + v A1 + v^2 A2` shaped like the extended model: states
/// `q = (phi, delta, beta)`, `u = (v_y, r, phidot, deltadot, betadot)` and the tyre
/// states `(alpha_r, alpha_f, gamma_r, gamma_f)`, so that
/// `A = [[0, [0 I], 0], [K, C, T], [S, R, D]]` (`q' = (phidot, deltadot, betadot)`).
/// The mechanical block has a gravity-unstable roll, a steer and a stiff twist
/// (`k_beta / I` about 3000 1/s^2, a 5-15 Hz wobble-like pair), gyroscopic terms
/// proportional to v and a v^2 steer stiffness; the tyre rows relax as
/// `a' = -(sliding velocity) / sigma - (v / sigma) a'`, so their diagonal runs from
/// -67 to -3333 1/s over 5-25 m/s, with couplings up to `v / sigma_gamma`. The
/// off-structure couplings are pseudo-random (xorshift seeded by `seed`), of 10 to 30
/// per cent of the structural entries.
pub fn extended_like(seed: u64) -> StateSpace {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut rnd = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    const N: usize = 12;
    let mut a = [vec![0.0; N * N], vec![0.0; N * N], vec![0.0; N * N]];
    let mut set = |p: usize, i: usize, j: usize, x: f64| a[p][i * N + j] += x;
    // q' = (phidot, deltadot, betadot).
    for k in 0..3 {
        set(0, k, 5 + k, 1.0);
    }
    // u' = K q + C u + T t, rows 3..8 (v_y, r, phidot, deltadot, betadot).
    let k0 = [
        [0.0, 5.0, 20.0],
        [0.0, 2.0, 30.0],
        [6.0, -8.0, 60.0],
        [25.0, -30.0, 400.0],
        [40.0, 300.0, -3000.0],
    ];
    let k2 = [0.0, 0.0, -0.8, -3.0, 2.0]; // v^2 terms on the delta column
    let c0 = [
        [-0.5, 0.0, 0.0, 0.3, 0.5],
        [0.0, -0.8, 0.0, 0.5, 0.8],
        [0.0, 0.0, -0.1, 0.2, 0.3],
        [0.0, 0.0, 0.5, -4.0, 5.0],
        [0.0, 0.0, 1.0, 20.0, -8.0],
    ];
    let c1 = [
        [0.0, -1.0, 0.0, 0.0, 0.0],
        [0.2, 0.0, 0.1, 0.1, 0.0],
        [0.0, 0.3, 0.0, -0.35, 0.2],
        [0.0, 1.0, 2.0, -0.8, 1.0],
        [0.0, 2.0, -5.0, 3.0, -1.0],
    ];
    let t0 = [
        [150.0, 150.0, 15.0, 15.0],
        [-50.0, 160.0, -5.0, 20.0],
        [-8.0, -10.0, 2.0, 3.0],
        [0.0, 90.0, 0.0, -30.0],
        [0.0, 900.0, 0.0, -400.0],
    ];
    for r in 0..5 {
        for c in 0..3 {
            set(0, 3 + r, c, k0[r][c] * (1.0 + 0.2 * rnd()));
        }
        set(2, 3 + r, 1, k2[r] * (1.0 + 0.2 * rnd()));
        for c in 0..5 {
            set(0, 3 + r, 3 + c, c0[r][c] * (1.0 + 0.2 * rnd()));
            set(1, 3 + r, 3 + c, c1[r][c] * (1.0 + 0.2 * rnd()));
        }
        for c in 0..4 {
            set(0, 3 + r, 8 + c, t0[r][c] * (1.0 + 0.2 * rnd()));
        }
    }
    // Tyre rows 8..12: alpha_r, alpha_f (sigma_alpha), gamma_r, gamma_f (sigma_gamma).
    let isa = 1.0 / SIGMA_ALPHA;
    let isg = 1.0 / SIGMA_GAMMA;
    // alpha_r' = -v_y / sigma - (v / sigma) alpha_r
    set(0, 8, 3, -isa);
    set(1, 8, 8, -isa);
    // alpha_f' = -(v_y + w r - c deltadot + ...) / sigma + (v / sigma) delta cos(lam)
    //            - (v / sigma) alpha_f
    set(0, 9, 3, -isa);
    set(0, 9, 4, -1.02 * isa);
    set(0, 9, 6, 0.08 * isa * (1.0 + 0.3 * rnd()));
    set(0, 9, 7, -0.3 * isa * (1.0 + 0.3 * rnd()));
    set(1, 9, 1, 0.94 * isa);
    set(1, 9, 2, 0.9 * isa * (1.0 + 0.3 * rnd()));
    set(1, 9, 9, -isa);
    // gamma' = (v / sigma) (camber - gamma'), camber = phi (+ delta sin(lam), beta)
    set(1, 10, 0, isg);
    set(1, 10, 10, -isg);
    set(1, 11, 0, isg);
    set(1, 11, 1, 0.31 * isg * (1.0 + 0.3 * rnd()));
    set(1, 11, 2, 0.95 * isg * (1.0 + 0.3 * rnd()));
    set(1, 11, 11, -isg);
    let names = vec![
        "phi", "delta", "beta", "v_y", "r", "phidot", "deltadot", "betadot", "alpha_r", "alpha_f",
        "gamma_r", "gamma_f",
    ];
    StateSpace::new(names, vec![], a, vec![]).expect("12 states, 12x12 matrices, no inputs")
}
