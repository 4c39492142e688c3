//! Sparse Cholesky factorization P A Pᵀ = L Lᵀ of a symmetric positive
//! definite matrix, for systems solved many times with one matrix.
//!
//! The ordering P is nested dissection ([`super::ordering`]); the symbolic
//! analysis (elimination tree, column counts, the pattern of L) is done once
//! and reused by [`SparseCholesky::refactor`] for new values on the same
//! pattern (Newton steps, time steps). The numeric factorization is the
//! up-looking algorithm (row k of L from a sparse triangular solve along the
//! elimination tree; Davis, *Direct Methods for Sparse Linear Systems*, 2006,
//! §4.8), and a solve is one forward and one backward substitution.

use super::ordering::nested_dissection;
use super::{check_symmetric, SolveError, SYMMETRY_TOLERANCE};
use crate::sparse::Csr;

const NONE: u32 = u32::MAX;

/// A sparse Cholesky factor with its ordering and symbolic analysis.
#[derive(Debug, Clone)]
pub struct SparseCholesky {
    n: usize,
    /// New index → old index.
    perm: Vec<u32>,
    /// Elimination tree of P A Pᵀ (`NONE` at roots).
    parent: Vec<u32>,
    /// Column k of the upper triangle of P A Pᵀ: rows `upper_rows[upper_offsets[k]..]`
    /// (all < k), values read from `a.data()[upper_source[..]]`; the diagonal from `diagonal_source[k]`.
    upper_offsets: Vec<u32>,
    upper_rows: Vec<u32>,
    upper_source: Vec<u32>,
    diagonal_source: Vec<u32>,
    /// The pattern of the matrix it was analysed for (refactor checks it).
    indptr: Vec<u32>,
    indices: Vec<u32>,
    /// L by columns, the diagonal first in each.
    lp: Vec<usize>,
    li: Vec<u32>,
    lx: Vec<f64>,
}

impl SparseCholesky {
    /// Orders, analyses and factors `a` (square, symmetric to
    /// [`SYMMETRY_TOLERANCE`] of its largest entry, positive definite).
    pub fn new(a: &Csr) -> Result<Self, SolveError> {
        let mut factor = Self::analyse(a)?;
        factor.factor_values(a.data())?;
        Ok(factor)
    }

    /// The ordering and symbolic analysis of `a`, without numbers.
    fn analyse(a: &Csr) -> Result<Self, SolveError> {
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
        let perm = nested_dissection(a);
        let mut inverse = vec![0u32; n];
        for (new, &old) in perm.iter().enumerate() {
            inverse[old as usize] = new as u32;
        }
        // The upper triangle of C = P A Pᵀ by columns: column k holds row perm[k] of A (A is symmetric).
        let (indptr, indices) = (a.indptr().raw_storage().to_vec(), a.indices());
        let mut upper_offsets = Vec::with_capacity(n + 1);
        let (mut upper_rows, mut upper_source) = (Vec::with_capacity(a.nnz() / 2 + n), Vec::with_capacity(a.nnz() / 2 + n));
        let mut diagonal_source = vec![NONE; n];
        upper_offsets.push(0);
        for k in 0..n {
            let row = perm[k] as usize;
            for p in indptr[row] as usize..indptr[row + 1] as usize {
                let j = inverse[indices[p] as usize] as usize;
                if j < k {
                    upper_rows.push(j as u32);
                    upper_source.push(p as u32);
                } else if j == k {
                    diagonal_source[k] = p as u32;
                }
            }
            upper_offsets.push(upper_rows.len() as u32);
        }
        let mut factor = Self {
            n,
            perm,
            parent: vec![NONE; n],
            upper_offsets,
            upper_rows,
            upper_source,
            diagonal_source,
            indptr,
            indices: indices.to_vec(),
            lp: Vec::new(),
            li: Vec::new(),
            lx: Vec::new(),
        };
        factor.elimination_tree();
        factor.column_counts();
        Ok(factor)
    }

    /// Liu's algorithm with path compression.
    fn elimination_tree(&mut self) {
        let mut ancestor = vec![NONE; self.n];
        for k in 0..self.n {
            for q in self.upper_offsets[k] as usize..self.upper_offsets[k + 1] as usize {
                let mut i = self.upper_rows[q];
                while i != NONE && (i as usize) < k {
                    let next = ancestor[i as usize];
                    ancestor[i as usize] = k as u32;
                    if next == NONE {
                        self.parent[i as usize] = k as u32;
                    }
                    i = next;
                }
            }
        }
    }

    fn upper(&self, k: usize) -> &[u32] {
        &self.upper_rows[self.upper_offsets[k] as usize..self.upper_offsets[k + 1] as usize]
    }

