//! Sparse Cholesky factorization P A Pᵀ = L Lᴴ of a symmetric (or complex
//! Hermitian) positive definite matrix, for systems solved many times with
//! one matrix.
//!
//! The ordering P is nested dissection ([`super::ordering`]) postordered
//! along the elimination tree; the symbolic analysis ([`symbolic`]: column
//! counts, relaxed supernodes and their row structures) is done once and
//! reused by [`SparseCholesky::refactor`] for new values on the same pattern
//! (Newton steps, time steps). The numeric factorization is left-looking and
//! supernodal (Ng & Peyton 1993; Davis, *Direct Methods for Sparse Linear
//! Systems*, 2006, §9.1): each supernode is a dense block, updated by the
//! products of the blocks below it in its descendants ([`dense`]), then
//! factored as one dense trapezoid. A solve is one forward and one backward
//! substitution.
//!
//! A real 2n×2n matrix made exactly of 2×2 blocks αI + βJ (J the rotation by
//! a quarter turn) is the real form of the complex n×n matrix of entries
//! α + iβ, which is Hermitian when the real one is symmetric: the vector
//! Laplacian, the conformal energy, and (β = 0) any scalar operator applied
//! to both coordinates of a map. [`SparseCholesky::new`] then factors the
//! complex matrix, L Lᴴ with complex L: an entry per 2×2 block, so half the
//! memory and about half the multiply-adds of factoring the real form, and a
//! real solve of interleaved (re, im) unknowns is the complex solve.

mod bordered;
mod dense;
mod pinned;
mod symbolic;

pub use pinned::PinnedCholesky;

use super::{check_symmetric, SolveError, SYMMETRY_TOLERANCE};
use crate::sparse::{as_complex, exact_hermitian, Complex, ComplexCsr, Csr, Scalar};
use symbolic::Symbolic;

const NONE: u32 = u32::MAX;

/// A sparse Cholesky factor with its ordering and symbolic analysis, of a
/// real matrix or of the complex form of one (see the module notes).
#[derive(Debug, Clone)]
pub struct SparseCholesky {
    /// The pattern of the matrix it was analysed for (refactor checks it):
    /// the real one, or the complex one of [`SparseCholesky::hermitian`].
    indptr: Vec<u32>,
    indices: Vec<u32>,
    /// Whether it was made by [`SparseCholesky::hermitian`] (and is refactored by
    /// [`SparseCholesky::refactor_hermitian`]).
    hermitian: bool,
    factor: Factor,
}

/// The factor of the real matrix, or of its complex form.
#[derive(Debug, Clone)]
enum Factor {
    Real(Numeric<f64>),
    Complex(Numeric<Complex>),
}

/// The supernodal factor of a matrix with entries `T`.
#[derive(Debug, Clone)]
struct Numeric<T: Scalar> {
    /// Shared by the factors made from one analysis ([`SparseCholesky::refactored`]).
    symbolic: std::sync::Arc<Symbolic>,
    /// The supernodes' dense blocks, column-major, at `symbolic.value_offsets`.
    values: Vec<T>,
}

/// The pattern of a complex matrix as a real one (the orderings read patterns).
fn pattern_of(a: &ComplexCsr) -> Csr {
    crate::sparse::csr_from_parts(a.shape(), a.indptr().raw_storage().to_vec(), a.indices().to_vec(), vec![1.0; a.nnz()])
}

