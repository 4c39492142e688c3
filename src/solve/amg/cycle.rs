//! The multigrid hierarchy of real or complex levels and its symmetric
//! V-cycle: Gauss–Seidel smoothing, restriction, prolongation and a dense
//! Cholesky solve on the coarsest level.

use crate::error::SolveError;
use crate::sparse::{lower_triangle, sparse_dot, spmv, Scalar};
use sprs::CsMatI;

/// One level: the lower triangle of its (Hermitian) matrix, the prolongator
/// from the next coarser level and the restriction Pᴴ.
#[derive(Debug, Clone)]
pub(super) struct Level<T: Scalar> {
    /// Rows of entries j ≤ i; the diagonal, present in every row, is last.
    lower: CsMatI<T, u32>,
    /// 1 / a_ii (real: the matrices are Hermitian).
    inverse_diagonal: Vec<f64>,
    pub(super) p: CsMatI<T, u32>,
    pub(super) r: CsMatI<T, u32>,
}

impl<T: Scalar> Level<T> {
    /// Keeps the lower triangle of `a`, whose diagonal is positive (checked by the caller).
    pub(super) fn new(a: &CsMatI<T, u32>, diagonal: &[f64], p: CsMatI<T, u32>, r: CsMatI<T, u32>) -> Self {
        Self { lower: lower_triangle(a), inverse_diagonal: diagonal.iter().map(|d| 1.0 / d).collect(), p, r }
    }

    fn rows(&self) -> usize {
        self.lower.rows()
    }
}

/// Scratch vectors of one level: the residual (fine size), the restricted
/// residual and the coarse correction (coarse size).
#[derive(Debug, Clone, Default)]
struct Workspace<T> {
    residual: Vec<T>,
    coarse_rhs: Vec<T>,
    coarse_x: Vec<T>,
}

/// Levels finest first, and the Cholesky factor of the coarsest matrix.
#[derive(Debug, Clone)]
pub(super) struct Hierarchy<T: Scalar> {
    levels: Vec<Level<T>>,
    coarsest: CsMatI<T, u32>,
    workspace: std::cell::RefCell<Vec<Workspace<T>>>,
    coarse_size: usize,
    /// Row-major lower factor L of the coarsest matrix (regularized), A = L Lᴴ.
    coarse_factor: Vec<T>,
}

