//! Aggregation and tentative prolongators: greedy aggregation on the strong
//! couplings of a matrix, and for 2×2-block matrices (real or complex) a
//! parallel field on every aggregate (see the module notes of `amg`).

use crate::sparse::{block_rows, csr_from_parts, diagonal_of, BlockRows, Complex, ComplexCsr, Csr};

/// The aggregate of a node that has no strong coupling and whose diagonal
/// dominates its row (a_ii ≥ [`DOMINANCE`] · Σ_{j≠i} |a_ij|): it gets no
/// coarse unknown (its row of the tentative prolongator is empty), since
/// Gauss–Seidel alone resolves such a row (Vaněk, Mandel & Brezina 1996,
/// §4). A level of such rows (a mass matrix, M + tL with small t) needs no
/// coarse level. A row without strong couplings that its diagonal does not
/// dominate (many weak ones, as at a high-valence vertex of a Laplacian)
/// still carries the near-kernel and forms an aggregate of its own.
pub(super) const ISOLATED: u32 = u32::MAX;

/// Diagonal dominance that lets a row without strong couplings go without a coarse unknown.
const DOMINANCE: f64 = 2.0;

/// Greedy aggregation; returns the aggregate of every row ([`ISOLATED`] for
/// rows without strong couplings) and the number of aggregates.
pub(super) fn aggregate(a: &Csr, diag: &[f64], theta: f64) -> (Vec<u32>, usize) {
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
    let dominated = |i: usize, row: sprs::CsVecViewI<'_, f64, u32>| {
        diag[i] >= DOMINANCE * row.iter().filter(|&(j, _)| j != i).map(|(_, v)| v.abs()).sum::<f64>()
    };
    const FREE: u32 = u32::MAX - 1;
    let mut agg: Vec<u32> =
        a.outer_iterator().enumerate().map(|(i, row)| if strong(i).is_empty() && dominated(i, row) { ISOLATED } else { FREE }).collect();
    let mut count = 0u32;
    // Pass 1: a root whose strong neighbours are all free takes them.
    for i in 0..n {
        if agg[i] != FREE {
            continue;
        }
        if strong(i).iter().all(|&j| agg[j] == FREE) {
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
        if *slot == FREE {
            if let Some(&j) = strong(i).iter().find(|&&j| snapshot[j] < FREE) {
                *slot = snapshot[j];
            }
        }
    }
    // Pass 3: what is left forms new aggregates with its free strong neighbours.
    for i in 0..n {
        if agg[i] == FREE {
            agg[i] = count;
            for &j in strong(i) {
                if agg[j] == FREE {
                    agg[j] = count;
                }
            }
            count += 1;
        }
    }
    (agg, count as usize)
}

/// Whether `count` aggregates of `n` nodes make a useful coarse level: at
/// least one, and fewer than the nodes.
fn coarsens(count: usize, n: usize) -> bool {
    count > 0 && count < n
}

/// Row pointers of a prolongator with one entry per aggregated row and none
/// for [`ISOLATED`] ones, `width` entries per row.
fn prolongator_indptr(agg: &[u32], width: u32) -> Vec<u32> {
    let mut indptr = Vec::with_capacity(agg.len() + 1);
    indptr.push(0u32);
    let mut total = 0u32;
    for &g in agg {
        total += if g == ISOLATED { 0 } else { width };
        indptr.push(total);
    }
    indptr
}

/// The piecewise-constant tentative prolongator of a scalar matrix, or
/// `None` when aggregation would not coarsen.
pub(super) fn constant_prolongator(a: &Csr, diag: &[f64], theta: f64) -> Option<Csr> {
    let n = a.rows();
    let (agg, count) = aggregate(a, diag, theta);
    if !coarsens(count, n) {
        return None;
    }
    let indptr = prolongator_indptr(&agg, 1);
    let indices: Vec<u32> = agg.into_iter().filter(|&g| g != ISOLATED).collect();
    let values = vec![1.0; indices.len()];
    Some(csr_from_parts((n, count), indptr, indices, values))
}

