//! The multigrid hierarchy of real or complex levels and its symmetric
//! V-cycle: Gauss–Seidel smoothing, restriction, prolongation and, on the
//! coarsest level, a dense Cholesky solve when that level is small
//! ([`MAX_DENSE_COARSE`] unknowns) or a symmetric Gauss–Seidel sweep when
//! coarsening stopped early (weakly coupled, diagonally dominant rows that
//! no aggregate takes, where smoothing alone converges).

use super::blocks::BlockSmoother;
use crate::error::SolveError;
use crate::sparse::{galerkin, lower_triangle, spmv, Scalar};
use sprs::CsMatI;

/// Largest coarsest level factored densely (m³/3 flops, m² values); a
/// larger one, left by coarsening that stalled, is smoothed instead.
pub(super) const MAX_DENSE_COARSE: usize = 1000;

/// The Gauss–Seidel smoother of one (Hermitian) matrix: its lower triangle
/// and inverse diagonal.
#[derive(Debug, Clone)]
pub(super) struct Smoother<T: Scalar> {
    /// Rows of entries j ≤ i; the diagonal, present in every row, is last.
    /// Built by [`lower_triangle`], so its indptr starts at 0 and every row
    /// range lies within the index and value arrays (what `relax_row`'s
    /// unchecked reads rely on).
    lower: CsMatI<T, u32>,
    /// 1 / a_ii (real: the matrices are Hermitian).
    inverse_diagonal: Vec<f64>,
}

/// One level: its smoother, the prolongator from the next coarser level and
/// the restriction Pᴴ.
#[derive(Debug, Clone)]
pub(super) struct Level<T: Scalar> {
    smoother: Smoother<T>,
    /// Exact solves on the strongly coupled aggregates (finest level only).
    blocks: Option<BlockSmoother<T>>,
    pub(super) p: CsMatI<T, u32>,
    pub(super) r: CsMatI<T, u32>,
}

impl<T: Scalar> Level<T> {
    /// Keeps the lower triangle of `a`, whose diagonal is positive (checked by the caller).
    pub(super) fn new(
        a: &CsMatI<T, u32>,
        diagonal: &[f64],
        p: CsMatI<T, u32>,
        r: CsMatI<T, u32>,
        blocks: Option<BlockSmoother<T>>,
    ) -> Self {
        Self { smoother: Smoother::new(a, diagonal), blocks, p, r }
    }

    fn rows(&self) -> usize {
        self.smoother.rows()
    }
}

impl<T: Scalar> Smoother<T> {
    /// The smoother of `a`; every diagonal entry must be positive (checked by the caller).
    fn new(a: &CsMatI<T, u32>, diagonal: &[f64]) -> Self {
        let lower = lower_triangle(a);
        debug_assert!(
            (0..a.rows()).all(|i| lower.outer_view(i).and_then(|r| r.indices().last().copied()) == Some(i as u32)),
            "every row of a smoothed matrix ends with its diagonal"
        );
        Self { lower, inverse_diagonal: diagonal.iter().map(|d| 1.0 / d).collect() }
    }

    fn rows(&self) -> usize {
        self.lower.rows()
    }

    /// A ← A − Δ on the lower triangle (Δ's pattern lies in A's), keeping
    /// the unpinned diagonal of unknowns Δ would decouple entirely.
    fn subtract(&mut self, delta: &CsMatI<T, u32>, pristine_inverse_diagonal: &[f64]) {
        let indptr = self.lower.indptr().raw_storage().to_vec();
        let columns = self.lower.indices().to_vec();
        let values = self.lower.data_mut();
        for (i, row) in delta.outer_iterator().enumerate() {
            let (start, end) = (indptr[i] as usize, indptr[i + 1] as usize);
            for (j, &v) in row.iter().filter(|&(j, _)| j <= i) {
                let k = start + columns[start..end].partition_point(|&c| (c as usize) < j);
                if k < end && columns[k] as usize == j {
                    values[k] -= v;
                }
            }
            if row.nnz() > 0 {
                let original = 1.0 / pristine_inverse_diagonal[i];
                let d = values[end - 1].real();
                if d > DECOUPLED * original {
                    self.inverse_diagonal[i] = 1.0 / d;
                } else {
                    values[end - 1] = T::from_real(original);
                    self.inverse_diagonal[i] = pristine_inverse_diagonal[i];
                }
            }
        }
    }
}

