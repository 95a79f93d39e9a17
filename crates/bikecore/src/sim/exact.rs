//! The exact path: constant speed, linear tyres, the input piecewise linear or one piece
//! of a sine between samples and breakpoints, each step one product with the matrix
//! exponential of the augmented system (Van Loan 1978, doi:10.1109/TAC.1978.1101743).

use std::collections::HashMap;

use nalgebra::DMatrix;

use super::check_state;
use super::inputs::{apply_impulse, breakpoints, Piece, SimSetup};
use super::model::{Response, Rhs};
use crate::error::Result;

/// Propagators `exp(G h)` (top n rows, row-major n x (n+2)) per piece kind and step.
struct Propagators {
    a: DMatrix<f64>,
    b: Vec<f64>,
    cache: HashMap<(u8, u64, u64), Vec<f64>>,
}

impl Propagators {
    fn get(&mut self, kind: u8, w: f64, h: f64) -> &[f64] {
        let n = self.a.nrows();
        let (a, b) = (&self.a, &self.b);
        self.cache
            .entry((kind, w.to_bits(), h.to_bits()))
            .or_insert_with(|| {
                let mut g = DMatrix::<f64>::zeros(n + 2, n + 2);
                g.view_mut((0, 0), (n, n)).copy_from(a);
                for i in 0..n {
                    g[(i, n)] = b[i];
                }
                if kind == 0 {
                    g[(n, n + 1)] = 1.0;
                } else {
                    g[(n, n + 1)] = w;
                    g[(n + 1, n)] = -w;
                }
                let e = (g * h).exp();
                let mut top = Vec::with_capacity(n * (n + 2));
                for i in 0..n {
                    for j in 0..n + 2 {
                        top.push(e[(i, j)]);
                    }
                }
                top
            })
    }

    /// Advance `x` over `h` with the piece starting at the interval start.
    fn step(&mut self, piece: Piece, h: f64, x: &mut [f64], tmp: &mut [f64]) {
        let n = self.a.nrows();
        let (kind, w, z1, z2) = match piece {
            Piece::Linear { u0, slope } => (0u8, 0.0, u0, slope),
            // scale the column by the amplitude through the augmented coordinates
            Piece::Sine {
                amplitude,
                w,
                s0,
                c0,
            } => (1u8, w, amplitude * s0, amplitude * c0),
        };
        let e = self.get(kind, w, h);
        for i in 0..n {
            let row = &e[i * (n + 2)..(i + 1) * (n + 2)];
            let mut s = row[n] * z1 + row[n + 1] * z2;
            for j in 0..n {
                s += row[j] * x[j];
            }
            tmp[i] = s;
        }
        x.copy_from_slice(&tmp[..n]);
    }
}

pub(super) fn run_exact(
    rhs: &mut Rhs<'_>,
    setup: &SimSetup,
    x: &mut [f64],
    out: &mut Response,
) -> Result<()> {
    let n = rhs.model.ss.n;
    let dt = setup.dt_out;
    let tol = 1e-9 * dt;
    let bps = breakpoints(setup, tol);
    let mut prop = Propagators {
        a: DMatrix::from_row_slice(n, n, &rhs.a),
        b: rhs.b.clone(),
        cache: HashMap::new(),
    };
    let mut tmp = vec![0.0; n];
    apply_impulse(setup, &rhs.b, 0.0, tol, x);
    check_state(x, 0.0, setup.t_end)?;
    out.x.extend_from_slice(x);
    let mut next_bp = 0;
    let ns = out.t.len();
    for k in 1..ns {
        let (ta, tb) = (out.t[k - 1], out.t[k]);
        let mut t0 = ta;
        // breakpoints strictly inside (ta, tb)
        while next_bp < bps.len() && bps[next_bp] <= tb + tol {
            let tp = bps[next_bp];
            next_bp += 1;
            if tp <= ta + tol || tp >= tb - tol {
                continue; // on the grid: handled by the plain step
            }
            prop.step(setup.signal.piece(t0, tp), tp - t0, x, &mut tmp);
            out.steps += 1;
            apply_impulse(setup, &rhs.b, tp, tol, x);
            t0 = tp;
        }
        let h = if t0 == ta { dt } else { tb - t0 };
        prop.step(setup.signal.piece(t0, tb), h, x, &mut tmp);
        out.steps += 1;
        apply_impulse(setup, &rhs.b, tb, tol, x);
        check_state(x, tb, setup.t_end)?;
        out.x.extend_from_slice(x);
    }
    Ok(())
}
