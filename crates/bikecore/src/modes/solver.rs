//! The eigenvalue kernel of the tracking ([`EigenSolver`]) and the [`Solver`] that
//! counts solves, computes eigenvectors on demand (cached) and holds the buffers of the
//! assignment step.

use super::lu::eigenvector;
use crate::checks;
use crate::eig::{eigenvalues_dense, sort_roots};
use crate::error::{BikestabError, Result};
use crate::model::StateSpace;
use num_complex::Complex64 as C;

/// Eigenvalue kernel of the tracking (see [`eigenvalues_with`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EigenSolver {
    /// The fixed-size Francis double-shift kernel of [`crate::hqr`] for `n <= 12`
    /// (LAPACK `dgebal` + `dgehd2` + `dlahqr`; nalgebra's dense Schur form above): the
    /// default.
    #[default]
    Hqr,
    /// nalgebra's real Schur form (fixed-size for n = 4, 10, 12); kept to check that
    /// labels and indexes do not depend on the kernel's rounding (`tests/labels.rs`).
    Nalgebra,
}

/// Most eigenvalue solves one analysis (sweep or indexes) may use: the reference runs need
/// at most about 3,000 (benches/modes.rs), so this only stops pathological inputs instead
/// of letting them run for minutes.
pub const MAX_SOLVES: usize = 50_000;

/// Counts eigenvalue solves of one state space; reuses one matrix buffer.
#[derive(Debug, Clone)]
pub struct Solver<'a> {
    /// The model.
    pub ss: &'a StateSpace,
    a: Vec<f64>,
    /// Eigenvalue kernel.
    pub kind: EigenSolver,
    /// Number of eigenvalue solves so far.
    pub solves: usize,
    /// Number of eigenvectors computed so far (one complex LU each).
    pub vectors: usize,
    /// The last few eigenvectors `((v, Re lambda, Im lambda) bits, x)`: the tracking
    /// checks inside one skeleton interval compare against the same left node again and
    /// again, and the inverse iteration is deterministic, so a hit is bit-identical.
    recent_vectors: Vec<([u64; 3], Vec<C>)>,
    /// Buffers of the assignment step, reused from step to step.
    pub(super) scratch: Scratch,
}

/// Reused buffers of the assignment step (`assign.rs`; no allocation per step beyond the
/// returned values).
#[derive(Debug, Clone, Default)]
pub(super) struct Scratch {
    pub(super) motion: Vec<f64>,
    pub(super) cost: Vec<f64>,
    pub(super) dist_sq: Vec<f64>,
    pub(super) perm: Vec<usize>,
    pub(super) owner: Vec<usize>,
    pub(super) raw_conj: Vec<Option<usize>>,
    pub(super) cur_conj: Vec<Option<usize>>,
}

/// Size of [`Solver`]'s cache of recent eigenvectors.
const RECENT_VECTORS: usize = 32;

macro_rules! static_eigs {
    ($n:expr, $a:expr) => {{
        let m = nalgebra::SMatrix::<f64, $n, $n>::from_row_slice($a);
        m.complex_eigenvalues().iter().copied().collect::<Vec<C>>()
    }};
}

/// Eigenvalues of a row-major `n x n` matrix, sorted like [`crate::eig::sort_roots`]
/// (real part ascending, `+Im` first within a pair), by the default kernel
/// ([`EigenSolver::Hqr`]; see [`eigenvalues_with`]).
pub fn eigenvalues_of(a: &[f64], n: usize) -> Result<Vec<C>> {
    eigenvalues_with(a, n, EigenSolver::Hqr)
}

/// Eigenvalues of a row-major `n x n` matrix by the real Schur form (balancing,
/// Hessenberg reduction, Francis double-shift QR), sorted like [`crate::eig::sort_roots`]:
/// [`EigenSolver::Hqr`] runs [`crate::hqr::eigenvalues_small`] for `n <= 12` (LAPACK
/// `dgebal` + `dgehd2` + `dlahqr`; conjugate pairs exactly conjugate, real roots with an
/// imaginary part of exactly 0); [`EigenSolver::Nalgebra`] nalgebra's fixed-size Schur
/// form for n = 4, 10, 12. Both use nalgebra's dense Schur form
/// ([`crate::eig::eigenvalues_dense`]) for any other size. Non-finite entries are an error.
pub fn eigenvalues_with(a: &[f64], n: usize, kind: EigenSolver) -> Result<Vec<C>> {
    crate::checks::square_finite(a, n)?;
    let mut ev = match (kind, n) {
        (EigenSolver::Hqr, 1..=crate::hqr::MAX_N) => {
            let mut out = vec![C::new(0.0, 0.0); n];
            crate::hqr::eigenvalues_small(a, n, &mut out)?;
            return Ok(out);
        }
        (EigenSolver::Nalgebra, 4) => static_eigs!(4, a),
        (EigenSolver::Nalgebra, 10) => static_eigs!(10, a),
        (EigenSolver::Nalgebra, 12) => static_eigs!(12, a),
        _ => return eigenvalues_dense(a, n),
    };
    sort_roots(&mut ev);
    Ok(ev)
}