impl SparseCholesky {
    /// Orders, analyses and factors `a` (square, symmetric to
    /// [`SYMMETRY_TOLERANCE`] of its largest entry, positive definite); the
    /// complex form of `a` when it has one exactly (see the module notes).
    pub fn new(a: &Csr) -> Result<Self, SolveError> {
        square(a.rows(), a.cols())?;
        // One triangle is read: rounding-level differences (assembled Hessians) are
        // accepted, anything larger is a matrix that is not symmetric.
        let largest = a.data().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if crate::sparse::asymmetry(a) > SYMMETRY_TOLERANCE * largest {
            check_symmetric(a)?;
        }
        if a.data().iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite("matrix"));
        }
        let factor = match exact_hermitian(a) {
            Some(complex) => {
                let mut numeric = Numeric::analyse(&pattern_of(&complex));
                numeric.factor_values(complex.data()).map_err(paired_column)?;
                Factor::Complex(numeric)
            }
            None => {
                let mut numeric = Numeric::analyse(a);
                numeric.factor_values(a.data())?;
                Factor::Real(numeric)
            }
        };
        Ok(Self { indptr: a.indptr().raw_storage().to_vec(), indices: a.indices().to_vec(), hermitian: false, factor })
    }

    /// Orders, analyses and factors the complex Hermitian positive definite
    /// `a` (both triangles stored, exactly conjugate), as [`SparseCholesky::new`]
    /// factors the complex form it finds in a real one; solves take the real
    /// form's interleaved (re, im) vectors.
    pub(crate) fn hermitian(a: &ComplexCsr) -> Result<Self, SolveError> {
        check_hermitian(a)?;
        let mut numeric = Numeric::analyse(&pattern_of(a));
        numeric.factor_values(a.data()).map_err(paired_column)?;
        Ok(Self {
            indptr: a.indptr().raw_storage().to_vec(),
            indices: a.indices().to_vec(),
            hermitian: true,
            factor: Factor::Complex(numeric),
        })
    }

    /// [`SparseCholesky::refactor`] for a factor made by [`SparseCholesky::hermitian`].
    pub(crate) fn refactor_hermitian(&mut self, a: &ComplexCsr) -> Result<(), SolveError> {
        self.require_pattern(true, 2 * a.rows(), a.indptr().raw_storage(), a.indices())?;
        check_hermitian(a)?;
        match &mut self.factor {
            Factor::Complex(numeric) => numeric.factor_values(a.data()).map_err(paired_column),
            Factor::Real(_) => Err(SolveError::DimensionMismatch("internal: a Hermitian factor with real values".into())),
        }
    }

    /// Factors new values on the pattern the factor was analysed for. A
    /// complex factor whose new matrix is no longer exactly of complex form is
    /// analysed again as a real one.
    pub fn refactor(&mut self, a: &Csr) -> Result<(), SolveError> {
        square(a.rows(), a.cols())?;
        self.require_pattern(false, a.rows(), a.indptr().raw_storage(), a.indices())?;
        if a.data().iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite("matrix"));
        }
        match &mut self.factor {
            Factor::Real(numeric) => numeric.factor_values(a.data()),
            Factor::Complex(numeric) => match exact_hermitian(a) {
                // The same real pattern has the same block pattern.
                Some(complex) => numeric.factor_values(complex.data()).map_err(paired_column),
                None => {
                    *self = Self::new(a)?;
                    Ok(())
                }
            },
        }
    }

    /// Refuses a refactorization of another kind (complex Hermitian or real),
    /// size (in real unknowns) or pattern than this factor was analysed for.
    fn require_pattern(&self, hermitian: bool, rows: usize, indptr: &[u32], indices: &[u32]) -> Result<(), SolveError> {
        if hermitian != self.hermitian || rows != self.rows() || indptr != self.indptr.as_slice() || indices != self.indices.as_slice() {
            return Err(SolveError::DimensionMismatch("refactor needs a matrix with the pattern the factor was analysed for".into()));
        }
        Ok(())
    }

    /// The factor of `a`, a matrix with the pattern this factor was analysed
    /// for, on this factor's analysis (shared, not copied; nor are the
    /// values): as a clone followed by [`SparseCholesky::refactor`], without
    /// copying values that are overwritten.
    pub fn refactored(&self, a: &Csr) -> Result<Self, SolveError> {
        let factor = match &self.factor {
            Factor::Real(numeric) => Factor::Real(Numeric::on(numeric.symbolic.clone())),
            Factor::Complex(numeric) => Factor::Complex(Numeric::on(numeric.symbolic.clone())),
        };
        let mut fresh = Self { indptr: self.indptr.clone(), indices: self.indices.clone(), hermitian: self.hermitian, factor };
        fresh.refactor(a)?;
        Ok(fresh)
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        match &self.factor {
            Factor::Real(numeric) => numeric.symbolic.n,
            Factor::Complex(numeric) => 2 * numeric.symbolic.n,
        }
    }

    /// Whether the complex form of the matrix was factored (see the module notes).
    pub fn is_complex(&self) -> bool {
        matches!(self.factor, Factor::Complex(_))
    }

    /// Stored entries of L (its fill, the explicit zeros of relaxed
    /// supernodes included): complex entries for a complex factor.
    pub fn factor_nnz(&self) -> usize {
        match &self.factor {
            Factor::Real(numeric) => numeric.factor_nnz(),
            Factor::Complex(numeric) => numeric.factor_nnz(),
        }
    }

    /// Multiply-adds of one numeric factorization: a column with c entries
    /// below its diagonal updates the lower triangles of later columns with
    /// c (c + 1) / 2 products (explicit zeros of relaxed supernodes counted).
    /// Complex ones, four real each, for a complex factor.
    pub fn multiply_adds(&self) -> f64 {
        match &self.factor {
            Factor::Real(numeric) => numeric.multiply_adds(),
            Factor::Complex(numeric) => numeric.multiply_adds(),
        }
    }

    /// Solves A x = b.
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, SolveError> {
        if b.len() != self.rows() {
            return Err(SolveError::DimensionMismatch(format!(
                "the matrix has {} rows but the right-hand side has length {}",
                self.rows(),
                b.len()
            )));
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite("right-hand side"));
        }
        Ok(match &self.factor {
            Factor::Real(numeric) => numeric.solve(b),
            Factor::Complex(numeric) => numeric.solve(as_complex(b)).into_iter().flat_map(|z| [z.re, z.im]).collect(),
        })
    }
}

