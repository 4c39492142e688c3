//! Block smoothing of strongly coupled aggregates on the finest level.
//!
//! Commentary: on elongated and irregular faces (noisy scans, the mixed
//! faces of CAD-like meshes) a vertex is coupled far more strongly to one or
//! two neighbours than to the rest, and some of the polygon Laplacian's
//! other couplings turn positive. Errors that are smooth across the strong
//! couplings but change from one such pair to the next then have little
//! energy, yet point Gauss–Seidel hardly reduces them and the aggregates'
//! coarse space does not hold them: the V-cycle's slowest modes are
//! localized there (on Blub subdivided twice, 71% of the slowest error sits
//! on 1% of the vertices, in the thin faces along its seam), and a two-level
//! cycle with an exact coarse solve converges no faster, so it is the finest
//! level's smoothing that fails. Solving each strongly coupled aggregate
//! exactly (multiplicative Schwarz over those aggregates) after the forward
//! point sweep, and before the backward one, removes them: CG on the vector
//! Laplacian of the scan-like mesh (L^∇ + 10⁻³ M) from 105 to 51 iterations
//! and of wingnut from 35 to 21 (relative residual 1e-10, the right-hand side
//! of `tests/amg.rs`). Aggregates of isotropic faces,
//! whose strongest relative coupling is about 0.25, are left to point
//! smoothing, so where nothing is elongated nothing changes (no block on
//! cube spheres, 0.5–3% of the vertices of Spot, Blub and the mountain).

use super::dense;
use crate::sparse::Scalar;
use sprs::CsMatI;

/// An aggregate gets an exact block solve when two of its members are
/// coupled by |a_ij| ≥ this · √(a_ii a_jj). Measured on the shared meshes:
/// at 0.5 the scan-like mesh has 30% of its vertices in such aggregates and
/// wingnut 26%, the others at most 3%; at 0.45 Blub has 23% and Spot 6.5%
/// without converging in fewer iterations (the field on Blub then takes 14%
/// longer). Uniformly elongated rectangles of aspect ratio 10, whose
/// couplings across the short edges are 0.45–0.49, stay below it.
const STRONG_BLOCK_COUPLING: f64 = 0.5;

/// Aggregates larger than this are left to point smoothing (the dense
/// inverse costs m² per sweep); the aggregation's are much smaller.
const MAX_BLOCK: usize = 24;

/// Exact solves on the strongly coupled aggregates of one level: for each
/// block its members, their rows' couplings outside the block and the dense
/// inverse of the block's principal submatrix.
#[derive(Debug, Clone)]
pub(super) struct BlockSmoother<T: Scalar> {
    /// Block k's members are `members[offsets[k]..offsets[k + 1]]`.
    offsets: Vec<u32>,
    members: Vec<u32>,
    /// The entries of each member's row outside its block (columns
    /// ascending), in member order: the block's own couplings are in its
    /// inverse.
    row_starts: Vec<u32>,
    columns: Vec<u32>,
    values: Vec<T>,
    /// Row-major inverses A_BB⁻¹ of the blocks, concatenated (m² each).
    inverses: Vec<T>,
    inverse_starts: Vec<u32>,
}

impl<T: Scalar> BlockSmoother<T> {
    /// The block smoother of `a` (Hermitian, positive diagonal `diagonal`)
    /// for the aggregates `aggregate` (one per row, `u32::MAX` for none), or
    /// `None` when no aggregate is strongly coupled.
    pub(super) fn new(a: &CsMatI<T, u32>, diagonal: &[f64], aggregate: &[u32], count: usize) -> Option<Self> {
        let mut groups: Vec<Vec<u32>> = vec![Vec::new(); count];
        for (i, &g) in aggregate.iter().enumerate() {
            if let Some(group) = groups.get_mut(g as usize) {
                group.push(i as u32);
            }
        }
        let mut smoother = Self {
            offsets: vec![0],
            members: Vec::new(),
            row_starts: vec![0],
            columns: Vec::new(),
            values: Vec::new(),
            inverses: Vec::new(),
            inverse_starts: vec![0],
        };
        let mut position = vec![u32::MAX; a.rows()];
        for (g, group) in groups.iter().enumerate().filter(|(_, g)| (2..=MAX_BLOCK).contains(&g.len())) {
            for (p, &i) in group.iter().enumerate() {
                position[i as usize] = p as u32;
            }
            let m = group.len();
            let mut block = vec![T::default(); m * m];
            let mut strongest = 0.0f64;
            for (p, &i) in group.iter().enumerate() {
                let row = a.outer_view(i as usize).unwrap_or_else(|| unreachable!("a row of a square matrix"));
                for (j, &v) in row.iter() {
                    let q = position[j];
                    if q != u32::MAX {
                        block[p * m + q as usize] = v;
                        if j != i as usize {
                            strongest = strongest.max(v.norm_sqr().sqrt() / (diagonal[i as usize] * diagonal[j]).sqrt());
                        }
                    }
                }
            }
            for &i in group {
                position[i as usize] = u32::MAX;
            }
            if strongest < STRONG_BLOCK_COUPLING || dense::factor_in_place(&mut block, m).is_err() {
                continue;
            }
            let block = inverse_of_factor(&block, m);
            for &i in group {
                let row = a.outer_view(i as usize).unwrap_or_else(|| unreachable!("a row of a square matrix"));
                for (j, &v) in row.iter().filter(|&(j, _)| aggregate[j] as usize != g) {
                    smoother.columns.push(j as u32);
                    smoother.values.push(v);
                }
                smoother.row_starts.push(smoother.columns.len() as u32);
            }
            smoother.members.extend(group);
            smoother.offsets.push(smoother.members.len() as u32);
            smoother.inverses.extend(block);
            smoother.inverse_starts.push(smoother.inverses.len() as u32);
        }
        (smoother.blocks() > 0).then_some(smoother)
    }

