//! Smoothed-aggregation algebraic multigrid (SA-AMG) as a V-cycle
//! preconditioner for scalar Laplacian-type matrices (L, L + εM, M + tL,
//! Dirichlet-reduced L).
//!
//! References: Vaněk, Mandel & Brezina, *Algebraic multigrid by smoothed
//! aggregation for second and fourth order elliptic problems*, Computing 56,
//! 1996; Stüben, *A review of algebraic multigrid*, J. Comput. Appl. Math.
//! 128, 2001.
//!
//! Commentary: strength of connection |a_ij| ≥ θ √(a_ii a_jj); greedy
//! aggregation in three passes; piecewise-constant tentative prolongator
//! smoothed by one damped Jacobi step, ω = 4 / (3 ρ(D⁻¹A)); Galerkin coarse
//! operators PᵗAP; one forward Gauss–Seidel sweep before and one backward
//! sweep after the coarse correction, so the V-cycle is symmetric (as CG
//! needs); a dense Cholesky factorization (ours) on the coarsest level, with a
//! tiny diagonal regularization so that singular (closed-mesh) Laplacians work.
//!
//! For the vector Laplacian (block size 2) the near-kernel is not the constant
//! vector but the locally parallel fields, whose coordinates rotate from one
//! vertex frame to the next. Off-diagonal 2×2 blocks are −w R_ij with R_ij
//! the discrete transport (Eq. 16, or its n-th power), so each block's
//! closest rotation recovers the connection from the matrix alone. Aggregates
//! are formed on the vertex graph (block strength by Frobenius norms), and
//! the tentative prolongator maps an aggregate's two coarse unknowns to each
//! member by the transport composed along a breadth-first tree from the
//! aggregate's root: a parallel field on the aggregate. Coarse operators keep
//! the 2×2 structure, so the construction recurses.

use super::Preconditioner;
use crate::error::SolveError;
use crate::sparse::{diagonal_of, multiply, spmv, Csr};

/// Options of [`Amg::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct AmgOptions {
    /// Strength threshold θ. Default 0.08.
    pub strength_threshold: f64,
    /// Stop coarsening below this many unknowns. Default 400.
    pub max_coarse: usize,
    /// At most this many levels. Default 25.
    pub max_levels: usize,
    /// Unknowns per mesh vertex: 1 for scalar operators, 2 for the 2V×2V
    /// vector Laplacian in vertex frames (unknowns 2v, 2v+1). Default 1.
    pub block_size: usize,
}

impl Default for AmgOptions {
    fn default() -> Self {
        Self { strength_threshold: 0.08, max_coarse: 400, max_levels: 25, block_size: 1 }
    }
}

impl AmgOptions {
    /// The options for the 2V×2V vector Laplacian (block size 2). Its
    /// strength threshold is higher, 0.25: at 0.08 the quad stabilization's
    /// diagonal couplings count as strong and aggregates straddle them (67
    /// against 19 iterations on Blub); a level that then coarsens by less than
    /// half is aggregated again at θ/4.
    pub fn vector() -> Self {
        Self { block_size: 2, strength_threshold: 0.25, ..Self::default() }
    }
}

#[derive(Debug, Clone)]
struct Level {
    a: Csr,
    /// 1 / a_ii.
    inverse_diagonal: Vec<f64>,
    /// Position of a_ii in each row's entries (columns are sorted).
    diagonal_slot: Vec<u32>,
    p: Csr,
    r: Csr,
}

impl Level {
    fn new(a: Csr, diagonal: &[f64], p: Csr, r: Csr) -> Self {
        let indptr = a.indptr().raw_storage().to_vec();
        let diagonal_slot = (0..a.rows())
            .map(|i| {
                let row = &a.indices()[indptr[i] as usize..indptr[i + 1] as usize];
                indptr[i] + row.partition_point(|&j| (j as usize) < i) as u32
            })
            .collect();
        Self { inverse_diagonal: diagonal.iter().map(|d| 1.0 / d).collect(), diagonal_slot, a, p, r }
    }
}

/// Scratch vectors of one level: the residual (fine size), the restricted
/// residual and the coarse correction (coarse size).
#[derive(Debug, Clone, Default)]
struct Workspace {
    residual: Vec<f64>,
    coarse_rhs: Vec<f64>,
    coarse_x: Vec<f64>,
}