    /// The nonzero pattern of row k of L (without the diagonal), in an order
    /// where every node precedes its ancestors, written to `stack[top..]`.
    /// Each path is first written at the bottom of `stack` (the pattern so
    /// far, at the top, never meets it: together they are at most n nodes).
    fn row_pattern(&self, k: usize, flag: &mut [u32], stack: &mut [u32]) -> usize {
        let mut top = self.n;
        flag[k] = k as u32;
        for &row in self.upper(k) {
            let mut i = row;
            let mut len = 0;
            while flag[i as usize] != k as u32 {
                stack[len] = i;
                len += 1;
                flag[i as usize] = k as u32;
                i = self.parent[i as usize];
            }
            while len > 0 {
                len -= 1;
                top -= 1;
                stack[top] = stack[len];
            }
        }
        top
    }

    /// Column counts of L from the row patterns, then the column pointers.
    fn column_counts(&mut self) {
        let n = self.n;
        let mut counts = vec![1usize; n];
        let (mut flag, mut stack) = (vec![NONE; n], vec![0u32; n]);
        for k in 0..n {
            let top = self.row_pattern(k, &mut flag, &mut stack);
            for &i in &stack[top..] {
                counts[i as usize] += 1;
            }
        }
        self.lp = Vec::with_capacity(n + 1);
        self.lp.push(0);
        let mut total = 0;
        for count in counts {
            total += count;
            self.lp.push(total);
        }
        self.li = vec![0; self.lp[n]];
        self.lx = vec![0.0; self.lp[n]];
    }

    /// Factors new values on the pattern the factor was analysed for.
    pub fn refactor(&mut self, a: &Csr) -> Result<(), SolveError> {
        let same = a.rows() == self.n
            && a.cols() == self.n
            && a.indptr().raw_storage() == self.indptr.as_slice()
            && a.indices() == self.indices.as_slice();
        if !same {
            return Err(SolveError::DimensionMismatch("refactor needs a matrix with the pattern the factor was analysed for".into()));
        }
        self.factor_values(a.data())
    }

    /// The up-looking numeric factorization of the matrix whose stored values are `values`.
    fn factor_values(&mut self, values: &[f64]) -> Result<(), SolveError> {
        let n = self.n;
        if values.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite("matrix"));
        }
        let mut next: Vec<usize> = self.lp[..n].to_vec();
        let mut x = vec![0.0; n];
        let (mut flag, mut stack) = (vec![NONE; n], vec![0u32; n]);
        for k in 0..n {
            let top = self.row_pattern(k, &mut flag, &mut stack);
            let diagonal = match self.diagonal_source[k] {
                NONE => 0.0,
                p => values[p as usize],
            };
            let start = self.upper_offsets[k] as usize;
            for (q, &row) in self.upper(k).iter().enumerate() {
                x[row as usize] += values[self.upper_source[start + q] as usize];
            }
            let mut d = diagonal;
            for &i in &stack[top..] {
                let i = i as usize;
                let lki = x[i] / self.lx[self.lp[i]];
                x[i] = 0.0;
                for p in self.lp[i] + 1..next[i] {
                    x[self.li[p] as usize] -= self.lx[p] * lki;
                }
                d -= lki * lki;
                self.li[next[i]] = k as u32;
                self.lx[next[i]] = lki;
                next[i] += 1;
            }
            // A pivot that cancels to rounding level is as singular as a negative one.
            if !(d > 1e-14 * diagonal.abs()) || !d.is_finite() {
                return Err(SolveError::Factorization { column: self.perm[k] as usize, pivot: d });
            }
            self.li[next[k]] = k as u32;
            self.lx[next[k]] = d.sqrt();
            next[k] += 1;
        }
        Ok(())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.n
    }

    /// Stored entries of L (its fill).
    pub fn factor_nnz(&self) -> usize {
        self.lp[self.n]
    }

    /// Solves A x = b.
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>, SolveError> {
        if b.len() != self.n {
            return Err(SolveError::DimensionMismatch(format!(
                "the matrix has {} rows but the right-hand side has length {}",
                self.n,
                b.len()
            )));
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite("right-hand side"));
        }
        let mut y: Vec<f64> = self.perm.iter().map(|&old| b[old as usize]).collect();
        for j in 0..self.n {
            let (start, end) = (self.lp[j], self.lp[j + 1]);
            y[j] /= self.lx[start];
            let yj = y[j];
            for p in start + 1..end {
                y[self.li[p] as usize] -= self.lx[p] * yj;
            }
        }
        for j in (0..self.n).rev() {
            let (start, end) = (self.lp[j], self.lp[j + 1]);
            let mut s = y[j];
            for p in start + 1..end {
                s -= self.lx[p] * y[self.li[p] as usize];
            }
            y[j] = s / self.lx[start];
        }
        let mut x = vec![0.0; self.n];
        for (new, &old) in self.perm.iter().enumerate() {
            x[old as usize] = y[new];
        }
        Ok(x)
    }
}