/// Refuses a matrix that is not square.
pub(super) fn square(rows: usize, cols: usize) -> Result<(), SolveError> {
    if rows != cols {
        return Err(SolveError::DimensionMismatch(format!("a Cholesky factorization needs a square matrix, got {rows}×{cols}")));
    }
    Ok(())
}

/// Refuses a complex matrix that is not finite or not exactly Hermitian
/// (in that order: a NaN is not equal to its own conjugate).
fn check_hermitian(a: &ComplexCsr) -> Result<(), SolveError> {
    if a.data().iter().any(|v| !(v.re.is_finite() && v.im.is_finite())) {
        return Err(SolveError::NonFinite("matrix"));
    }
    if !crate::sparse::is_hermitian(a) {
        return Err(SolveError::DimensionMismatch(
            "a Hermitian factorization needs a square matrix equal to its conjugate transpose".into(),
        ));
    }
    Ok(())
}

/// A failed pivot of the complex form, reported at the first of its node's two real columns.
fn paired_column(error: SolveError) -> SolveError {
    match error {
        SolveError::Factorization { column, pivot } => SolveError::Factorization { column: 2 * column, pivot },
        other => other,
    }
}

impl<T: dense::Tile> Numeric<T> {
    /// The symbolic analysis of `pattern`, with room for the factor's values.
    fn analyse(pattern: &Csr) -> Self {
        Self::on(std::sync::Arc::new(Symbolic::of(pattern)))
    }

    /// Room for the values of a factor with the analysis `symbolic`.
    fn on(symbolic: std::sync::Arc<Symbolic>) -> Self {
        // Zeroed block by block as the factorization reaches them (`factor_values`).
        let values = Vec::with_capacity(symbolic.value_count());
        Self { symbolic, values }
    }

    /// The left-looking supernodal factorization of the matrix whose stored
    /// values are `values`. The factor has its full size afterwards, also
    /// after a failed pivot (zeros from there on).
    fn factor_values(&mut self, values: &[T]) -> Result<(), SolveError> {
        let result = self.factor_blocks(values);
        if result.is_err() {
            self.values.resize(self.symbolic.value_count(), T::default());
        }
        result
    }