/// The multigrid hierarchy; `apply` runs one symmetric V-cycle.
#[derive(Debug, Clone)]
pub struct Amg {
    levels: Vec<Level>,
    workspace: std::cell::RefCell<Vec<Workspace>>,
    coarse_size: usize,
    /// Row-major lower Cholesky factor of the coarsest matrix (regularized).
    coarse_factor: Vec<f64>,
}

/// Greedy aggregation; returns the aggregate of every row and their count.
fn aggregate(a: &Csr, diag: &[f64], theta: f64) -> (Vec<u32>, usize) {
    let n = a.rows();
    // Strong neighbours of every row, |a_ij| ≥ θ √(a_ii a_jj), as a CSR pattern.
    let mut strong_ptr = Vec::with_capacity(n + 1);
    strong_ptr.push(0usize);
    let mut strong_idx: Vec<usize> = Vec::with_capacity(a.nnz());
    for (i, row) in a.outer_iterator().enumerate() {
        strong_idx.extend(row.iter().filter(|&(j, &v)| j != i && v.abs() >= theta * (diag[i] * diag[j]).abs().sqrt()).map(|(j, _)| j));
        strong_ptr.push(strong_idx.len());
    }
    let strong = |i: usize| &strong_idx[strong_ptr[i]..strong_ptr[i + 1]];
    const NONE: u32 = u32::MAX;
    let mut agg = vec![NONE; n];
    let mut count = 0u32;
    // Pass 1: a root whose strong neighbours are all free takes them.
    for i in 0..n {
        if agg[i] != NONE {
            continue;
        }
        if strong(i).iter().all(|&j| agg[j] == NONE) {
            agg[i] = count;
            for &j in strong(i) {
                agg[j] = count;
            }
            count += 1;
        }
    }
    // Pass 2: join a strongly connected aggregate.
    let snapshot = agg.clone();
    for (i, slot) in agg.iter_mut().enumerate() {
        if *slot == NONE {
            if let Some(&j) = strong(i).iter().find(|&&j| snapshot[j] != NONE) {
                *slot = snapshot[j];
            }
        }
    }
    // Pass 3: what is left forms new aggregates with its free strong neighbours.
    for i in 0..n {
        if agg[i] == NONE {
            agg[i] = count;
            for &j in strong(i) {
                if agg[j] == NONE {
                    agg[j] = count;
                }
            }
            count += 1;
        }
    }
    (agg, count as usize)
}

/// The rotation closest to a 2×2 matrix `m` (row-major), as (cos, sin).
fn closest_rotation(m: [f64; 4]) -> (f64, f64) {
    let (c, s) = (m[0] + m[3], m[2] - m[1]);
    let r = c.hypot(s);
    if r > 0.0 {
        (c / r, s / r)
    } else {
        (1.0, 0.0)
    }
}

/// A max-heap key ordering couplings by strength (squared block norm).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Strength(f64);

impl Eq for Strength {}

impl PartialOrd for Strength {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Strength {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&other.0)
    }
}

