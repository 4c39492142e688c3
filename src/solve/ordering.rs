//! Fill-reducing orderings for sparse Cholesky: nested dissection by
//! breadth-first level structures (George 1973; George & Liu 1981).
//!
//! The graph of a mesh matrix is split at a small level of a breadth-first
//! search from a pseudo-peripheral vertex (the level nearest the middle, in
//! vertex count, among the smallest ones; for large pieces the best of
//! several searches, see [`MANY_ROOTS_SIZE`]), the two sides are ordered
//! recursively and the separator last; pieces of at most [`LEAF_SIZE`]
//! vertices are ordered by minimum degree (their neighbours in the
//! separators counted), pieces too shallow to split by reverse Cuthill–McKee.
//! On the graphs of surface meshes (planar-like, separators of size O(√n))
//! this keeps the factor's fill near O(n log n).

use crate::sparse::Csr;

/// Pieces this small are not split further.
pub const LEAF_SIZE: usize = 96;

/// Pieces larger than this are also split from [`EXTRA_ROOTS`] more
/// vertices, spread along the search from the pseudo-peripheral one, and
/// the split (A, B, S) of least |S| / (|A| |B|) is kept: a short separator
/// that is not lopsided. A level set of one search follows that search's
/// metric (on a cube sphere, from a corner, a belt of diagonal steps, where
/// the square belt around a face is shorter), and the top separators carry
/// most of the factor's work. Measured: 17% fewer multiply-adds on the 112k
/// scan-like mesh, 11% on a 100k cube sphere, 9% on a 131k quad torus, for
/// 25–30% more ordering time.
pub const MANY_ROOTS_SIZE: usize = 20_000;

/// How many more searches split a piece larger than [`MANY_ROOTS_SIZE`].
pub const EXTRA_ROOTS: usize = 4;

/// (left, right, separator).
type Split = (Vec<u32>, Vec<u32>, Vec<u32>);

/// The adjacency of a symmetric pattern, without the diagonal.
struct Graph {
    offsets: Vec<usize>,
    neighbours: Vec<u32>,
}

impl Graph {
    fn of(a: &Csr) -> Self {
        let n = a.rows();
        let mut offsets = Vec::with_capacity(n + 1);
        let mut neighbours = Vec::with_capacity(a.nnz());
        offsets.push(0);
        for (i, row) in a.outer_iterator().enumerate() {
            neighbours.extend(row.indices().iter().copied().filter(|&j| j as usize != i));
            offsets.push(neighbours.len());
        }
        Self { offsets, neighbours }
    }

    fn neighbours(&self, v: usize) -> &[u32] {
        &self.neighbours[self.offsets[v]..self.offsets[v + 1]]
    }
}

/// A vertex's piece and breadth-first level, side by side: a search reads both for every neighbour.
#[derive(Clone, Copy)]
struct Mark {
    piece: u32,
    level: u32,
}

/// Scratch space shared by the recursion: each vertex's piece
/// (`mark[v].piece == id` while the piece `id` is processed) and BFS level.
struct Work<'g> {
    graph: &'g Graph,
    mark: Vec<Mark>,
    next_piece: u32,
    order: Vec<u32>,
}

/// A permutation `perm` (new index → old index) that reduces the fill of the
/// Cholesky factor of the symmetric matrix `a` (only its pattern is read).
/// A matrix of 2×2 blocks (rows 2v and 2v + 1 with one pattern that pairs
/// columns, as a 2V×2V Hessian of planar maps) is ordered by its vertex graph,
/// each vertex's two unknowns kept together.
pub fn nested_dissection(a: &Csr) -> Vec<u32> {
    if let Some(vertices) = paired_rows(a) {
        return dissect(&vertices).iter().flat_map(|&v| [2 * v, 2 * v + 1]).collect();
    }
    dissect(&Graph::of(a))
}

