//! Preconditioners for the conjugate gradient: identity, Jacobi and
//! incomplete Cholesky IC(0) with Manteuffel diagonal shifts.

use crate::error::SolveError;
use crate::sparse::{diagonal_of, Csr};

/// z = M⁻¹ r for a symmetric positive definite approximation M of A.
pub trait Preconditioner {
    /// Applies the preconditioner: writes M⁻¹ r into z.
    fn apply(&self, r: &[f64], z: &mut [f64]);

    /// Up to `count` vectors (interleaved (re, im) for a complex
    /// preconditioner) near the bottom eigenspace of the pencil (A, M), M =
    /// diag(`mass`), one weight per node, that this preconditioner knows of:
    /// a multigrid hierarchy's smallest coarse modes. None by default.
    fn eigen_start(&self, _mass: &[f64], _count: usize) -> Vec<Vec<f64>> {
        Vec::new()
    }

    /// Applies a preconditioner of the system whose `fixed` entries are held
    /// (A_FF, see [`crate::solve::PcgControl::fixed`]); z must come out zero
    /// on them. By default M⁻¹ r with those entries zeroed (P_F M⁻¹ P_F);
    /// multigrid instead keeps them out of its finest smoothing, which is
    /// Gauss–Seidel on A_FF itself.
    fn apply_fixed(&self, r: &[f64], z: &mut [f64], fixed: &[bool]) {
        self.apply(r, z);
        zero_fixed(z, fixed);
    }

    /// [`Preconditioner::apply_fixed`] (or [`Preconditioner::apply`] when
    /// `fixed` is `None`) that also writes `product` = B z, B the matrix the
    /// preconditioner was built from with the fixed rows and columns left
    /// out (`product` zero on the fixed entries), when the preconditioner
    /// gets that product for less than a multiplication. Returns whether it
    /// wrote it; by default it does not. Multigrid does, from its last
    /// Gauss–Seidel sweep, and CG then skips its multiplication by A
    /// ([`crate::solve::PcgControl::product_correction`]).
    fn apply_with_product(&self, r: &[f64], z: &mut [f64], product: &mut [f64], fixed: Option<&[bool]>) -> bool {
        let _ = product;
        self.apply_masked(r, z, fixed);
        false
    }

    /// [`Preconditioner::apply_fixed`] with a mask, [`Preconditioner::apply`]
    /// without one.
    fn apply_masked(&self, r: &[f64], z: &mut [f64], fixed: Option<&[bool]>) {
        match fixed {
            Some(fixed) => self.apply_fixed(r, z, fixed),
            None => self.apply(r, z),
        }
    }

    /// Adapts the preconditioner to solves that hold the entries of `fixed`
    /// (all false: none), for [`Preconditioner::apply_fixed`]; it stays valid
    /// for any other set, only less effective. By default nothing to adapt.
    fn fit_fixed(&mut self, fixed: &[bool]) -> Result<(), SolveError> {
        let _ = fixed;
        Ok(())
    }
}

/// Sets the entries of `v` that `fixed` marks to zero.
pub(crate) fn zero_fixed(v: &mut [f64], fixed: &[bool]) {
    v.iter_mut().zip(fixed).filter(|(_, &f)| f).for_each(|(v, _)| *v = 0.0);
}

/// No preconditioning, z = r.
#[derive(Debug, Clone, Copy, Default)]
pub struct Identity;

impl Preconditioner for Identity {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        z.copy_from_slice(r);
    }
}

/// Jacobi: z = diag(A)⁻¹ r (non-positive diagonal entries are treated as 1).
#[derive(Debug, Clone)]
pub struct Jacobi {
    inverse_diagonal: Vec<f64>,
}

impl Jacobi {
    /// Builds the Jacobi preconditioner of `a`.
    pub fn new(a: &Csr) -> Self {
        let inverse_diagonal = diagonal_of(a).into_iter().map(|d| if d > 0.0 { 1.0 / d } else { 1.0 }).collect();
        Self { inverse_diagonal }
    }
}

impl Preconditioner for Jacobi {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        for ((z, r), d) in z.iter_mut().zip(r).zip(&self.inverse_diagonal) {
            *z = r * d;
        }
    }
}