/// Row pointers and (row, position) entries of a strictly upper part.
type UpperPart = (Vec<u32>, Vec<(u32, u32)>);

/// The strictly upper part of a Hermitian matrix stored as its lower
/// triangle: row pointers, and for each entry (i, k), k > i, the row k and
/// the position of the stored (k, i) in the lower triangle's arrays.
fn upper_part<T: Scalar>(lower: &CsMatI<T, u32>) -> UpperPart {
    let n = lower.rows();
    let indptr = lower.indptr();
    let (indptr, indices) = (indptr.raw_storage(), lower.indices());
    let mut counts = vec![0u32; n + 1];
    for k in 0..n {
        for &i in &indices[indptr[k] as usize..indptr[k + 1] as usize - 1] {
            counts[i as usize + 1] += 1;
        }
    }
    for i in 0..n {
        counts[i + 1] += counts[i];
    }
    let mut next = counts.clone();
    let mut entries = vec![(0u32, 0u32); counts[n] as usize];
    for k in 0..n {
        let (start, diagonal) = (indptr[k] as usize, indptr[k + 1] as usize - 1);
        for (e, &i) in indices[start..diagonal].iter().enumerate() {
            entries[next[i as usize] as usize] = (k as u32, (start + e) as u32);
            next[i as usize] += 1;
        }
    }
    (counts, entries)
}

/// Scratch vectors of one level: the residual (fine size), the restricted
/// residual and the coarse correction (coarse size).
#[derive(Debug, Clone, Default)]
struct Workspace<T> {
    residual: Vec<T>,
    coarse_rhs: Vec<T>,
    coarse_x: Vec<T>,
}

/// Unknowns held fixed on the finest level: node j is fixed when all of
/// `mask[stride·j .. stride·(j+1)]` are (stride 2: the real unknowns of a
/// complex one).
#[derive(Debug, Clone, Copy)]
pub(super) struct Fixed<'a> {
    pub(super) mask: &'a [bool],
    pub(super) stride: usize,
}

impl Fixed<'_> {
    #[inline(always)]
    fn holds(&self, j: usize) -> bool {
        self.mask[self.stride * j..self.stride * (j + 1)].iter().all(|&f| f)
    }
}

/// How the coarsest level is solved.
#[derive(Debug, Clone)]
enum CoarseSolver<T: Scalar> {
    /// Row-major lower factor L of the coarsest matrix (regularized), A = L Lᴴ.
    Dense(Vec<T>),
    /// One symmetric Gauss–Seidel sweep (forward, then backward), for a
    /// coarsest level too large to factor: symmetric positive definite, as
    /// CG needs, and exact for a diagonal matrix.
    Smoothed(Smoother<T>),
}

/// Levels finest first, and the solver of the coarsest matrix.
#[derive(Debug, Clone)]
pub(super) struct Hierarchy<T: Scalar> {
    levels: Vec<Level<T>>,
    coarsest: CsMatI<T, u32>,
    workspace: std::cell::RefCell<Vec<Workspace<T>>>,
    coarse_size: usize,
    coarse: CoarseSolver<T>,
    /// The unpinned values and inverse diagonals of levels 1.., kept once
    /// [`Hierarchy::pin`] has changed them.
    pristine: Vec<(Vec<T>, Vec<f64>)>,
    /// The finest level's strictly upper part ([`upper_part`]), built by the first pin.
    upper: Option<UpperPart>,
    /// The coarsest solver of the unpinned hierarchy, kept once a pin replaced it.
    pristine_coarse: Option<CoarseSolver<T>>,
    /// Whether the finest level's block sweeps run.
    block_smoothing: bool,
}