/// Tentative prolongator of a 2×2-block matrix (see the module notes), or
/// `None` when aggregation would not coarsen.
fn parallel_transport_prolongator(a: &Csr, theta: f64) -> Option<Csr> {
    let nodes = a.rows() / 2;
    // Node graph: Frobenius norms of the 2×2 blocks (negated off the
    // diagonal), and the blocks themselves in the same order.
    let mut indptr = vec![0u32];
    let (mut indices, mut norms, mut blocks) = (Vec::new(), Vec::new(), Vec::<[f64; 4]>::new());
    let mut slot = vec![u32::MAX; nodes];
    for i in 0..nodes {
        let start = indices.len();
        for k in 0..2 {
            if let Some(row) = a.outer_view(2 * i + k) {
                for (col, &v) in row.iter() {
                    let j = col / 2;
                    if slot[j] == u32::MAX {
                        slot[j] = indices.len() as u32;
                        indices.push(j as u32);
                        blocks.push([0.0; 4]);
                    }
                    blocks[slot[j] as usize][2 * k + col % 2] = v;
                }
            }
        }
        // Sort this row's columns (CSR needs them ascending).
        let mut order: Vec<usize> = (start..indices.len()).collect();
        order.sort_unstable_by_key(|&e| indices[e]);
        let sorted_indices: Vec<u32> = order.iter().map(|&e| indices[e]).collect();
        let sorted_blocks: Vec<[f64; 4]> = order.iter().map(|&e| blocks[e]).collect();
        for &j in &sorted_indices {
            slot[j as usize] = u32::MAX;
        }
        indices.truncate(start);
        blocks.truncate(start);
        for (j, b) in sorted_indices.into_iter().zip(sorted_blocks) {
            let norm = b.iter().map(|x| x * x).sum::<f64>().sqrt();
            norms.push(if j as usize == i { norm } else { -norm });
            indices.push(j);
            blocks.push(b);
        }
        indptr.push(indices.len() as u32);
    }
    let graph = crate::sparse::csr_from_parts((nodes, nodes), indptr.clone(), indices.clone(), norms);
    let graph_diagonal = diagonal_of(&graph);
    let (mut agg, mut count) = aggregate(&graph, &graph_diagonal, theta);
    if 2 * count > nodes {
        // Coarsening stalls (few strong couplings left on coarse levels):
        // aggregate again with a weaker notion of strength.
        (agg, count) = aggregate(&graph, &graph_diagonal, theta / 4.0);
    }
    if count >= nodes {
        return None;
    }
    // A parallel field on each aggregate: transport outwards from its root in
    // order of coupling strength (Prim), each node taking the rotation of the
    // Gauss–Seidel update −Σ_k A_jk R_k over its already placed neighbours k.
    // With u_j ≈ R_jk u_k and A_jk = −w_jk R_jk that update is Σ_k w_jk R_j,
    // so it is right whenever the positive weights dominate; a single block
    // cannot tell R_jk from −R_jk (a negative weight, as across the diagonals
    // of quads). The walk may pass through the aggregate's neighbours, so a
    // member attached only by such a coupling still gets its sign from the
    // edge-like couplings around it.
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); count];
    for (i, &g) in agg.iter().enumerate() {
        members[g as usize].push(i);
    }
    let mut rotation: Vec<(f64, f64)> = vec![(1.0, 0.0); nodes];
    let mut local: Vec<(f64, f64)> = vec![(1.0, 0.0); nodes];
    let mut region = vec![u32::MAX; nodes];
    let mut placed = vec![u32::MAX; nodes];
    let mut heap = std::collections::BinaryHeap::new();
    for (g, group) in members.iter().enumerate() {
        let g = g as u32;
        for &i in group {
            region[i] = g;
            for e in indptr[i] as usize..indptr[i + 1] as usize {
                region[indices[e] as usize] = g;
            }
        }
        heap.push((Strength(f64::INFINITY), group[0]));
        while let Some((_, j)) = heap.pop() {
            if placed[j] == g {
                continue;
            }
            let mut m = [0.0; 4];
            let mut any = false;
            for e in indptr[j] as usize..indptr[j + 1] as usize {
                let k = indices[e] as usize;
                if k != j && placed[k] == g {
                    let (b, (c, s)) = (blocks[e], local[k]);
                    m[0] -= b[0] * c + b[1] * s;
                    m[1] -= -b[0] * s + b[1] * c;
                    m[2] -= b[2] * c + b[3] * s;
                    m[3] -= -b[2] * s + b[3] * c;
                    any = true;
                }
            }
            local[j] = if any { closest_rotation(m) } else { (1.0, 0.0) };
            placed[j] = g;
            for e in indptr[j] as usize..indptr[j + 1] as usize {
                let k = indices[e] as usize;
                if region[k] == g && placed[k] != g {
                    heap.push((Strength(blocks[e].iter().map(|x| x * x).sum::<f64>()), k));
                }
            }
        }
        for &i in group {
            rotation[i] = local[i];
        }
    }
    let mut p_indices = Vec::with_capacity(4 * nodes);
    let mut p_values = Vec::with_capacity(4 * nodes);
    for i in 0..nodes {
        let (c, s) = rotation[i];
        let a = agg[i];
        p_indices.extend_from_slice(&[2 * a, 2 * a + 1, 2 * a, 2 * a + 1]);
        p_values.extend_from_slice(&[c, -s, s, c]);
    }
    let p_indptr = (0..=2 * nodes as u32).map(|r| 2 * r).collect();
    Some(crate::sparse::csr_from_parts((2 * nodes, 2 * count), p_indptr, p_indices, p_values))
}

/// Largest eigenvalue of D⁻¹A by power iteration (an estimate, from above for safety).
fn spectral_radius(a: &Csr, diag: &[f64]) -> f64 {
    let n = a.rows();
    let mut x: Vec<f64> = (0..n).map(|i| ((i * 7 + 3) % 11) as f64 / 11.0 + 0.5).collect();
    let mut y = vec![0.0; n];
    let mut rho = 1.0;
    for _ in 0..10 {
        spmv(a, &x, &mut y);
        y.iter_mut().zip(diag).for_each(|(y, d)| *y /= d);
        let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
        let xnorm = x.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm == 0.0 || xnorm == 0.0 {
            break;
        }
        rho = norm / xnorm;
        x.iter_mut().zip(&y).for_each(|(x, y)| *x = y / norm);
    }
    1.1 * rho
}

