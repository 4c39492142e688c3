//! Sparse Cholesky factorization P A Pᵀ = L Lᵀ of a symmetric positive
//! definite matrix, for systems solved many times with one matrix.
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

mod dense;
mod symbolic;

use super::{check_symmetric, SolveError, SYMMETRY_TOLERANCE};
use crate::sparse::Csr;
use symbolic::Symbolic;

const NONE: u32 = u32::MAX;

/// A sparse Cholesky factor with its ordering and symbolic analysis.
#[derive(Debug, Clone)]
pub struct SparseCholesky {
    symbolic: Symbolic,
    /// The pattern of the matrix it was analysed for (refactor checks it).
    indptr: Vec<u32>,
    indices: Vec<u32>,
    /// The supernodes' dense blocks, column-major, at `symbolic.value_offsets`.
    values: Vec<f64>,
}

impl SparseCholesky {
    /// Orders, analyses and factors `a` (square, symmetric to
    /// [`SYMMETRY_TOLERANCE`] of its largest entry, positive definite).
    pub fn new(a: &Csr) -> Result<Self, SolveError> {
        let n = a.rows();
        if a.cols() != n {
            return Err(SolveError::DimensionMismatch(format!("a Cholesky factorization needs a square matrix, got {}×{}", n, a.cols())));
        }
        // One triangle is read: rounding-level differences (assembled Hessians) are
        // accepted, anything larger is a matrix that is not symmetric.
        let largest = a.data().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if crate::sparse::asymmetry(a) > SYMMETRY_TOLERANCE * largest {
            check_symmetric(a)?;
        }
        let symbolic = Symbolic::of(a);
        let size = symbolic.value_offsets[symbolic.supernodes()];
        let mut factor =
            Self { symbolic, indptr: a.indptr().raw_storage().to_vec(), indices: a.indices().to_vec(), values: vec![0.0; size] };
        factor.factor_values(a.data())?;
        Ok(factor)
    }

    /// Factors new values on the pattern the factor was analysed for.
    pub fn refactor(&mut self, a: &Csr) -> Result<(), SolveError> {
        let same = a.rows() == self.symbolic.n
            && a.cols() == self.symbolic.n
            && a.indptr().raw_storage() == self.indptr.as_slice()
            && a.indices() == self.indices.as_slice();
        if !same {
            return Err(SolveError::DimensionMismatch("refactor needs a matrix with the pattern the factor was analysed for".into()));
        }
        self.factor_values(a.data())
    }

    /// The left-looking supernodal factorization of the matrix whose stored values are `values`.
    fn factor_values(&mut self, values: &[f64]) -> Result<(), SolveError> {
        if values.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite("matrix"));
        }
        let sym = &self.symbolic;
        let ns = sym.supernodes();
        // Local row of each global row in the supernode being factored.
        let mut local = vec![0u32; sym.n];
        // Descendants waiting to update supernode s: a linked list from head[s]
        // through next[]; next_row[d] is where d's rows of that update start.
        let (mut head, mut next, mut next_row) = (vec![NONE; ns], vec![NONE; ns], vec![0usize; ns]);
        self.values.fill(0.0);
        for s in 0..ns {
            let (f, l) = sym.columns(s);
            let rows = sym.rows_of(s);
            let height = rows.len();
            for (q, &g) in rows.iter().enumerate() {
                local[g as usize] = q as u32;
            }
            let (done, rest) = self.values.split_at_mut(sym.value_offsets[s]);
            let block = &mut rest[..height * (l - f)];
            for j in f..l {
                for q in sym.lower_offsets[j] as usize..sym.lower_offsets[j + 1] as usize {
                    block[(j - f) * height + local[sym.lower_rows[q] as usize] as usize] += values[sym.lower_source[q] as usize];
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
                let targets = &d_rows[start..];
                dense::lower_products(below, inside, |i, j, v| {
                    block[(targets[j] as usize - f) * height + local[targets[i] as usize] as usize] -= v;
                });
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
                    values[sym.lower_source[q] as usize]
                } else {
                    0.0
                }
            };
            dense::factor_trapezoid(block, height, l - f, diagonal)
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

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.symbolic.n
    }

    /// Stored entries of L (its fill, the explicit zeros of relaxed supernodes included).
    pub fn factor_nnz(&self) -> usize {
        (0..self.symbolic.supernodes())
            .map(|s| {
                let (f, l) = self.symbolic.columns(s);
                let (w, h) = (l - f, self.symbolic.rows_of(s).len());
                w * h - w * (w - 1) / 2
            })
            .sum()
    }

    /// Multiply-adds of one numeric factorization (Σ over columns of its entries²).
    pub fn flops(&self) -> f64 {
        (0..self.symbolic.supernodes())
            .map(|s| {
                let (f, l) = self.symbolic.columns(s);
                let h = self.symbolic.rows_of(s).len();
                (0..l - f).map(|j| ((h - j) as f64).powi(2)).sum::<f64>()
            })
            .sum()
    }

    /// Solves A x = b.
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, SolveError> {
        let sym = &self.symbolic;
        if b.len() != sym.n {
            return Err(SolveError::DimensionMismatch(format!(
                "the matrix has {} rows but the right-hand side has length {}",
                sym.n,
                b.len()
            )));
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite("right-hand side"));
        }
        let mut y: Vec<f64> = sym.perm.iter().map(|&old| b[old as usize]).collect();
        for s in 0..sym.supernodes() {
            let (f, l) = sym.columns(s);
            let rows = sym.rows_of(s);
            let h = rows.len();
            let block = &self.values[sym.value_offsets[s]..sym.value_offsets[s] + h * (l - f)];
            for j in 0..l - f {
                let column = &block[j * h..(j + 1) * h];
                let yj = y[f + j] / column[j];
                y[f + j] = yj;
                // A zero stays zero and updates nothing: with a sparse
                // right-hand side (a heat source, a unit reaction) the forward
                // pass only works along the source's path up the elimination tree.
                if yj == 0.0 {
                    continue;
                }
                for (&r, &v) in rows[j + 1..].iter().zip(&column[j + 1..]) {
                    y[r as usize] -= v * yj;
                }
            }
        }
        for s in (0..sym.supernodes()).rev() {
            let (f, l) = sym.columns(s);
            let rows = sym.rows_of(s);
            let h = rows.len();
            let block = &self.values[sym.value_offsets[s]..sym.value_offsets[s] + h * (l - f)];
            for j in (0..l - f).rev() {
                let column = &block[j * h..(j + 1) * h];
                let mut sum = y[f + j];
                for (&r, &v) in rows[j + 1..].iter().zip(&column[j + 1..]) {
                    sum -= v * y[r as usize];
                }
                y[f + j] = sum / column[j];
            }
        }
        let mut x = vec![0.0; sym.n];
        for (new, &old) in sym.perm.iter().enumerate() {
            x[old as usize] = y[new];
        }
        Ok(x)
    }
}