/// The dense lower Cholesky factor of a coarsest matrix (plus `delta`
/// subtracted), with a tiny diagonal regularization so that singular
/// closed-mesh operators work.
fn factor_dense<T: Scalar>(coarsest: &CsMatI<T, u32>, delta: Option<&CsMatI<T, u32>>) -> Result<Vec<T>, SolveError> {
    let m = coarsest.rows();
    let mut dense = vec![T::default(); m * m];
    for (i, row) in coarsest.outer_iterator().enumerate() {
        for (j, &v) in row.iter() {
            dense[i * m + j] = v;
        }
    }
    let original: Vec<f64> = (0..m).map(|i| dense[i * m + i].real()).collect();
    if let Some(delta) = delta {
        for (i, row) in delta.outer_iterator().enumerate() {
            for (j, &v) in row.iter() {
                dense[i * m + j] -= v;
            }
        }
        // A coarse unknown that only fixed fine ones fed is decoupled: keep its diagonal.
        for (i, &d) in original.iter().enumerate() {
            if !(dense[i * m + i].real() > DECOUPLED * d) {
                dense[i * m + i] = T::from_real(d);
            }
        }
    }
    let scale = original.iter().fold(0.0f64, |s, d| s.max(d.abs())).max(f64::MIN_POSITIVE);
    for i in 0..m {
        dense[i * m + i] += T::from_real(1e-10 * scale);
    }
    super::dense::factor_in_place(&mut dense, m)
        .map_err(|_| SolveError::Preconditioner("AMG coarse matrix is not positive definite".into()))?;
    Ok(dense)
}

/// A pinned coarse diagonal below this fraction of its unpinned value means
/// the coarse unknown lost all its fine support.
const DECOUPLED: f64 = 1e-8;

/// Sparse accumulation of (row, column) → value, in row-major order.
type Entries<T> = std::collections::BTreeMap<(u32, u32), T>;

fn add_entry<T: Scalar>(entries: &mut Entries<T>, i: u32, j: u32, v: T) {
    *entries.entry((i, j)).or_default() += v;
}

fn csr_of_entries<T: Scalar>(n: usize, entries: &Entries<T>) -> CsMatI<T, u32> {
    let mut indptr = vec![0u32; n + 1];
    for &(i, _) in entries.keys() {
        indptr[i as usize + 1] += 1;
    }
    for i in 0..n {
        indptr[i + 1] += indptr[i];
    }
    let indices = entries.keys().map(|&(_, j)| j).collect();
    let values = entries.values().copied().collect();
    crate::sparse::csr_from_parts((n, n), indptr, indices, values)
}

impl<T: Scalar> Hierarchy<T> {
    /// Factors the coarsest matrix (with a tiny diagonal regularization, so
    /// that singular closed-mesh operators work) below the given levels, or,
    /// when it has more than [`MAX_DENSE_COARSE`] unknowns, smooths it.
    pub(super) fn new(levels: Vec<Level<T>>, coarsest: CsMatI<T, u32>) -> Result<Self, SolveError> {
        let m = coarsest.rows();
        let coarse = if m <= MAX_DENSE_COARSE {
            CoarseSolver::Dense(factor_dense(&coarsest, None)?)
        } else {
            let diagonal = crate::sparse::diagonal_of(&coarsest);
            if let Some(i) = diagonal.iter().position(|d| !(*d > 0.0)) {
                return Err(SolveError::Preconditioner(format!("AMG needs a positive diagonal; coarse row {i} has {}", diagonal[i])));
            }
            CoarseSolver::Smoothed(Smoother::new(&coarsest, &diagonal))
        };
        let sizes: Vec<usize> = levels.iter().map(Level::rows).chain([m]).collect();
        let mut workspace: Vec<Workspace<T>> = sizes
            .windows(2)
            .map(|pair| Workspace {
                residual: vec![T::default(); pair[0]],
                coarse_rhs: vec![T::default(); pair[1]],
                coarse_x: vec![T::default(); pair[1]],
            })
            .collect();
        // The coarsest level's own scratch (the smoother's sums).
        workspace.push(Workspace { residual: vec![T::default(); m], coarse_rhs: Vec::new(), coarse_x: Vec::new() });
        Ok(Self {
            levels,
            coarsest,
            workspace: std::cell::RefCell::new(workspace),
            coarse_size: m,
            coarse,
            pristine: Vec::new(),
            upper: None,
            pristine_coarse: None,
            block_smoothing: true,
        })
    }