impl<'a> Solver<'a> {
    /// A solver for `ss` with the default kernel.
    pub fn new(ss: &'a StateSpace) -> Self {
        Self::with(ss, EigenSolver::default())
    }

    /// A solver for `ss` with the kernel `kind`.
    pub fn with(ss: &'a StateSpace, kind: EigenSolver) -> Self {
        Self {
            ss,
            a: vec![0.0; ss.n * ss.n],
            kind,
            solves: 0,
            vectors: 0,
            recent_vectors: vec![],
            scratch: Scratch::default(),
        }
    }

    /// Eigenvalues of `A(v)`, sorted (one counted solve).
    pub fn eigenvalues(&mut self, v: f64) -> Result<Vec<C>> {
        checks::speed("speed", v)?;
        if self.solves >= MAX_SOLVES {
            return Err(BikestabError::Numerical(format!(
                "mode tracking gave up after {MAX_SOLVES} eigenvalue solves (a model this hard to \
                 track usually has parameters far outside the physical range)"
            )));
        }
        self.ss
            .state_matrix_into(self.ss.eigen_speed(v), &mut self.a);
        self.solves += 1;
        eigenvalues_with(&self.a, self.ss.n, self.kind)
    }

    /// Whether [`Solver::eigenvalues_batch`] solves `count` speeds: the [`EigenSolver::Hqr`]
    /// kernel, `1 <= n <= 12`, and the solves within [`MAX_SOLVES`].
    pub fn batches(&self, count: usize) -> bool {
        self.kind == EigenSolver::Hqr
            && (1..=crate::hqr::MAX_N).contains(&self.ss.n)
            && self.solves + count <= MAX_SOLVES
    }

    /// Eigenvalues of `A(v)` at every speed of `speeds`, sorted, in one call of the batch
    /// kernel [`crate::hqr::eigenvalues_batch`] (one counted solve each); None for
    /// [`EigenSolver::Nalgebra`], `n > 12`, a failing row or too many solves (then solve
    /// them one by one with [`Solver::eigenvalues`], which reports the errors).
    pub fn eigenvalues_batch(&mut self, speeds: &[f64]) -> Option<Vec<Vec<C>>> {
        let n = self.ss.n;
        if !self.batches(speeds.len()) || speeds.iter().any(|&v| checks::speed("speed", v).is_err())
        {
            return None;
        }
        let mut out = vec![C::new(0.0, 0.0); n * speeds.len()];
        crate::hqr::eigenvalues_batch(self.ss, speeds, &mut out).ok()?;
        self.solves += speeds.len();
        Some(out.chunks_exact(n).map(<[C]>::to_vec).collect())
    }

    /// Right eigenvectors of `A(v)` for the given eigenvalues (see [`eigenvector`]).
    pub fn eigenvectors(&mut self, v: f64, lams: &[C]) -> Vec<Vec<C>> {
        let mut built = false;
        let mut out = Vec::with_capacity(lams.len());
        for &l in lams {
            let key = [v.to_bits(), l.re.to_bits(), l.im.to_bits()];
            if let Some((_, x)) = self.recent_vectors.iter().find(|(k, _)| *k == key) {
                out.push(x.clone());
                continue;
            }
            if !built {
                self.ss
                    .state_matrix_into(self.ss.eigen_speed(v), &mut self.a);
                built = true;
            }
            self.vectors += 1;
            let x = eigenvector(&self.a, self.ss.n, l);
            if self.recent_vectors.len() == RECENT_VECTORS {
                self.recent_vectors.remove(0);
            }
            self.recent_vectors.push((key, x.clone()));
            out.push(x);
        }
        out
    }
}