/// The rotation closest to a 2×2 matrix `m` (row-major), as (cos, sin).
fn closest_rotation(m: [f64; 4]) -> (f64, f64) {
    let (c, s) = (m[0] + m[3], m[2] - m[1]);
    let r = crate::numeric::length_2d(c, s);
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

/// The node graph of a 2×2-block matrix: each node's block columns
/// (ascending) and the row-major 2×2 blocks in the same order. A complex
/// matrix is read in place, each entry α + iβ as the block αI + βJ.
enum BlockGraph<'a> {
    Real(BlockRows),
    Complex { indptr: std::borrow::Cow<'a, [u32]>, matrix: &'a ComplexCsr },
}

impl<'a> BlockGraph<'a> {
    fn of_complex(matrix: &'a ComplexCsr) -> Self {
        Self::Complex { indptr: matrix.proper_indptr(), matrix }
    }

    fn indptr(&self) -> &[u32] {
        match self {
            Self::Real(rows) => &rows.indptr,
            Self::Complex { indptr, .. } => indptr,
        }
    }

    fn indices(&self) -> &[u32] {
        match self {
            Self::Real(rows) => &rows.indices,
            Self::Complex { matrix, .. } => matrix.indices(),
        }
    }

    fn nodes(&self) -> usize {
        self.indptr().len() - 1
    }

    /// Squared Frobenius norms of the stored blocks, in storage order.
    fn squared_norms(&self) -> Vec<f64> {
        let squared = |b: [f64; 4]| b.iter().map(|x| x * x).sum::<f64>();
        match self {
            Self::Real(rows) => rows.blocks.iter().map(|b| squared(*b)).collect(),
            Self::Complex { matrix, .. } => matrix.data().iter().map(|z| squared([z.re, -z.im, z.im, z.re])).collect(),
        }
    }

    /// The Frobenius norms of the blocks (from their squares), negated off
    /// the diagonal: the scalar graph that aggregation reads strengths from.
    fn strength_graph(&self, squared_norms: &[f64]) -> Csr {
        let (indptr, indices) = (self.indptr(), self.indices());
        let mut norms: Vec<f64> = squared_norms.iter().map(|s| -s.sqrt()).collect();
        for i in 0..self.nodes() {
            let row = indptr[i] as usize..indptr[i + 1] as usize;
            if let Some(k) = indices[row.clone()].iter().position(|&j| j as usize == i) {
                norms[row.start + k] = -norms[row.start + k];
            }
        }
        let n = self.nodes();
        csr_from_parts((n, n), indptr.to_vec(), indices.to_vec(), norms)
    }
}

/// Nodes per aggregate below which a level of a 2×2-block matrix is
/// aggregated again at a quarter of the strength threshold. Coarse levels
/// with few strong couplings left stall below 2. On the finest level of a
/// triangle mesh, whose cotangent weights vary widely, the vector threshold
/// of 0.25 leaves most edges weak: the mountain (25.6k vertices) made
/// aggregates of 2.8 nodes, and its second level held more entries than its
/// first (201k against 178k). Aggregated again at 0.0625 its second level
/// holds 56k: the smoothest field's multigrid setup takes half the time
/// (76 → 40 ms natively), LOBPCG 27 iterations instead of 26, and the
/// field 0.77× the time in wasm. Wingnut (3.2 nodes per aggregate) would
/// take 46 iterations instead of 32 there, as long in all; the quad meshes
/// make 4 to 6.
const MIN_NODES_PER_AGGREGATE: f64 = 3.0;

/// The nodes over which each aggregate's parallel field is walked (see
/// [`parallel_fields`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Walk {
    /// The members and their neighbours: the finest level, where quads'
    /// diagonals couple vertices by negative weights.
    Neighbourhood,
    /// The members only: a coarse level, whose Galerkin couplings between
    /// aggregates sum many fine ones and are edge-like. Measured against
    /// [`Walk::Neighbourhood`] on every level (LOBPCG iterations of the
    /// smoothest field): equal on wingnut, Spot, Blub, the scan-like mesh and
    /// the icospheres, 22 → 21 on the knot, 27 → 26 on the mountain, 24 → 20
    /// on the 131k torus, 24 → 26 on mixedFaring; the cube spheres' clustered
    /// spectra move either way (3.5k–100k vertices: 66/67/55/71/93/54 →
    /// 71/57/56/107/63/64). Walking a coarse level's wide rows through the
    /// neighbourhood took most of that level's aggregation time: the vector
    /// multigrid's setup on wingnut takes 11% fewer instructions.
    Members,
}