impl Amg {
    /// Builds the hierarchy of a symmetric matrix with positive diagonal.
    pub fn new(a: &Csr, options: &AmgOptions) -> Result<Self, SolveError> {
        if a.rows() != a.cols() {
            return Err(SolveError::DimensionMismatch(format!("AMG needs a square matrix, got {}x{}", a.rows(), a.cols())));
        }
        if !(options.block_size == 1 || options.block_size == 2 && a.rows() % 2 == 0) {
            return Err(SolveError::DimensionMismatch(format!(
                "AMG block size must be 1, or 2 for a matrix of even size; got {} for {} rows",
                options.block_size,
                a.rows()
            )));
        }
        let mut levels = Vec::new();
        let mut current = a.clone();
        while current.rows() > options.max_coarse && levels.len() + 1 < options.max_levels {
            let diag = diagonal_of(&current);
            if let Some(i) = diag.iter().position(|d| !(*d > 0.0)) {
                return Err(SolveError::Preconditioner(format!("AMG needs a positive diagonal; row {i} has {}", diag[i])));
            }
            let n = current.rows();
            let p0 = if options.block_size == 2 {
                let Some(p0) = parallel_transport_prolongator(&current, options.strength_threshold) else { break };
                p0
            } else {
                let (agg, count) = aggregate(&current, &diag, options.strength_threshold);
                if count >= n {
                    break;
                }
                crate::sparse::csr_from_parts((n, count), (0..=n as u32).collect(), agg, vec![1.0; n])
            };
            // P = (I − ω D⁻¹ A) P₀.
            let omega = 4.0 / 3.0 / spectral_radius(&current, &diag);
            let ap0 = multiply(&current, &p0);
            let mut scaled = ap0.clone();
            let row_starts: Vec<u32> = scaled.indptr().raw_storage().to_vec();
            let values = scaled.data_mut();
            for row in 0..n {
                let s = omega / diag[row];
                values[row_starts[row] as usize..row_starts[row + 1] as usize].iter_mut().for_each(|v| *v *= -s);
            }
            let p = &p0 + &scaled;
            let r = p.transpose_view().to_csr();
            let coarse = multiply(&r, &multiply(&current, &p));
            levels.push(Level::new(current, &diag, p, r));
            current = coarse;
        }
        let m = current.rows();
        let mut dense = vec![0.0; m * m];
        for (i, row) in current.outer_iterator().enumerate() {
            for (j, &v) in row.iter() {
                dense[i * m + j] = v;
            }
        }
        let scale = (0..m).map(|i| dense[i * m + i].abs()).fold(0.0, f64::max).max(f64::MIN_POSITIVE);
        for i in 0..m {
            dense[i * m + i] += 1e-10 * scale;
        }
        // Dense Cholesky, lower factor in place.
        for j in 0..m {
            let mut d = dense[j * m + j];
            for k in 0..j {
                d -= dense[j * m + k] * dense[j * m + k];
            }
            if !(d > 0.0) {
                return Err(SolveError::Preconditioner("AMG coarse matrix is not positive definite".into()));
            }
            let d = d.sqrt();
            dense[j * m + j] = d;
            for i in j + 1..m {
                let mut s = dense[i * m + j];
                for k in 0..j {
                    s -= dense[i * m + k] * dense[j * m + k];
                }
                dense[i * m + j] = s / d;
            }
        }
        levels.push(Level {
            a: current,
            inverse_diagonal: Vec::new(),
            diagonal_slot: Vec::new(),
            p: Csr::zero((0, 0)),
            r: Csr::zero((0, 0)),
        });
        let workspace = levels
            .windows(2)
            .map(|pair| Workspace {
                residual: vec![0.0; pair[0].a.rows()],
                coarse_rhs: vec![0.0; pair[1].a.rows()],
                coarse_x: vec![0.0; pair[1].a.rows()],
            })
            .collect();
        Ok(Self { levels, workspace: std::cell::RefCell::new(workspace), coarse_size: m, coarse_factor: dense })
    }

    /// Number of levels (including the coarsest).
    pub fn level_count(&self) -> usize {
        self.levels.len()
    }

    /// Unknowns per level, finest first.
    pub fn level_sizes(&self) -> Vec<usize> {
        self.levels.iter().map(|l| l.a.rows()).collect()
    }