    /// The prolongators, finest first.
    pub(super) fn prolongators(&self) -> Vec<&CsMatI<T, u32>> {
        self.levels.iter().map(|level| &level.p).collect()
    }

    /// The coarsest matrix (unpinned: [`Hierarchy::pin`] changes its solver, not it).
    pub(super) fn coarsest(&self) -> &CsMatI<T, u32> {
        &self.coarsest
    }

    /// Turns the finest level's block sweeps on or off.
    pub(super) fn set_block_smoothing(&mut self, enabled: bool) {
        self.block_smoothing = enabled;
    }

    /// Finest-level rows in block-smoothed aggregates.
    pub(super) fn block_smoothed_rows(&self) -> usize {
        self.levels.first().and_then(|l| l.blocks.as_ref()).map_or(0, BlockSmoother::rows)
    }

    /// Whether the coarsest level is smoothed rather than factored.
    pub(super) fn coarsest_is_smoothed(&self) -> bool {
        matches!(self.coarse, CoarseSolver::Smoothed(_))
    }

    /// Fits the coarse operators to the finest level with the nodes of
    /// `fixed` held: with P' = P_F P (the prolongator without the rows of
    /// fixed nodes, as the masked V-cycle applies it), level 1 becomes
    /// P'ᴴ A P' = A₁ − Δ₁, Δ₁ = DᴴAP + PᴴAD − DᴴAD with D = P − P', and
    /// every coarser level Δ_{k+1} = P_kᴴ Δ_k P_k. D has a row per fixed node,
    /// so the updates are small and sparse; the coarsest factor is
    /// recomputed. Calling it again starts from the unpinned operators.
    pub(super) fn pin(&mut self, fixed: &[bool]) -> Result<(), SolveError> {
        if self.levels.is_empty() {
            return Ok(());
        }
        // Back to the unpinned operators.
        if self.pristine.is_empty() {
            self.pristine =
                self.levels[1..].iter().map(|l| (l.smoother.lower.data().to_vec(), l.smoother.inverse_diagonal.clone())).collect();
        } else {
            for (level, (values, inverse_diagonal)) in self.levels[1..].iter_mut().zip(&self.pristine) {
                level.smoother.lower.data_mut().copy_from_slice(values);
                level.smoother.inverse_diagonal.clone_from(inverse_diagonal);
            }
        }
        let nodes: Vec<usize> = (0..fixed.len()).filter(|&i| fixed[i]).collect();
        if nodes.is_empty() {
            if let Some(coarse) = self.pristine_coarse.take() {
                self.coarse = coarse;
            }
            return Ok(());
        }
        let fine = &self.levels[0].smoother;
        let (upper_ptr, upper_entries) = self.upper.get_or_insert_with(|| upper_part(&fine.lower));
        let lower_ptr = fine.lower.indptr();
        let (lower_ptr, lower_idx, lower_val) = (lower_ptr.raw_storage(), fine.lower.indices(), fine.lower.data());
        // Row c of A: its lower part, then (k, c) of the later rows conjugated.
        let row_of = |c: usize| -> Vec<(usize, T)> {
            let lower = (lower_ptr[c] as usize..lower_ptr[c + 1] as usize).map(|e| (lower_idx[e] as usize, lower_val[e]));
            let upper = upper_entries[upper_ptr[c] as usize..upper_ptr[c + 1] as usize]
                .iter()
                .map(|&(row, position)| (row as usize, lower_val[position as usize].conj()));
            lower.chain(upper).collect()
        };
        let p = &self.levels[0].p;
        let p_row =
            |k: usize| -> Vec<(u32, T)> { p.outer_view(k).map(|r| r.iter().map(|(j, &v)| (j as u32, v)).collect()).unwrap_or_default() };
        let mut delta: Entries<T> = Entries::new();
        for &c in &nodes {
            let dc = p_row(c);
            // (A P)[c, :] and (A D)[c, :] (the latter over fixed neighbours only).
            let mut ap: std::collections::BTreeMap<u32, T> = Default::default();
            let mut ad: std::collections::BTreeMap<u32, T> = Default::default();
            for (k, a_ck) in row_of(c) {
                for (j, p_kj) in p_row(k) {
                    *ap.entry(j).or_default() += a_ck * p_kj;
                    if fixed[k] {
                        *ad.entry(j).or_default() += a_ck * p_kj;
                    }
                }
            }
            for &(i, p_ci) in &dc {
                let w = p_ci.conj();
                for (&j, &v) in &ap {
                    // X = DᴴAP and its adjoint Xᴴ = PᴴAD.
                    add_entry(&mut delta, i, j, w * v);
                    add_entry(&mut delta, j, i, (w * v).conj());
                }
                for (&j, &v) in &ad {
                    add_entry(&mut delta, i, j, -(w * v));
                }
            }
        }
        let mut delta = csr_of_entries(self.levels[1..].first().map_or(self.coarse_size, Level::rows), &delta);
        for k in 1..self.levels.len() {
            let level = &mut self.levels[k];
            level.smoother.subtract(&delta, &self.pristine[k - 1].1);
            delta = galerkin(&level.r, &delta, &level.p);
        }
        let unpinned = self.pristine_coarse.get_or_insert_with(|| self.coarse.clone());
        self.coarse = match unpinned {
            CoarseSolver::Dense(_) => CoarseSolver::Dense(factor_dense(&self.coarsest, Some(&delta))?),
            CoarseSolver::Smoothed(smoother) => {
                let mut pinned = smoother.clone();
                pinned.subtract(&delta, &smoother.inverse_diagonal);
                CoarseSolver::Smoothed(pinned)
            }
        };
        Ok(())
    }