/// Aggregates with a parallel field on each.
struct TransportAggregates {
    /// The aggregate of every node.
    aggregate: Vec<u32>,
    /// Number of aggregates.
    count: usize,
    /// (cos, sin) of every node's rotation in its aggregate's field.
    rotation: Vec<(f64, f64)>,
}

/// Aggregates of a block graph and the rotation of every node in the
/// parallel field of its aggregate, or `None` when aggregation would not coarsen.
fn transport_aggregates(graph: &BlockGraph, theta: f64, walk: Walk) -> Option<TransportAggregates> {
    let nodes = graph.nodes();
    let squared_norms = graph.squared_norms();
    let strength = graph.strength_graph(&squared_norms);
    let strength_diagonal = diagonal_of(&strength);
    let (mut agg, mut count) = aggregate(&strength, &strength_diagonal, theta);
    if (count as f64) * MIN_NODES_PER_AGGREGATE > nodes as f64 {
        // Coarsening too slowly: aggregate again with a weaker notion of strength.
        (agg, count) = aggregate(&strength, &strength_diagonal, theta / 4.0);
    }
    if !coarsens(count, nodes) {
        return None;
    }
    let (indptr, indices) = (graph.indptr(), graph.indices());
    let rotation = match graph {
        BlockGraph::Real(rows) => parallel_fields(walk, indptr, indices, |e| rows.blocks[e], &squared_norms, &agg, count),
        BlockGraph::Complex { matrix, .. } => {
            let data = matrix.data();
            parallel_fields(walk, indptr, indices, |e| [data[e].re, -data[e].im, data[e].im, data[e].re], &squared_norms, &agg, count)
        }
    };
    Some(TransportAggregates { aggregate: agg, count, rotation })
}

/// The walk of [`transport_aggregates`] on the graph `indptr`, `indices`
/// with stored blocks `block(e)` and their squared norms: every node's
/// rotation in the parallel field of its aggregate `agg` (of `count`).
///
/// A parallel field on each aggregate: transport outwards from its root in
/// order of coupling strength (Prim), each node taking the rotation of the
/// Gauss–Seidel update −Σ_k A_jk R_k over its already placed neighbours k.
/// With u_j ≈ R_jk u_k and A_jk = −w_jk R_jk that update is Σ_k w_jk R_j,
/// so it is right whenever the positive weights dominate; a single block
/// cannot tell R_jk from −R_jk (a negative weight, as across the diagonals
/// of quads). With [`Walk::Neighbourhood`] the walk may pass through the
/// aggregate's neighbours, so that a member attached only by such a
/// coupling still gets its sign from the edge-like couplings around it.
fn parallel_fields(
    walk: Walk,
    indptr: &[u32],
    indices: &[u32],
    block: impl Fn(usize) -> [f64; 4],
    squared_norms: &[f64],
    agg: &[u32],
    count: usize,
) -> Vec<(f64, f64)> {
    let nodes = agg.len();
    // The members of every aggregate, ascending (its first is the walk's root).
    let mut member_ptr = vec![0usize; count + 1];
    for &g in agg.iter().filter(|&&g| g != ISOLATED) {
        member_ptr[g as usize + 1] += 1;
    }
    for g in 0..count {
        member_ptr[g + 1] += member_ptr[g];
    }
    let mut members = vec![0usize; member_ptr[count]];
    let mut next = member_ptr[..count].to_vec();
    for (i, &g) in agg.iter().enumerate().filter(|&(_, &g)| g != ISOLATED) {
        members[next[g as usize]] = i;
        next[g as usize] += 1;
    }
    let mut rotation: Vec<(f64, f64)> = vec![(1.0, 0.0); nodes];
    let mut local: Vec<(f64, f64)> = vec![(1.0, 0.0); nodes];
    let mut region = vec![u32::MAX; nodes];
    let mut placed = vec![u32::MAX; nodes];
    // The aggregate whose walk last queued each node, and with what strength.
    let mut queued = vec![(u32::MAX, 0.0f64); nodes];
    let mut heap = std::collections::BinaryHeap::new();
    for (g, window) in member_ptr.windows(2).enumerate() {
        let (g, group) = (g as u32, &members[window[0]..window[1]]);
        for &i in group {
            region[i] = g;
            if walk == Walk::Neighbourhood {
                for e in indptr[i] as usize..indptr[i + 1] as usize {
                    region[indices[e] as usize] = g;
                }
            }
        }
        heap.clear();
        heap.push((Strength(f64::INFINITY), group[0]));
        // The walk ends once every member is placed: the rest of the region
        // only ever serves as stepping stones towards members.
        let mut unplaced = group.len();
        while let Some((_, j)) = heap.pop() {
            if placed[j] == g {
                continue;
            }
            // One pass over j's row: the transport from its placed
            // neighbours, and the queueing of the unplaced ones (pushed
            // after the last member too, where the walk then ends unread).
            let mut m = [0.0; 4];
            let mut any = false;
            let row = indptr[j] as usize..indptr[j + 1] as usize;
            for (e, &k) in row.clone().zip(&indices[row]) {
                let k = k as usize;
                if k == j {
                    continue;
                }
                if placed[k] == g {
                    let (b, (c, s)) = (block(e), local[k]);
                    m[0] -= b[0] * c + b[1] * s;
                    m[1] -= -b[0] * s + b[1] * c;
                    m[2] -= b[2] * c + b[3] * s;
                    m[3] -= -b[2] * s + b[3] * c;
                    any = true;
                } else if region[k] == g {
                    // Only a stronger coupling than k already has in the heap changes when k is placed.
                    let strength = squared_norms[e];
                    if queued[k].0 != g || strength > queued[k].1 {
                        queued[k] = (g, strength);
                        heap.push((Strength(strength), k));
                    }
                }
            }
            local[j] = if any { closest_rotation(m) } else { (1.0, 0.0) };
            placed[j] = g;
            if agg[j] == g {
                unplaced -= 1;
                if unplaced == 0 {
                    break;
                }
            }
        }
        for &i in group {
            rotation[i] = local[i];
        }
    }
    rotation
}