    fn coarse_solve(&self, b: &[f64], x: &mut [f64]) {
        let (m, l) = (self.coarse_size, &self.coarse_factor);
        for i in 0..m {
            let mut s = b[i];
            for k in 0..i {
                s -= l[i * m + k] * x[k];
            }
            x[i] = s / l[i * m + i];
        }
        for i in (0..m).rev() {
            let mut s = x[i];
            for k in i + 1..m {
                s -= l[k * m + i] * x[k];
            }
            x[i] = s / l[i * m + i];
        }
    }

    /// Forward Gauss–Seidel from x = 0, then the residual b − A x: with a
    /// zero start the sweep only reads the strictly lower part of each row,
    /// and the residual of a forward sweep is −(strictly upper part) · x, so
    /// both together cost one pass over the matrix.
    fn presmooth(level: &Level, b: &[f64], x: &mut [f64], residual: &mut [f64]) {
        let n = level.a.rows();
        let indptr = level.a.indptr();
        let indptr = indptr.raw_storage();
        let (indices, values) = (level.a.indices(), level.a.data());
        assert!(b.len() == n && x.len() == n && residual.len() == n && indptr.len() == n + 1);
        for i in 0..n {
            // SAFETY: sprs guarantees indptr is monotone within the index and
            // value arrays and every column index is < n; diagonal_slot[i]
            // lies in row i's range by construction; b has length n.
            unsafe {
                let mut s = *b.get_unchecked(i);
                for k in *indptr.get_unchecked(i) as usize..*level.diagonal_slot.get_unchecked(i) as usize {
                    s -= values.get_unchecked(k) * x.get_unchecked(*indices.get_unchecked(k) as usize);
                }
                *x.get_unchecked_mut(i) = s * level.inverse_diagonal.get_unchecked(i);
            }
        }
        for i in 0..n {
            let mut s = 0.0;
            // SAFETY: as above; entries after the diagonal slot up to the row end.
            unsafe {
                for k in *level.diagonal_slot.get_unchecked(i) as usize + 1..*indptr.get_unchecked(i + 1) as usize {
                    s -= values.get_unchecked(k) * x.get_unchecked(*indices.get_unchecked(k) as usize);
                }
                *residual.get_unchecked_mut(i) = s;
            }
        }
    }

    /// One backward Gauss–Seidel sweep (the adjoint of the forward one, so
    /// the V-cycle is symmetric).
    fn postsmooth(level: &Level, b: &[f64], x: &mut [f64]) {
        let n = level.a.rows();
        let indptr = level.a.indptr();
        let indptr = indptr.raw_storage();
        let (indices, values) = (level.a.indices(), level.a.data());
        assert!(b.len() == n && x.len() == n && indptr.len() == n + 1);
        for i in (0..n).rev() {
            let mut s = b[i];
            // SAFETY: as in `presmooth`.
            unsafe {
                let d = *level.diagonal_slot.get_unchecked(i) as usize;
                for k in *indptr.get_unchecked(i) as usize..d {
                    s -= values.get_unchecked(k) * x.get_unchecked(*indices.get_unchecked(k) as usize);
                }
                for k in d + 1..*indptr.get_unchecked(i + 1) as usize {
                    s -= values.get_unchecked(k) * x.get_unchecked(*indices.get_unchecked(k) as usize);
                }
                *x.get_unchecked_mut(i) = s * level.inverse_diagonal.get_unchecked(i);
            }
        }
    }

    fn vcycle(&self, k: usize, b: &[f64], x: &mut [f64], workspace: &mut [Workspace]) {
        if k + 1 == self.levels.len() {
            self.coarse_solve(b, x);
            return;
        }
        let level = &self.levels[k];
        let (work, coarser) = workspace.split_first_mut().unwrap_or_else(|| unreachable!("one workspace per level above the coarsest"));
        Self::presmooth(level, b, x, &mut work.residual);
        spmv(&level.r, &work.residual, &mut work.coarse_rhs);
        self.vcycle(k + 1, &work.coarse_rhs, &mut work.coarse_x, coarser);
        spmv(&level.p, &work.coarse_x, &mut work.residual);
        x.iter_mut().zip(&work.residual).for_each(|(x, c)| *x += c);
        Self::postsmooth(level, b, x);
    }
}

impl Preconditioner for Amg {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        let mut workspace = self.workspace.borrow_mut();
        self.vcycle(0, r, z, &mut workspace);
    }
}