    /// Number of blocks.
    pub(super) fn blocks(&self) -> usize {
        self.offsets.len() - 1
    }

    /// Rows in blocks.
    pub(super) fn rows(&self) -> usize {
        self.members.len()
    }

    /// Block k's members and the range of their rows in `row_starts`.
    fn block(&self, k: usize) -> (&[u32], usize) {
        let (start, end) = (self.offsets[k] as usize, self.offsets[k + 1] as usize);
        (&self.members[start..end], start)
    }

    /// (columns, values) outside its block of member row `r` (an index into `members`).
    fn row(&self, r: usize) -> (&[u32], &[T]) {
        let (start, end) = (self.row_starts[r] as usize, self.row_starts[r + 1] as usize);
        (&self.columns[start..end], &self.values[start..end])
    }

    /// rhs ← A_BB⁻¹ rhs for block k (m = rhs.len() ≤ [`MAX_BLOCK`]).
    #[inline(always)]
    fn solve(&self, k: usize, rhs: &mut [T]) {
        let m = rhs.len();
        let inverse = &self.inverses[self.inverse_starts[k] as usize..self.inverse_starts[k + 1] as usize];
        let mut out = [T::default(); MAX_BLOCK];
        for (o, row) in out.iter_mut().zip(inverse.chunks_exact(m)) {
            *o = row.iter().zip(rhs.iter()).fold(T::default(), |s, (&a, &r)| s + a * r);
        }
        rhs.copy_from_slice(&out[..m]);
    }

    /// The forward sweep over the blocks, after the forward point sweep:
    /// `residual` is b − A x on entry and is kept so. The correction
    /// δ = A_BB⁻¹ r_B zeroes the block's own residual, and each member i
    /// subtracts its column outside the block (its conjugated row) times δ_i
    /// from the others'. Blocks with a `fixed` member are skipped; the caller
    /// zeroes the residual of fixed nodes.
    pub(super) fn forward(&self, x: &mut [T], residual: &mut [T], fixed: impl Fn(usize) -> bool) {
        let mut delta = [T::default(); MAX_BLOCK];
        for k in 0..self.blocks() {
            let (members, first) = self.block(k);
            if members.iter().any(|&i| fixed(i as usize)) {
                continue;
            }
            let delta = &mut delta[..members.len()];
            for (d, &i) in delta.iter_mut().zip(members) {
                *d = residual[i as usize];
            }
            self.solve(k, delta);
            for (p, (&i, &d)) in members.iter().zip(delta.iter()).enumerate() {
                x[i as usize] += d;
                residual[i as usize] = T::default();
                let (columns, values) = self.row(first + p);
                for (&j, &v) in columns.iter().zip(values) {
                    // SAFETY: the columns are those of the level's n × n matrix, and the
                    // point sweep before this one asserts that residual has n entries.
                    unsafe { *residual.get_unchecked_mut(j as usize) -= v.conj() * d };
                }
            }
        }
    }

    /// The backward sweep over the blocks (the adjoint of
    /// [`BlockSmoother::forward`]), before the backward point sweep: each
    /// block solves A_BB x_B = b_B − A_B,rest x_rest, gathered from its
    /// members' rows outside the block.
    pub(super) fn backward(&self, b: &[T], x: &mut [T], fixed: impl Fn(usize) -> bool) {
        let mut delta = [T::default(); MAX_BLOCK];
        for k in (0..self.blocks()).rev() {
            let (members, first) = self.block(k);
            if members.iter().any(|&i| fixed(i as usize)) {
                continue;
            }
            let delta = &mut delta[..members.len()];
            for (p, (d, &i)) in delta.iter_mut().zip(members).enumerate() {
                let (start, end) = (self.row_starts[first + p] as usize, self.row_starts[first + p + 1] as usize);
                // SAFETY: start..end lies within columns and values, and x has the level's n entries (see `forward`).
                *d = b[i as usize] - unsafe { T::sparse_dot(&self.values, &self.columns, x, start, end) };
            }
            self.solve(k, delta);
            for (&i, &d) in members.iter().zip(delta.iter()) {
                x[i as usize] = d;
            }
        }
    }
}

/// The full row-major inverse (L Lᴴ)⁻¹ from the lower factor L: a block
/// solve is then one dense product, without divisions or two dependent
/// substitutions.
fn inverse_of_factor<T: Scalar>(l: &[T], m: usize) -> Vec<T> {
    let mut inverse = vec![T::default(); m * m];
    let mut column = vec![T::default(); m];
    for c in 0..m {
        column.iter_mut().enumerate().for_each(|(i, v)| *v = if i == c { T::from_real(1.0) } else { T::default() });
        dense::solve_in_place(l, &mut column);
        for (i, &v) in column.iter().enumerate() {
            inverse[i * m + c] = v;
        }
    }
    inverse
}