    /// Unknowns per level, finest first, the coarsest included.
    pub(super) fn level_sizes(&self) -> Vec<usize> {
        self.levels.iter().map(Level::rows).chain([self.coarse_size]).collect()
    }

    /// Entries of every level's matrix (both triangles), finest first.
    pub(super) fn level_entries(&self) -> Vec<usize> {
        self.levels.iter().map(|l| 2 * l.smoother.lower.nnz() - l.rows()).chain([self.coarsest.nnz()]).collect()
    }

    /// One symmetric V-cycle from z = 0: z ≈ A⁻¹ r, or with `fixed` ≈ A_FF⁻¹ r
    /// (z zero on the fixed nodes).
    pub(super) fn apply(&self, r: &[T], z: &mut [T], fixed: Option<Fixed<'_>>) {
        self.cycle_from_finest(r, z, fixed, None);
    }

    /// [`Hierarchy::apply`] that also writes `product` = A z (A the finest
    /// matrix; zero on the fixed nodes, where A_FF z has no rows), from the
    /// last sweep instead of a multiplication (see [`Hierarchy::postsmooth`]).
    /// Returns false, doing nothing, when there is no level to sweep (the
    /// whole matrix is the factored coarsest one).
    pub(super) fn apply_with_product(&self, r: &[T], z: &mut [T], product: &mut [T], fixed: Option<Fixed<'_>>) -> bool {
        if self.levels.is_empty() && !self.coarsest_is_smoothed() {
            return false;
        }
        assert!(product.len() == z.len(), "a product vector of the wrong length");
        self.cycle_from_finest(r, z, fixed, Some(product));
        true
    }

    fn cycle_from_finest(&self, r: &[T], z: &mut [T], fixed: Option<Fixed<'_>>, product: Option<&mut [T]>) {
        let mut workspace = self.workspace.borrow_mut();
        if let Some(fixed) = fixed {
            assert!(fixed.mask.len() == fixed.stride * z.len(), "a fixed-entry mask of the wrong length");
        }
        self.vcycle(0, r, z, &mut workspace, fixed, product);
    }

