//! Our own iterative solvers: preconditioned conjugate gradient with Jacobi
//! and IC(0) preconditioners, the convenience [`solve_symmetric`], and the
//! generalized eigen-solver [`smallest_eigenpairs`].

mod amg;
mod eigen;
mod pcg;
mod precond;

pub use amg::{Amg, AmgOptions};
pub use eigen::{smallest_eigenpairs, EigenOptions, Eigenpairs};
pub use pcg::{check_system, pcg, PcgOptions, PcgSolution};
pub use precond::{Identity, IncompleteCholesky, Jacobi, Preconditioner};

use crate::error::SolveError;
use crate::sparse::Csr;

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

/// Solves a symmetric positive (semi-)definite system A x = b with PCG,
/// building the chosen preconditioner.
pub fn solve_symmetric(
    a: &Csr,
    b: &[f64],
    x0: Option<&[f64]>,
    kind: PreconditionerKind,
    options: &PcgOptions,
) -> Result<PcgSolution, SolveError> {
    check_system(a, b)?;
    match kind {
        PreconditionerKind::None => pcg(a, b, x0, &Identity, options),
        PreconditionerKind::Jacobi => pcg(a, b, x0, &Jacobi::new(a), options),
        PreconditionerKind::IncompleteCholesky => pcg(a, b, x0, &IncompleteCholesky::new(a)?, options),
        PreconditionerKind::Amg => pcg(a, b, x0, &Amg::new(a, &AmgOptions::default())?, options),
    }
}