impl<T: Scalar> Hierarchy<T> {
    /// Factors the coarsest matrix (with a tiny diagonal regularization, so
    /// that singular closed-mesh operators work) below the given levels.
    pub(super) fn new(levels: Vec<Level<T>>, coarsest: CsMatI<T, u32>) -> Result<Self, SolveError> {
        let m = coarsest.rows();
        let mut dense = vec![T::default(); m * m];
        for (i, row) in coarsest.outer_iterator().enumerate() {
            for (j, &v) in row.iter() {
                dense[i * m + j] = v;
            }
        }
        let scale = (0..m).map(|i| dense[i * m + i].real().abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        for i in 0..m {
            dense[i * m + i] += T::from_real(1e-10 * scale);
        }
        // Dense Cholesky A = L Lᴴ, lower factor in place.
        for j in 0..m {
            let mut d = dense[j * m + j].real();
            for k in 0..j {
                d -= dense[j * m + k].norm_sqr();
            }
            if !(d > 0.0) {
                return Err(SolveError::Preconditioner("AMG coarse matrix is not positive definite".into()));
            }
            let d = d.sqrt();
            dense[j * m + j] = T::from_real(d);
            for i in j + 1..m {
                let mut s = dense[i * m + j];
                for k in 0..j {
                    s -= dense[i * m + k] * dense[j * m + k].conj();
                }
                dense[i * m + j] = s * (1.0 / d);
            }
        }
        let sizes: Vec<usize> = levels.iter().map(Level::rows).chain([m]).collect();
        let workspace = sizes
            .windows(2)
            .map(|pair| Workspace {
                residual: vec![T::default(); pair[0]],
                coarse_rhs: vec![T::default(); pair[1]],
                coarse_x: vec![T::default(); pair[1]],
            })
            .collect();
        Ok(Self { levels, coarsest, workspace: std::cell::RefCell::new(workspace), coarse_size: m, coarse_factor: dense })
    }

    /// Unknowns per level, finest first, the coarsest included.
    pub(super) fn level_sizes(&self) -> Vec<usize> {
        self.levels.iter().map(Level::rows).chain([self.coarse_size]).collect()
    }

    /// Entries of every level's matrix (both triangles), finest first.
    pub(super) fn level_entries(&self) -> Vec<usize> {
        self.levels.iter().map(|l| 2 * l.lower.nnz() - l.rows()).chain([self.coarsest.nnz()]).collect()
    }

    /// One symmetric V-cycle from z = 0: z ≈ A⁻¹ r.
    pub(super) fn apply(&self, r: &[T], z: &mut [T]) {
        let mut workspace = self.workspace.borrow_mut();
        self.vcycle(0, r, z, &mut workspace);
    }

    fn coarse_solve(&self, b: &[T], x: &mut [T]) {
        let (m, l) = (self.coarse_size, &self.coarse_factor);
        for i in 0..m {
            let mut s = b[i];
            for k in 0..i {
                s -= l[i * m + k] * x[k];
            }
            x[i] = s * (1.0 / l[i * m + i].real());
        }
        for i in (0..m).rev() {
            let mut s = x[i];
            for k in i + 1..m {
                s -= l[k * m + i].conj() * x[k];
            }
            x[i] = s * (1.0 / l[i * m + i].real());
        }
    }

    /// Forward Gauss–Seidel from x = 0 and the residual b − A x, in one pass
    /// over the lower triangle: from a zero start the sweep reads only the
    /// strictly lower part of each row, and the residual of a forward sweep
    /// is −(strictly upper part) · x, whose entries a_ij = conj(a_ji) are the
    /// lower parts of the later rows, scattered as each x_j is found.
    fn presmooth(level: &Level<T>, b: &[T], x: &mut [T], residual: &mut [T]) {
        let n = level.rows();
        let indptr = level.lower.indptr();
        let indptr = indptr.raw_storage();
        let (indices, values) = (level.lower.indices(), level.lower.data());
        assert!(b.len() == n && x.len() == n && residual.len() == n && indptr.len() == n + 1);
        residual.fill(T::default());
        for j in 0..n {
            // SAFETY: sprs guarantees indptr is monotone within the index and
            // value arrays and every column index is < n; every row ends with
            // its diagonal, so start ≤ diagonal < end; b, x and the residual
            // have length n.
            unsafe {
                let (start, diagonal) = (*indptr.get_unchecked(j) as usize, *indptr.get_unchecked(j + 1) as usize - 1);
                let lower = sparse_dot(values, indices, x, start, diagonal);
                let xj = (*b.get_unchecked(j) - lower) * *level.inverse_diagonal.get_unchecked(j);
                *x.get_unchecked_mut(j) = xj;
                for k in start..diagonal {
                    *residual.get_unchecked_mut(*indices.get_unchecked(k) as usize) -= values.get_unchecked(k).conj() * xj;
                }
            }
        }
    }

    /// One backward Gauss–Seidel sweep (the adjoint of the forward one, so
    /// the V-cycle is symmetric), also in one pass over the lower triangle:
    /// row i's strictly lower part gathers the old x_j (j < i), and its
    /// entries, conjugated, scatter the new x_i into `upper`, the sums
    /// Σ_{k>j} a_jk x_k that the rows j < i still need.
    fn postsmooth(level: &Level<T>, b: &[T], x: &mut [T], upper: &mut [T]) {
        let n = level.rows();
        let indptr = level.lower.indptr();
        let indptr = indptr.raw_storage();
        let (indices, values) = (level.lower.indices(), level.lower.data());
        assert!(b.len() == n && x.len() == n && upper.len() == n && indptr.len() == n + 1);
        upper.fill(T::default());
        for i in (0..n).rev() {
            // SAFETY: as in `presmooth`.
            unsafe {
                let (start, diagonal) = (*indptr.get_unchecked(i) as usize, *indptr.get_unchecked(i + 1) as usize - 1);
                let lower = sparse_dot(values, indices, x, start, diagonal);
                let xi = (*b.get_unchecked(i) - lower - *upper.get_unchecked(i)) * *level.inverse_diagonal.get_unchecked(i);
                *x.get_unchecked_mut(i) = xi;
                for k in start..diagonal {
                    *upper.get_unchecked_mut(*indices.get_unchecked(k) as usize) += values.get_unchecked(k).conj() * xi;
                }
            }
        }
    }

    fn vcycle(&self, k: usize, b: &[T], x: &mut [T], workspace: &mut [Workspace<T>]) {
        if k == self.levels.len() {
            self.coarse_solve(b, x);
            return;
        }
        let level = &self.levels[k];
        let (work, coarser) = workspace.split_first_mut().unwrap_or_else(|| unreachable!("one workspace per level above the coarsest"));
        Self::presmooth(level, b, x, &mut work.residual);
        spmv(&level.r, &work.residual, &mut work.coarse_rhs);
        self.vcycle(k + 1, &work.coarse_rhs, &mut work.coarse_x, coarser);
        spmv(&level.p, &work.coarse_x, &mut work.residual);
        x.iter_mut().zip(&work.residual).for_each(|(x, c)| *x += *c);
        Self::postsmooth(level, b, x, &mut work.residual);
    }
}
