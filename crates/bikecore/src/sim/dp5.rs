//! The adaptive path: Dormand-Prince 5(4) with Hairer's PI step control and 4th-order
//! dense output (Dormand & Prince 1980, doi:10.1016/0771-050X(80)90013-3; Hairer,
//! Norsett & Wanner, *Solving ODEs I*, 2nd ed., Springer 1993, sec. II.4-II.6; their
//! `dopri5`), restarted at every breakpoint of the signal and the speed profile.

use super::check_state;
use super::inputs::{apply_impulse, breakpoints, SimSetup};
use super::model::{Response, Rhs};
use crate::error::{BikestabError, Result};

// Dormand-Prince 5(4) tableau (Hairer, Norsett & Wanner 1993, Table II.5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// dense output (Hairer's dopri5 contd5)
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

pub(super) fn run_adaptive(
    rhs: &mut Rhs<'_>,
    setup: &SimSetup,
    x: &mut [f64],
    out: &mut Response,
) -> Result<()> {
    let n = rhs.model.ss.n;
    let dt = setup.dt_out;
    let tol = 1e-9 * dt;
    let mut seg_ends = breakpoints(setup, tol);
    seg_ends.push(setup.t_end);
    let ns = out.t.len();
    let (rtol, atol) = (setup.rtol, setup.atol);
    let mut k: [Vec<f64>; 7] = std::array::from_fn(|_| vec![0.0; n]);
    let mut y = vec![0.0; n];
    let mut ynew = vec![0.0; n];
    let mut rc: [Vec<f64>; 5] = std::array::from_fn(|_| vec![0.0; n]);
    apply_impulse(setup, &rhs.b, 0.0, tol, x);
    check_state(x, 0.0, setup.t_end)?;
    out.x.extend_from_slice(x);
    let mut next_sample = 1;
    let mut t = 0.0;
    let mut h = 1e-4_f64.min(setup.t_end);
    let mut err_old = 1e-4_f64;
    let max_steps = 50_000_000usize;
    for &t_seg in &seg_ends {
        let piece = setup.signal.piece(t, t_seg);
        let t_piece = t;
        let f = |rhs: &mut Rhs<'_>, tt: f64, xx: &[f64], dx: &mut [f64]| {
            rhs.eval(setup.speed.at(tt), piece.at(tt - t_piece), xx, dx)
        };
        let mut k1 = vec![0.0; n];
        f(rhs, t, x, &mut k1);
        k[0].copy_from_slice(&k1);
        while t < t_seg - tol {
            if out.steps + out.rejected > max_steps {
                return Err(BikestabError::Numerical(format!(
                    "adaptive integration exceeded {max_steps} steps at t = {t}"
                )));
            }
            let mut last = false;
            let h_try = h;
            if t + h >= t_seg - tol {
                h = t_seg - t;
                last = true;
            }
            macro_rules! stage {
                ($dst:expr, $c:expr, $($a:expr, $ki:expr);+) => {{
                    for i in 0..n {
                        y[i] = x[i] + h * (0.0 $(+ $a * k[$ki][i])+);
                    }
                    f(rhs, t + $c * h, &y, &mut k[$dst]);
                }};
            }
            stage!(1, C2, A21, 0);
            stage!(2, C3, A31, 0; A32, 1);
            stage!(3, C4, A41, 0; A42, 1; A43, 2);
            stage!(4, C5, A51, 0; A52, 1; A53, 2; A54, 3);
            stage!(5, 1.0, A61, 0; A62, 1; A63, 2; A64, 3; A65, 4);
            for i in 0..n {
                ynew[i] = x[i]
                    + h * (A71 * k[0][i]
                        + A73 * k[2][i]
                        + A74 * k[3][i]
                        + A75 * k[4][i]
                        + A76 * k[5][i]);
            }
            f(rhs, t + h, &ynew, &mut k[6]);
            let mut err = 0.0;
            for i in 0..n {
                let e = h
                    * (E1 * k[0][i]
                        + E3 * k[2][i]
                        + E4 * k[3][i]
                        + E5 * k[4][i]
                        + E6 * k[5][i]
                        + E7 * k[6][i]);
                let sc = atol + rtol * x[i].abs().max(ynew[i].abs());
                err += (e / sc) * (e / sc);
            }
            let err = (err / n as f64).sqrt();
            if !err.is_finite() {
                h *= 0.1;
                out.rejected += 1;
                if h < 1e-14 * (1.0 + t.abs()) {
                    return Err(BikestabError::Numerical(format!(
                        "adaptive step size collapsed at t = {t} (the response diverges)"
                    )));
                }
                continue;
            }
            // PI step control, Hairer's dopri5 defaults (beta = 0.04, safety 0.9)
            let beta = 0.04;
            let fac11 = err.powf(0.2 - 0.75 * beta);
            let fac = (fac11 / err_old.powf(beta) / 0.9).clamp(0.1, 5.0);
            let hnew = h / fac;
            if err <= 1.0 {
                err_old = err.max(1e-4);
                // dense output coefficients
                for i in 0..n {
                    let ydiff = ynew[i] - x[i];
                    let bspl = h * k[0][i] - ydiff;
                    rc[0][i] = x[i];
                    rc[1][i] = ydiff;
                    rc[2][i] = bspl;
                    rc[3][i] = ydiff - h * k[6][i] - bspl;
                    rc[4][i] = h
                        * (D1 * k[0][i]
                            + D3 * k[2][i]
                            + D4 * k[3][i]
                            + D5 * k[4][i]
                            + D6 * k[5][i]
                            + D7 * k[6][i]);
                }
                let t_new = if last { t_seg } else { t + h };
                check_state(&ynew, t_new, setup.t_end)?;
                // samples in (t, t_new], except one at a breakpoint with an impulse
                while next_sample < ns && out.t[next_sample] <= t_new + tol {
                    let ts = out.t[next_sample];
                    if last && (ts - t_seg).abs() <= tol {
                        break; // recorded after the segment (impulses apply first)
                    }
                    let th = ((ts - t) / h).clamp(0.0, 1.0);
                    let th1 = 1.0 - th;
                    for i in 0..n {
                        out.x.push(
                            rc[0][i]
                                + th * (rc[1][i]
                                    + th1 * (rc[2][i] + th * (rc[3][i] + th1 * rc[4][i]))),
                        );
                    }
                    next_sample += 1;
                }
                x.copy_from_slice(&ynew);
                let k7 = k[6].clone();
                k[0].copy_from_slice(&k7);
                t = t_new;
                out.steps += 1;
                h = if last { h_try.max(hnew) } else { hnew };
            } else {
                h /= (fac11 / 0.9).min(10.0);
                out.rejected += 1;
            }
        }
        t = t_seg;
        apply_impulse(setup, &rhs.b, t, tol, x);
        if next_sample < ns && (out.t[next_sample] - t).abs() <= tol {
            out.x.extend_from_slice(x);
            next_sample += 1;
        }
    }
    // any samples left at t_end (rounding)
    while next_sample < ns {
        out.x.extend_from_slice(x);
        next_sample += 1;
    }
    Ok(())
}