    /// The coarsest level's solve (`fixed` only when it is the finest level).
    fn coarse_solve(&self, b: &[T], x: &mut [T], work: &mut Workspace<T>, fixed: Option<Fixed<'_>>, product: Option<&mut [T]>) {
        let l = match &self.coarse {
            CoarseSolver::Dense(l) => l,
            CoarseSolver::Smoothed(smoother) => {
                Self::presmooth(smoother, b, x, &mut work.residual, fixed);
                Self::postsmooth(smoother, b, x, &mut work.residual, fixed, product);
                return;
            }
        };
        x.copy_from_slice(b);
        super::dense::solve_in_place(l, &mut x[..self.coarse_size]);
    }

    /// Forward Gauss–Seidel from x = 0 and the residual b − A x, in one pass
    /// over the lower triangle: from a zero start the sweep reads only the
    /// strictly lower part of each row, and the residual of a forward sweep
    /// is −(strictly upper part) · x, whose entries a_ij = conj(a_ji) are the
    /// lower parts of the later rows, scattered as each x_j is found. Fixed
    /// nodes stay at zero; their residual entries are left for the caller
    /// (the V-cycle zeroes them once its finest sweeps are done).
    fn presmooth(level: &Smoother<T>, b: &[T], x: &mut [T], residual: &mut [T], fixed: Option<Fixed<'_>>) {
        let n = level.rows();
        let indptr = level.lower.indptr();
        assert!(b.len() == n && x.len() == n && residual.len() == n && indptr.raw_storage().len() == n + 1);
        residual.fill(T::default());
        for j in 0..n {
            if fixed.is_some_and(|f| f.holds(j)) {
                x[j] = T::default();
                continue;
            }
            // SAFETY: j < n; see `relax_row`.
            unsafe { Self::relax_row::<true>(level, j, *b.get_unchecked(j), x, residual) };
        }
    }

    /// One backward Gauss–Seidel sweep (the adjoint of the forward one, so
    /// the V-cycle is symmetric), also in one pass over the lower triangle:
    /// row i's strictly lower part gathers the old x_j (j < i), and its
    /// entries, conjugated, scatter the new x_i into `upper`, the sums
    /// Σ_{k>j} a_jk x_k that the rows j < i still need.
    ///
    /// With `product`, it also leaves there A x of the new x (zero on the
    /// fixed nodes): row i of the sweep solves
    /// a_ii x_i + Σ_{k>i} a_ik x_k = b_i − Σ_{j<i} a_ij x_j^old, so
    /// (A x)_i = b_i + Σ_{j<i} a_ij (x_j − x_j^old). The sweep keeps each
    /// Σ_{j<i} a_ij x_j^old it gathers, and one more gather over the strictly
    /// lower part finishes the product: half the work of multiplying by the
    /// stored triangle, which also scatters.
    fn postsmooth(level: &Smoother<T>, b: &[T], x: &mut [T], upper: &mut [T], fixed: Option<Fixed<'_>>, mut product: Option<&mut [T]>) {
        let n = level.rows();
        let indptr = level.lower.indptr();
        assert!(b.len() == n && x.len() == n && upper.len() == n && indptr.raw_storage().len() == n + 1);
        upper.fill(T::default());
        for i in (0..n).rev() {
            if fixed.is_some_and(|f| f.holds(i)) {
                continue;
            }
            // SAFETY: i < n; see `relax_row`.
            let old = unsafe { Self::relax_row::<false>(level, i, *b.get_unchecked(i) - *upper.get_unchecked(i), x, upper) };
            if let Some(product) = product.as_deref_mut() {
                product[i] = old;
            }
        }
        let Some(product) = product else { return };
        let indptr = indptr.raw_storage();
        let (indices, values) = (level.lower.indices(), level.lower.data());
        for i in 0..n {
            if fixed.is_some_and(|f| f.holds(i)) {
                product[i] = T::default();
                continue;
            }
            let (start, diagonal) = (indptr[i] as usize, indptr[i + 1] as usize - 1);
            // SAFETY: as in `relax_row`.
            let new = unsafe { T::sparse_dot(values, indices, x, start, diagonal) };
            product[i] = b[i] - product[i] + new;
        }
    }