/// The vertex graph of a 2×2-block pattern, or None when `a` is not one.
fn paired_rows(a: &Csr) -> Option<Graph> {
    let n = a.rows();
    if n < 2 || n % 2 != 0 {
        return None;
    }
    let indptr = a.indptr();
    let indptr = indptr.raw_storage();
    let indices = a.indices();
    let row = |i: usize| &indices[indptr[i] as usize..indptr[i + 1] as usize];
    let mut offsets = Vec::with_capacity(n / 2 + 1);
    let mut neighbours = Vec::with_capacity(a.nnz() / 4);
    offsets.push(0);
    for v in 0..n / 2 {
        let (even, odd) = (row(2 * v), row(2 * v + 1));
        if even != odd || even.len() % 2 != 0 || even.chunks_exact(2).any(|c| c[0] % 2 != 0 || c[1] != c[0] + 1) {
            return None;
        }
        neighbours.extend(even.chunks_exact(2).map(|c| c[0] / 2).filter(|&w| w as usize != v));
        offsets.push(neighbours.len());
    }
    Some(Graph { offsets, neighbours })
}

/// Nested dissection of a graph.
fn dissect(graph: &Graph) -> Vec<u32> {
    let n = graph.offsets.len() - 1;
    let mut work = Work { graph, mark: vec![Mark { piece: 0, level: u32::MAX }; n], next_piece: 1, order: Vec::with_capacity(n) };
    let all: Vec<u32> = (0..n as u32).collect();
    work.dissect(all, 0);
    work.order
}