/// Tentative prolongator of a real 2×2-block matrix: each node's two
/// unknowns are its aggregate's two turned by the node's rotation.
pub(super) fn real_transport_prolongator(a: &Csr, theta: f64, walk: Walk) -> Option<Csr> {
    let TransportAggregates { aggregate: agg, count, rotation } = transport_aggregates(&BlockGraph::Real(block_rows(a)), theta, walk)?;
    let nodes = agg.len();
    let mut indices = Vec::with_capacity(4 * nodes);
    let mut values = Vec::with_capacity(4 * nodes);
    for (&g, &(c, s)) in agg.iter().zip(&rotation).filter(|&(&g, _)| g != ISOLATED) {
        indices.extend_from_slice(&[2 * g, 2 * g + 1, 2 * g, 2 * g + 1]);
        values.extend_from_slice(&[c, -s, s, c]);
    }
    // Two rows per node, two entries per row of an aggregated node.
    let rows: Vec<u32> = agg.iter().flat_map(|&g| [g, g]).collect();
    let indptr = prolongator_indptr(&rows, 2);
    Some(csr_from_parts((2 * nodes, 2 * count), indptr, indices, values))
}

/// Tentative prolongator of a complex matrix: each node's value is its
/// aggregate's times the unit complex number of the node's rotation.
pub(super) fn complex_transport_prolongator(a: &ComplexCsr, theta: f64, walk: Walk) -> Option<ComplexCsr> {
    let TransportAggregates { aggregate: agg, count, rotation } = transport_aggregates(&BlockGraph::of_complex(a), theta, walk)?;
    let nodes = agg.len();
    let indptr = prolongator_indptr(&agg, 1);
    let (indices, values): (Vec<u32>, Vec<Complex>) =
        agg.iter().zip(&rotation).filter(|&(&g, _)| g != ISOLATED).map(|(&g, &(c, s))| (g, Complex::new(c, s))).unzip();
    Some(csr_from_parts((nodes, count), indptr, indices, values))
}