    /// [`Numeric::factor_values`] up to the first failed pivot. Each
    /// supernode's block is zeroed just before its entries are assembled into
    /// it, while it is about to be read anyway, rather than in a pass of its
    /// own over the whole factor.
    fn factor_blocks(&mut self, values: &[T]) -> Result<(), SolveError> {
        let sym = &self.symbolic;
        let ns = sym.supernodes();
        // Local row of each global row in the supernode being factored.
        let mut local = vec![0u32; sym.n];
        // Descendants waiting to update supernode s: a linked list from head[s]
        // through next[]; next_row[d] is where d's rows of that update start.
        let (mut head, mut next, mut next_row) = (vec![NONE; ns], vec![NONE; ns], vec![0usize; ns]);
        // The packed rows of the panel being multiplied (`dense::lower_products`).
        let mut packed = Vec::new();
        // The local rows in s's block of the rows of the descendant being applied.
        let mut local_rows: Vec<u32> = Vec::new();
        self.values.clear();
        for s in 0..ns {
            let (f, l) = sym.columns(s);
            let rows = sym.rows_of(s);
            let height = rows.len();
            for (q, &g) in rows.iter().enumerate() {
                local[g as usize] = q as u32;
            }
            self.values.resize(sym.value_offsets[s + 1], T::default());
            let (done, rest) = self.values.split_at_mut(sym.value_offsets[s]);
            let block = &mut rest[..height * (l - f)];
            for j in f..l {
                for q in sym.lower_offsets[j] as usize..sym.lower_offsets[j + 1] as usize {
                    // Row perm[j] of A at new column r ≥ j holds C_jr = conj(C_rj).
                    block[(j - f) * height + local[sym.lower_rows[q] as usize] as usize] += values[sym.lower_source[q] as usize].conj();
                }
            }
            let mut d = head[s];
            while d != NONE {
                let d_us = d as usize;
                let following = next[d_us];
                let d_rows = sym.rows_of(d_us);
                let (df, dl) = sym.columns(d_us);
                let d_height = d_rows.len();
                let start = next_row[d_us];
                let inside = d_rows[start..].iter().take_while(|&&r| (r as usize) < l).count();
                let d_block = &done[sym.value_offsets[d_us]..sym.value_offsets[d_us] + d_height * (dl - df)];
                let below = dense::Panel { values: d_block, ld: d_height, offset: start, rows: d_height - start, width: dl - df };
                // Looked up once per descendant, not once per tile.
                local_rows.clear();
                local_rows.extend(d_rows[start..].iter().map(|&r| local[r as usize]));
                // s's own columns lead its rows, so a column's local row is its offset in the block.
                let (rows_at, columns_at) = (|i: usize| local_rows[i] as usize, |j: usize| local_rows[j] as usize * height);
                dense::lower_products(below, inside, block, rows_at, columns_at, &mut packed);
                let after = start + inside;
                if after < d_height {
                    let t = sym.column_super[d_rows[after] as usize] as usize;
                    next_row[d_us] = after;
                    next[d_us] = head[t];
                    head[t] = d;
                }
                d = following;
            }
            let diagonal = |j: usize| {
                let q = sym.lower_offsets[f + j] as usize;
                if q < sym.lower_offsets[f + j + 1] as usize && sym.lower_rows[q] as usize == f + j {
                    values[sym.lower_source[q] as usize].real()
                } else {
                    0.0
                }
            };
            dense::factor_trapezoid(block, height, l - f, diagonal, &mut packed)
                .map_err(|(j, pivot)| SolveError::Factorization { column: sym.perm[f + j] as usize, pivot })?;
            let width = l - f;
            if width < height {
                let t = sym.column_super[rows[width] as usize] as usize;
                next_row[s] = width;
                next[s] = head[t];
                head[t] = s as u32;
            }
        }
        Ok(())
    }

    /// Stored entries of L.
    fn factor_nnz(&self) -> usize {
        (0..self.symbolic.supernodes())
            .map(|s| {
                let (f, l) = self.symbolic.columns(s);
                let (w, h) = (l - f, self.symbolic.rows_of(s).len());
                w * h - w * (w - 1) / 2
            })
            .sum()
    }

    /// Multiply-adds of one numeric factorization.
    fn multiply_adds(&self) -> f64 {
        (0..self.symbolic.supernodes())
            .map(|s| {
                let (f, l) = self.symbolic.columns(s);
                let h = self.symbolic.rows_of(s).len();
                (0..l - f)
                    .map(|j| {
                        let below = (h - j - 1) as f64;
                        below * (below + 1.0) / 2.0
                    })
                    .sum::<f64>()
            })
            .sum()
    }