impl Work<'_> {
    /// Appends an order of `vertices` (all carrying piece id `id`) to `self.order`.
    fn dissect(&mut self, vertices: Vec<u32>, id: u32) {
        // An explicit stack of pieces: (vertices, id, separator to append after both halves).
        enum Task {
            Piece(Vec<u32>, u32),
            Emit(Vec<u32>),
        }
        let mut stack = vec![Task::Piece(vertices, id)];
        while let Some(task) = stack.pop() {
            let (vertices, id) = match task {
                Task::Emit(separator) => {
                    self.order.extend(separator);
                    continue;
                }
                Task::Piece(v, id) => (v, id),
            };
            if vertices.len() <= LEAF_SIZE {
                self.minimum_degree(&vertices);
                continue;
            }
            // One search from the piece's first vertex tells whether the piece
            // is connected, and it is the first search of the pseudo-peripheral one.
            let first = self.levels(vertices[0], id);
            if first.0.len() < vertices.len() {
                let components = self.components(first.0, &vertices, id);
                // Independent pieces: each ordered by itself (pushed in reverse, so processed in order).
                for component in components.into_iter().rev() {
                    let cid = self.fresh(&component);
                    stack.push(Task::Piece(component, cid));
                }
                continue;
            }
            match self.split(first, id) {
                Some((left, right, separator)) => {
                    let (lid, rid) = (self.fresh(&left), self.fresh(&right));
                    // Separator last: left, right, then separator.
                    stack.push(Task::Emit(separator));
                    stack.push(Task::Piece(right, rid));
                    stack.push(Task::Piece(left, lid));
                }
                None => self.reverse_cuthill_mckee(&vertices, id),
            }
        }
    }

    /// Gives `vertices` a new piece id.
    fn fresh(&mut self, vertices: &[u32]) -> u32 {
        let id = self.next_piece;
        self.next_piece += 1;
        for &v in vertices {
            self.mark[v as usize].piece = id;
        }
        id
    }

    /// Breadth-first levels from `start` inside piece `id`: the vertices in visit order and the level starts.
    fn levels(&mut self, start: u32, id: u32) -> (Vec<u32>, Vec<usize>) {
        let mut visited = vec![start];
        let mut starts = vec![0];
        self.mark[start as usize].level = 0;
        let mut head = 0;
        while head < visited.len() {
            let v = visited[head];
            let l = self.mark[v as usize].level;
            head += 1;
            for &w in self.graph.neighbours(v as usize) {
                if self.mark[w as usize].piece == id && self.mark[w as usize].level == u32::MAX {
                    self.mark[w as usize].level = l + 1;
                    if starts.len() as u32 == l + 1 {
                        starts.push(visited.len());
                    }
                    visited.push(w);
                }
            }
        }
        starts.push(visited.len());
        (visited, starts)
    }

    fn clear_levels(&mut self, visited: &[u32]) {
        for &v in visited {
            self.mark[v as usize].level = u32::MAX;
        }
    }

    /// The connected components of piece `id`, the first being `first`, the
    /// search from `vertices[0]` (its levels still marked).
    fn components(&mut self, first: Vec<u32>, vertices: &[u32], id: u32) -> Vec<Vec<u32>> {
        let mut seen = first.len();
        let mut out = vec![first];
        for &v in vertices {
            if self.mark[v as usize].level != u32::MAX {
                continue;
            }
            let (visited, _) = self.levels(v, id);
            seen += visited.len();
            out.push(visited);
            if seen == vertices.len() {
                break;
            }
        }
        for c in &out {
            self.clear_levels(c);
        }
        out
    }

    /// Levels from a vertex of nearly maximal eccentricity: restarts from the
    /// last level's vertex of least degree while the structure gets deeper.
    /// The levels are left marked; the caller clears them.
    fn pseudo_peripheral(&mut self, start: u32, id: u32) -> (Vec<u32>, Vec<usize>) {
        let first = self.levels(start, id);
        self.pseudo_peripheral_from(first, id)
    }

    /// [`Work::pseudo_peripheral`] from the levels of a search already done.
    fn pseudo_peripheral_from(&mut self, first: (Vec<u32>, Vec<usize>), id: u32) -> (Vec<u32>, Vec<usize>) {
        let (mut visited, mut starts) = first;
        for _ in 0..8 {
            let last = &visited[starts[starts.len() - 2]..];
            let degree = |v: u32| self.graph.neighbours(v as usize).iter().filter(|&&w| self.mark[w as usize].piece == id).count();
            let Some(&candidate) = last.iter().min_by_key(|&&v| degree(v)) else { break };
            self.clear_levels(&visited);
            let (deeper, deeper_starts) = self.levels(candidate, id);
            let grew = deeper_starts.len() > starts.len();
            (visited, starts) = (deeper, deeper_starts);
            if !grew {
                break;
            }
        }
        (visited, starts)
    }

    /// A level separator of a connected piece, given the levels `first` of a
    /// search from one of its vertices: (left, right, separator), or
    /// None when the level structure is too shallow to split. Only the
    /// vertices of a level with a neighbour in the next level separate; the
    /// others join the left side (George & Liu 1981, §8.2), and the level is
    /// chosen by the size of what remains.
    fn split(&mut self, first: (Vec<u32>, Vec<usize>), id: u32) -> Option<Split> {
        let (visited, starts) = self.pseudo_peripheral_from(first, id);
        let n = visited.len();
        let mut best = self.level_split(&visited, &starts, id);
        if n > MANY_ROOTS_SIZE {
            // Separators per vertex pair split: a short one, and not too lopsided.
            let score = |s: &Split| s.2.len() as f64 / (s.0.len() as f64 * s.1.len() as f64);
            for k in 1..=EXTRA_ROOTS {
                let root = visited[(k * n) / (EXTRA_ROOTS + 1)];
                let (others, other_starts) = self.levels(root, id);
                let candidate = self.level_split(&others, &other_starts, id);
                let better = match (&candidate, &best) {
                    (Some(c), Some(b)) => score(c) < score(b),
                    (candidate, best) => candidate.is_some() && best.is_none(),
                };
                if better {
                    best = candidate;
                }
            }
        }
        best
    }

    /// The level split of a piece searched from one vertex (`visited` in
    /// order, level k at `starts[k]..starts[k + 1]`, still marked); clears the levels.
    fn level_split(&mut self, visited: &[u32], starts: &[usize], id: u32) -> Option<Split> {
        let depth = starts.len() - 1;
        if depth < 3 {
            self.clear_levels(visited);
            return None;
        }
        let separating = |work: &Self, k: usize, v: u32| {
            work.graph
                .neighbours(v as usize)
                .iter()
                .any(|&w| work.mark[w as usize].piece == id && work.mark[w as usize].level == k as u32 + 1)
        };
        let trimmed = |work: &Self, k: usize| visited[starts[k]..starts[k + 1]].iter().filter(|&&v| separating(work, k, v)).count();
        // Among levels whose start lies in the middle 40% of the vertices, the smallest.
        let n = visited.len();
        let (lo, hi) = ((3 * n) / 10, (7 * n) / 10);
        let off_middle = |k: usize| (starts[k] as i64 - (n / 2) as i64).unsigned_abs();
        let best = (1..depth - 1)
            .filter(|&k| starts[k] >= lo && starts[k] <= hi)
            .min_by_key(|&k| (trimmed(self, k), off_middle(k)))
            .or_else(|| (1..depth - 1).min_by_key(|&k| off_middle(k)));
        let Some(best) = best else {
            self.clear_levels(visited);
            return None;
        };
        let mut left = visited[..starts[best]].to_vec();
        let mut separator = Vec::new();
        for &v in &visited[starts[best]..starts[best + 1]] {
            if separating(self, best, v) {
                separator.push(v);
            } else {
                left.push(v);
            }
        }
        let right = visited[starts[best + 1]..].to_vec();
        self.clear_levels(visited);
        Some((left, right, separator))
    }

    /// Minimum-degree order of a small piece: the vertex of fewest neighbours
    /// in the elimination graph goes first, its neighbours become a clique.
    /// Neighbours outside the piece (separator vertices, ordered after it)
    /// count, so that fill reaching the separators is avoided too.
    fn minimum_degree(&mut self, vertices: &[u32]) {
        let k = vertices.len();
        if k == 0 {
            return;
        }
        // Local indices in `level`: the piece's vertices 0..k, then its outside neighbours.
        let mut local: Vec<u32> = vertices.to_vec();
        for (i, &v) in vertices.iter().enumerate() {
            self.mark[v as usize].level = i as u32;
        }
        for &v in vertices {
            for &w in self.graph.neighbours(v as usize) {
                if self.mark[w as usize].level == u32::MAX {
                    self.mark[w as usize].level = local.len() as u32;
                    local.push(w);
                }
            }
        }
        let words = local.len().div_ceil(64);
        let mut rows = vec![0u64; k * words];
        for (i, &v) in vertices.iter().enumerate() {
            for &w in self.graph.neighbours(v as usize) {
                let j = self.mark[w as usize].level as usize;
                rows[i * words + j / 64] |= 1 << (j % 64);
            }
        }
        self.clear_levels(&local);
        let mut alive = vec![true; k];
        let mut clique = vec![0u64; words];
        let count = |row: &[u64]| row.iter().map(|w| w.count_ones()).sum::<u32>();
        // Only the rows of an eliminated vertex's neighbours change, so only their degrees are counted again.
        let mut degree: Vec<u32> = rows.chunks_exact(words).map(count).collect();
        for _ in 0..k {
            let Some(v) = (0..k).filter(|&i| alive[i]).min_by_key(|&i| degree[i]) else { break };
            alive[v] = false;
            self.order.push(vertices[v]);
            clique.copy_from_slice(&rows[v * words..(v + 1) * words]);
            // The piece's vertices among v's neighbours, by the set bits of its row.
            for (w, &bits) in clique.iter().enumerate().take(k.div_ceil(64)) {
                let mut bits = bits;
                while bits != 0 {
                    let u = 64 * w + bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    if u >= k || !alive[u] {
                        continue;
                    }
                    let row = &mut rows[u * words..(u + 1) * words];
                    for (r, c) in row.iter_mut().zip(&clique) {
                        *r |= c;
                    }
                    row[u / 64] &= !(1 << (u % 64));
                    row[v / 64] &= !(1 << (v % 64));
                    degree[u] = count(row);
                }
            }
        }
        // Retire the piece so that later pieces' searches never enter it.
        for &v in vertices {
            self.mark[v as usize].piece = u32::MAX;
        }
    }

    /// Reverse Cuthill–McKee order of a small piece (each component from a pseudo-peripheral vertex).
    fn reverse_cuthill_mckee(&mut self, vertices: &[u32], id: u32) {
        let mut piece_order = Vec::with_capacity(vertices.len());
        for &v in vertices {
            if self.mark[v as usize].level != u32::MAX {
                continue;
            }
            let (visited, _) = self.pseudo_peripheral(v, id);
            piece_order.extend_from_slice(&visited);
            if piece_order.len() == vertices.len() {
                break;
            }
        }
        self.clear_levels(&piece_order);
        // Retire the piece so that later pieces' searches never enter it.
        for &v in vertices {
            self.mark[v as usize].piece = u32::MAX;
        }
        self.order.extend(piece_order.into_iter().rev());
    }
}
