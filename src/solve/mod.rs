//! Our own iterative solvers: preconditioned conjugate gradient with Jacobi
//! and IC(0) preconditioners, the convenience [`solve_symmetric`], and the
//! generalized eigen-solvers [`smallest_eigenpairs`] (real blocks) and
//! [`smallest_hermitian_eigenpair`] (one complex vector), smoothed-aggregation
//! multigrid ([`Amg`], scalar and 2×2-block), [`PreparedSolver`] for
//! repeated solves with one matrix, and the sparse direct [`SparseCholesky`]
//! (nested-dissection ordering) for matrices solved many times.

mod amg;
mod cholesky;
mod eigen;
mod hermitian_eigen;
pub mod ordering;
mod pcg;
mod precond;
mod prepared;

pub use amg::{Amg, AmgOptions};
pub use cholesky::{PinnedCholesky, SparseCholesky};
pub use eigen::{
    factored_inverse_subspace_iteration, inverse_subspace_iteration, smallest_eigenpairs, smallest_eigenpairs_with, EigenOptions,
    Eigenpairs, InverseIteration,
};
pub(crate) use hermitian_eigen::smallest_hermitian_eigenpair_corrected;
pub use hermitian_eigen::{smallest_hermitian_eigenpair, HermitianEigenpair};
pub use pcg::{
    check_row_lengths, check_symmetric, check_system, pcg, pcg_with, PcgControl, PcgOptions, PcgSolution, Progress, MAX_ROW_ENTRIES,
    SYMMETRY_TOLERANCE,
};
pub use precond::{Identity, IncompleteCholesky, Jacobi, Preconditioner};
pub use prepared::{PreparedSolve, PreparedSolver};

use crate::error::SolveError;
use crate::sparse::Csr;

/// How an application solves its repeated linear systems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LinearSolver {
    /// Sparse Cholesky up to the application's size limit (its documented
    /// constant), multigrid-preconditioned CG beyond.
    #[default]
    Auto,
    /// Sparse Cholesky ([`SparseCholesky`]) at any size: fastest for many
    /// solves with one matrix, memory and setup growing faster than n.
    Direct,
    /// Multigrid-preconditioned CG at any size.
    Multigrid,
}

impl LinearSolver {
    /// Whether a system of `unknowns` is factored, given the application's `direct_limit`.
    pub fn factors(self, unknowns: usize, direct_limit: usize) -> bool {
        match self {
            LinearSolver::Auto => unknowns <= direct_limit,
            LinearSolver::Direct => true,
            LinearSolver::Multigrid => false,
        }
    }

    /// Whether a failed factorization is left to multigrid CG: `Auto` does so
    /// for a matrix that is not definite on the free unknowns (λ = 0 on
    /// quads, whose Laplacian then has hourglass modes besides the
    /// constants), whose solutions (none unique) CG still finds; `Direct`
    /// reports the failure.
    pub fn falls_back_on(self, error: &SolveError) -> bool {
        self == LinearSolver::Auto && matches!(error, SolveError::Factorization { .. })
    }

    /// Parses "auto", "direct" or "amg".
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "auto" => Some(LinearSolver::Auto),
            "direct" => Some(LinearSolver::Direct),
            "amg" => Some(LinearSolver::Multigrid),
            _ => None,
        }
    }
}

/// Which preconditioner [`solve_symmetric`] builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PreconditionerKind {
    /// No preconditioning.
    None,
    /// diag(A)⁻¹.
    Jacobi,
    /// Incomplete Cholesky IC(0) (with Manteuffel shifts when needed).
    #[default]
    IncompleteCholesky,
    /// Smoothed-aggregation algebraic multigrid V-cycle.
    Amg,
}

/// Builds a preconditioner of the given kind for `a` (`amg` is used by [`PreconditionerKind::Amg`] only).
pub fn build_preconditioner(kind: PreconditionerKind, a: &Csr, amg: &AmgOptions) -> Result<Box<dyn Preconditioner>, SolveError> {
    Ok(match kind {
        PreconditionerKind::None => Box::new(Identity),
        PreconditionerKind::Jacobi => Box::new(Jacobi::new(a)),
        PreconditionerKind::IncompleteCholesky => Box::new(IncompleteCholesky::new(a)?),
        PreconditionerKind::Amg => Box::new(Amg::new(a, amg)?),
    })
}

/// Solves a symmetric positive (semi-)definite system A x = b with PCG,
/// building the chosen preconditioner. A non-symmetric matrix is refused
/// ([`check_symmetric`]); the returned residual is the true one.
pub fn solve_symmetric(
    a: &Csr,
    b: &[f64],
    x0: Option<&[f64]>,
    kind: PreconditionerKind,
    options: &PcgOptions,
) -> Result<PcgSolution, SolveError> {
    check_system(a, b)?;
    check_symmetric(a)?;
    let preconditioner = build_preconditioner(kind, a, &AmgOptions::default())?;
    // Built from A itself: CG may take A p from the multigrid's last sweep.
    let exact = vec![0.0; a.rows()];
    let control = PcgControl { product_correction: Some(&exact), ..PcgControl::default() };
    pcg_with(a, b, x0, preconditioner.as_ref(), options, control)
}