/// Incomplete Cholesky with zero fill, A ≈ L Lᵗ on the pattern of A's lower
/// triangle. If a pivot is not safely positive (which can happen for matrices
/// that are not M-matrices, or singular ones), the factorization restarts on
/// A + α diag(A) with α = 10⁻³, 4·10⁻³, … (Manteuffel 1980).
#[derive(Debug, Clone)]
pub struct IncompleteCholesky {
    indptr: Vec<usize>,
    indices: Vec<u32>,
    values: Vec<f64>,
    /// Position of the diagonal entry within each row (the last of the row).
    shift: f64,
}

impl IncompleteCholesky {
    /// Factors `a` (square, symmetric; only the lower triangle is read).
    pub fn new(a: &Csr) -> Result<Self, SolveError> {
        let n = a.rows();
        if a.cols() != n {
            return Err(SolveError::DimensionMismatch(format!("IC(0) needs a square matrix, got {}x{}", n, a.cols())));
        }
        super::check_row_lengths(a)?;
        let mut indptr = Vec::with_capacity(n + 1);
        let mut indices = Vec::new();
        let mut original = Vec::new();
        indptr.push(0);
        for (row, vec) in a.outer_iterator().enumerate() {
            let mut has_diagonal = false;
            for (col, &v) in vec.iter() {
                if col < row {
                    indices.push(col as u32);
                    original.push(v);
                } else if col == row {
                    has_diagonal = true;
                    indices.push(col as u32);
                    original.push(v);
                }
            }
            if !has_diagonal || original.last().is_none_or(|&d| d <= 0.0) {
                return Err(SolveError::Preconditioner(format!("IC(0) needs a positive diagonal; row {row} has none")));
            }
            indptr.push(indices.len());
        }
        let mut shift = 0.0;
        for _ in 0..12 {
            if let Some(values) = Self::factor(&indptr, &indices, &original, shift) {
                return Ok(Self { indptr, indices, values, shift });
            }
            shift = if shift == 0.0 { 1e-3 } else { shift * 4.0 };
        }
        Err(SolveError::Preconditioner("IC(0) broke down even with a diagonal shift".into()))
    }

    /// The diagonal shift α that was needed (0 when none).
    pub fn shift(&self) -> f64 {
        self.shift
    }

    /// Row-oriented IC(0); None on a pivot ≤ 10⁻¹² · A_ii.
    fn factor(indptr: &[usize], indices: &[u32], original: &[f64], shift: f64) -> Option<Vec<f64>> {
        let n = indptr.len() - 1;
        let mut l = original.to_vec();
        for i in 0..n {
            let (s, e) = (indptr[i], indptr[i + 1]);
            l[e - 1] *= 1.0 + shift;
            for k in s..e - 1 {
                let j = indices[k] as usize;
                // L_ij = (A_ij − Σ_{m<j} L_im L_jm) / L_jj, sparse dot of rows i and j.
                let (js, je) = (indptr[j], indptr[j + 1] - 1);
                let (mut a, mut b, mut dot) = (s, js, 0.0);
                while a < k && b < je {
                    let (ca, cb) = (indices[a], indices[b]);
                    if ca == cb {
                        dot += l[a] * l[b];
                        a += 1;
                        b += 1;
                    } else if ca < cb {
                        a += 1;
                    } else {
                        b += 1;
                    }
                }
                l[k] = (l[k] - dot) / l[je];
            }
            let sum: f64 = l[s..e - 1].iter().map(|v| v * v).sum();
            let pivot = l[e - 1] - sum;
            if !(pivot > 1e-12 * original[e - 1]) {
                return None;
            }
            l[e - 1] = pivot.sqrt();
        }
        Some(l)
    }
}

impl Preconditioner for IncompleteCholesky {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        let n = self.indptr.len() - 1;
        // Forward: L y = r.
        for i in 0..n {
            let (s, e) = (self.indptr[i], self.indptr[i + 1]);
            let mut sum = r[i];
            for k in s..e - 1 {
                sum -= self.values[k] * z[self.indices[k] as usize];
            }
            z[i] = sum / self.values[e - 1];
        }
        // Backward: Lᵗ x = y, column-oriented over the rows of L.
        for i in (0..n).rev() {
            let (s, e) = (self.indptr[i], self.indptr[i + 1]);
            let xi = z[i] / self.values[e - 1];
            z[i] = xi;
            for k in s..e - 1 {
                z[self.indices[k] as usize] -= self.values[k] * xi;
            }
        }
    }
}