    /// The Gauss–Seidel update of row j from its lower triangle,
    /// x_j = (rhs − Σ_{k<j} a_jk x_k) / a_jj, followed by the scatter of the
    /// new x_j into the rows above: sums[k] ± conj(a_jk) x_j for k < j
    /// (subtracted when `SUBTRACT`). Returns the gathered Σ_{k<j} a_jk x_k.
    ///
    /// # Safety
    /// j < n, and x and sums have length n. The lower triangle comes from
    /// [`lower_triangle`] (see [`Smoother::lower`]): its index pointers start
    /// at 0 and are monotone within the index and value arrays, and every
    /// column index is < n; every row ends with its diagonal, so the strictly
    /// lower part is `start..end − 1`.
    #[inline(always)]
    unsafe fn relax_row<const SUBTRACT: bool>(level: &Smoother<T>, j: usize, rhs: T, x: &mut [T], sums: &mut [T]) -> T {
        let indptr = level.lower.indptr();
        let indptr = indptr.raw_storage();
        let (indices, values) = (level.lower.indices(), level.lower.data());
        let (start, diagonal) = (*indptr.get_unchecked(j) as usize, *indptr.get_unchecked(j + 1) as usize - 1);
        let lower = T::sparse_dot(values, indices, x, start, diagonal);
        let xj = (rhs - lower) * *level.inverse_diagonal.get_unchecked(j);
        *x.get_unchecked_mut(j) = xj;
        for k in start..diagonal {
            let term = values.get_unchecked(k).conj() * xj;
            let sum = sums.get_unchecked_mut(*indices.get_unchecked(k) as usize);
            if SUBTRACT {
                *sum -= term;
            } else {
                *sum += term;
            }
        }
        lower
    }

    fn vcycle(&self, k: usize, b: &[T], x: &mut [T], workspace: &mut [Workspace<T>], fixed: Option<Fixed<'_>>, product: Option<&mut [T]>) {
        let (work, coarser) = workspace.split_first_mut().unwrap_or_else(|| unreachable!("one workspace per level"));
        if k == self.levels.len() {
            self.coarse_solve(b, x, work, fixed, product);
            return;
        }
        let level = &self.levels[k];
        let held = |j: usize| fixed.is_some_and(|f| f.holds(j));
        let blocks = level.blocks.as_ref().filter(|_| self.block_smoothing);
        Self::presmooth(&level.smoother, b, x, &mut work.residual, fixed);
        if let Some(blocks) = blocks {
            blocks.forward(x, &mut work.residual, held);
        }
        // The restriction reads the residual of the free nodes only.
        if let Some(fixed) = fixed {
            work.residual.iter_mut().enumerate().filter(|&(j, _)| fixed.holds(j)).for_each(|(_, r)| *r = T::default());
        }
        spmv(&level.r, &work.residual, &mut work.coarse_rhs);
        self.vcycle(k + 1, &work.coarse_rhs, &mut work.coarse_x, coarser, None, None);
        spmv(&level.p, &work.coarse_x, &mut work.residual);
        match fixed {
            // The correction P_F e: zero on the fixed nodes, as the restriction Pᴴ P_F is.
            Some(fixed) => x.iter_mut().zip(&work.residual).enumerate().filter(|&(j, _)| !fixed.holds(j)).for_each(|(_, (x, c))| *x += *c),
            None => x.iter_mut().zip(&work.residual).for_each(|(x, c)| *x += *c),
        }
        if let Some(blocks) = blocks {
            blocks.backward(b, x, held);
        }
        Self::postsmooth(&level.smoother, b, x, &mut work.residual, fixed, product);
    }
}
