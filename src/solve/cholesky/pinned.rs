//! Direct solves of A x = b with some entries of x held at given values
//! (Dirichlet conditions), for sequences of solves in which the values
//! change more often than the set of held entries: new values cost two
//! triangular solves, a new set one numeric refactorization on the same
//! symbolic analysis.
//!
//! Commentary: the held rows and columns of A are replaced by the
//! identity's, keeping every stored entry ([`crate::sparse::with_identity_rows`]),
//! so that the pinned matrix has one pattern for every set; it is
//! blockdiag(A_FF, I) up to a permutation, definite whenever A_FF is (a
//! connected Laplacian with at least one held vertex). The right-hand side
//! becomes b_F − A_FC x_C on the free entries and x_C on the held ones.

use super::SparseCholesky;
use crate::error::SolveError;
use crate::sparse::{spmv, with_identity_rows, Csr};

/// A sparse Cholesky factorization of a symmetric positive semi-definite
/// matrix A for solves with held entries; see the module notes.
#[derive(Debug, Clone)]
pub struct PinnedCholesky {
    a: Csr,
    /// The factor of A pinned at `held`, once a solve has needed it.
    factor: Option<SparseCholesky>,
    held: Vec<bool>,
    factorizations: usize,
}

impl PinnedCholesky {
    /// Keeps `a` (square; symmetric and finite, checked by the first
    /// factorization); nothing is factored before the first solve.
    pub fn new(a: Csr) -> Result<Self, SolveError> {
        if a.rows() != a.cols() {
            return Err(SolveError::DimensionMismatch(format!(
                "a Cholesky factorization needs a square matrix, got {}×{}",
                a.rows(),
                a.cols()
            )));
        }
        let n = a.rows();
        Ok(Self { a, factor: None, held: vec![false; n], factorizations: 0 })
    }

    /// The matrix A (unpinned).
    pub fn matrix(&self) -> &Csr {
        &self.a
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.a.rows()
    }

    /// Whether the factor is of the complex form of the pinned matrix (a real
    /// form of a Hermitian matrix pinned at both unknowns of its nodes, see
    /// [`SparseCholesky`]); false before the first solve.
    pub fn is_complex(&self) -> bool {
        self.factor.as_ref().is_some_and(SparseCholesky::is_complex)
    }

    /// Numeric factorizations done so far: one per change of the held set.
    pub fn factorizations(&self) -> usize {
        self.factorizations
    }

    /// Solves A x = `b` on the entries that `fixed` leaves `None`, with the
    /// others held at their values (which x returns exactly). Factors when
    /// the held set differs from the last solve's. After a failure (a
    /// non-finite value, a matrix not definite on the free entries) the next
    /// solve factors again.
    pub fn solve(&mut self, b: &[f64], fixed: &[Option<f64>]) -> Result<Vec<f64>, SolveError> {
        let n = self.rows();
        if b.len() != n || fixed.len() != n {
            return Err(SolveError::DimensionMismatch(format!(
                "a {n}×{n} matrix with a right-hand side of length {} and {} fixed-value slots",
                b.len(),
                fixed.len()
            )));
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite("right-hand side"));
        }
        if let Some(i) = fixed.iter().position(|v| v.is_some_and(|v| !v.is_finite())) {
            return Err(SolveError::DimensionMismatch(format!("the fixed value of entry {i} is not finite")));
        }
        let held: Vec<bool> = fixed.iter().map(Option::is_some).collect();
        if self.factor.is_none() || held != self.held {
            self.factor_held(held)?;
        }
        let factor = self.factor.as_ref().ok_or_else(|| SolveError::Preconditioner("internal: no factor".into()))?;
        // b_F − A_FC x_C, and x_C on the held rows (their identity rows).
        let values: Vec<f64> = fixed.iter().map(|v| v.unwrap_or(0.0)).collect();
        let mut product = vec![0.0; n];
        spmv(&self.a, &values, &mut product);
        let rhs: Vec<f64> = (0..n).map(|i| fixed[i].unwrap_or(b[i] - product[i])).collect();
        let mut x = factor.solve(&rhs)?;
        x.iter_mut().zip(fixed).for_each(|(x, v)| *x = v.unwrap_or(*x));
        Ok(x)
    }

    /// Factors A pinned at `held`: a refactorization on the last analysis
    /// when there is one, else an analysis; on failure nothing is kept.
    fn factor_held(&mut self, held: Vec<bool>) -> Result<(), SolveError> {
        let pinned = with_identity_rows(&self.a, &held);
        let result = match self.factor.take() {
            Some(mut factor) => factor.refactor(&pinned).map(|()| factor),
            None => SparseCholesky::new(&pinned),
        };
        self.factorizations += 1;
        self.factor = Some(result?);
        self.held = held;
        Ok(())
    }
}