    /// x with P A Pᵀ (P x) = P b, by forward substitution with L and backward with Lᴴ.
    fn solve(&self, b: &[T]) -> Vec<T> {
        self.backward(self.forward(b))
    }

    /// y = L⁻¹ P b, in the factor's (new) order.
    fn forward(&self, b: &[T]) -> Vec<T> {
        let sym = &self.symbolic;
        let mut y: Vec<T> = sym.perm.iter().map(|&old| b[old as usize]).collect();
        for s in 0..sym.supernodes() {
            self.forward_supernode(s, &mut y);
        }
        y
    }

    /// The forward substitution of supernode s's columns into `y` (new order).
    fn forward_supernode(&self, s: usize, y: &mut [T]) {
        let sym = &self.symbolic;
        let (f, l) = sym.columns(s);
        let rows = sym.rows_of(s);
        let h = rows.len();
        let block = &self.values[sym.value_offsets[s]..sym.value_offsets[s] + h * (l - f)];
        for j in 0..l - f {
            let column = &block[j * h..(j + 1) * h];
            let yj = y[f + j] * (1.0 / column[j].real());
            y[f + j] = yj;
            // A zero stays zero and updates nothing: with a sparse
            // right-hand side (a heat source, a unit reaction) the forward
            // pass only works along the source's path up the elimination tree.
            if yj == T::default() {
                continue;
            }
            for (&r, &v) in rows[j + 1..].iter().zip(&column[j + 1..]) {
                y[r as usize] -= v * yj;
            }
        }
    }

    /// x = Pᵀ L⁻ᴴ y, in the matrix's (old) order.
    fn backward(&self, mut y: Vec<T>) -> Vec<T> {
        let sym = &self.symbolic;
        for s in (0..sym.supernodes()).rev() {
            let (f, l) = sym.columns(s);
            let rows = sym.rows_of(s);
            let h = rows.len();
            let block = &self.values[sym.value_offsets[s]..sym.value_offsets[s] + h * (l - f)];
            for j in (0..l - f).rev() {
                let column = &block[j * h..(j + 1) * h];
                let mut sum = y[f + j];
                for (&r, &v) in rows[j + 1..].iter().zip(&column[j + 1..]) {
                    sum -= v.conj() * y[r as usize];
                }
                y[f + j] = sum * (1.0 / column[j].real());
            }
        }
        let mut x = vec![T::default(); sym.n];
        for (new, &old) in sym.perm.iter().enumerate() {
            x[old as usize] = y[new];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3×3 complex tridiagonal matrix with diagonal 4 and couplings `above`
    /// (row i, column i + 1) and `below` (row i + 1, column i).
    fn tridiagonal(above: Complex, below: Complex) -> ComplexCsr {
        let mut tri = sprs::TriMatI::<Complex, u32>::new((3, 3));
        for i in 0..3 {
            tri.add_triplet(i, i, Complex::new(4.0, 0.0));
        }
        for i in 0..2 {
            tri.add_triplet(i, i + 1, above);
            tri.add_triplet(i + 1, i, below);
        }
        tri.to_csr()
    }

    /// The Hermitian factorization reads one triangle, so a complex matrix
    /// whose triangles are not conjugate (a transpose instead, as a complex
    /// symmetric matrix has) is refused, new and refactored, before it
    /// would solve another matrix; a NaN coupling is named as such.
    #[test]
    fn a_complex_matrix_that_is_not_hermitian_is_refused() {
        let z = Complex::new(1.0, 0.5);
        let mut factor = SparseCholesky::hermitian(&tridiagonal(z, z.conj())).unwrap();
        let symmetric = tridiagonal(z, z);
        assert!(matches!(SparseCholesky::hermitian(&symmetric), Err(SolveError::DimensionMismatch(_))));
        assert!(matches!(factor.refactor_hermitian(&symmetric), Err(SolveError::DimensionMismatch(_))));
        let nan = Complex::new(f64::NAN, 0.0);
        assert!(matches!(SparseCholesky::hermitian(&tridiagonal(nan, nan)), Err(SolveError::NonFinite("matrix"))));
        factor.refactor_hermitian(&tridiagonal(z.conj(), z)).unwrap();
    }
}
