//! Connectivity derived once from the face lists: edges oriented from the
//! lower to the higher vertex id, corner↔edge signs, vertex↔corner incidence,
//! boundary loops and connected components.

/// Topology of a [`super::PolyMesh`].
///
/// Global edge `e` is `edges()[e] = [lo, hi]` with `lo < hi`, sorted
/// lexicographically. Corner `c` (the i-th vertex of a face) owns the local
/// edge `(v_i, v_{i+1})`, which is global edge `corner_edge(c)` traversed with
/// sign `corner_sign(c)` (+1 when `v_i < v_{i+1}`).
#[derive(Debug, Clone)]
pub struct Topology {
    edges: Vec<[u32; 2]>,
    corner_edge: Vec<u32>,
    corner_sign: Vec<i8>,
    corner_face: Vec<u32>,
    edge_corner_offsets: Vec<u32>,
    edge_corners: Vec<u32>,
    vertex_corner_offsets: Vec<u32>,
    vertex_corners: Vec<u32>,
    boundary_loops: Vec<Vec<u32>>,
    vertex_component: Vec<u32>,
    component_count: usize,
}

/// Counting sort of `keys` into buckets `0..bucket_count`: returns (offsets, items)
/// where `items[offsets[k]..offsets[k + 1]]` are the indices i with `keys[i] == k`,
/// in increasing order.
pub(crate) fn bucket(keys: &[u32], bucket_count: usize) -> (Vec<u32>, Vec<u32>) {
    let mut offsets = vec![0u32; bucket_count + 1];
    for &k in keys {
        offsets[k as usize + 1] += 1;
    }
    for k in 0..bucket_count {
        offsets[k + 1] += offsets[k];
    }
    let mut fill = offsets.clone();
    let mut items = vec![0u32; keys.len()];
    for (i, &k) in keys.iter().enumerate() {
        let slot = &mut fill[k as usize];
        items[*slot as usize] = i as u32;
        *slot += 1;
    }
    (offsets, items)
}

impl Topology {
    /// Builds the topology of `vertex_count` vertices and the given faces.
    pub(crate) fn build(vertex_count: usize, face_offsets: &[u32], face_vertices: &[u32]) -> Self {
        let corner_count = face_vertices.len();
        let mut corner_face = vec![0u32; corner_count];
        let mut corner_next = vec![0u32; corner_count];
        for f in 0..face_offsets.len() - 1 {
            let (s, e) = (face_offsets[f] as usize, face_offsets[f + 1] as usize);
            for c in s..e {
                corner_face[c] = f as u32;
                corner_next[c] = face_vertices[if c + 1 == e { s } else { c + 1 }];
            }
        }
        // Edges: bucket the corners by their lower vertex, then group by the higher one.
        let lows: Vec<u32> = (0..corner_count).map(|c| face_vertices[c].min(corner_next[c])).collect();
        let (low_offsets, mut by_low) = bucket(&lows, vertex_count);
        let high = |c: u32| face_vertices[c as usize].max(corner_next[c as usize]);
        let mut edges = Vec::with_capacity(corner_count / 2 + 1);
        let mut corner_edge = vec![0u32; corner_count];
        let mut edge_corner_offsets = Vec::with_capacity(corner_count / 2 + 2);
        edge_corner_offsets.push(0u32);
        for lo in 0..vertex_count {
            let run = &mut by_low[low_offsets[lo] as usize..low_offsets[lo + 1] as usize];
            run.sort_unstable_by_key(|&c| (high(c), c));
            let mut i = 0;
            while i < run.len() {
                let hi = high(run[i]);
                let e = edges.len() as u32;
                edges.push([lo as u32, hi]);
                while i < run.len() && high(run[i]) == hi {
                    corner_edge[run[i] as usize] = e;
                    i += 1;
                }
                edge_corner_offsets.push((low_offsets[lo] as usize + i) as u32);
            }
        }
        let edge_corners = by_low;
        let corner_sign = (0..corner_count).map(|c| if face_vertices[c] < corner_next[c] { 1 } else { -1 }).collect();
        let (vertex_corner_offsets, vertex_corners) = bucket(face_vertices, vertex_count);

        let mut topo = Self {
            edges,
            corner_edge,
            corner_sign,
            corner_face,
            edge_corner_offsets,
            edge_corners,
            vertex_corner_offsets,
            vertex_corners,
            boundary_loops: Vec::new(),
            vertex_component: Vec::new(),
            component_count: 0,
        };
        topo.boundary_loops = topo.trace_boundary_loops(face_vertices, &corner_next);
        (topo.vertex_component, topo.component_count) = topo.label_components(vertex_count, face_offsets, face_vertices);
        topo
    }

    /// Follows boundary edges (edges with exactly one incident corner) head to tail.
    fn trace_boundary_loops(&self, face_vertices: &[u32], corner_next: &[u32]) -> Vec<Vec<u32>> {
        let boundary: Vec<u32> = (0..self.edges.len() as u32).filter(|&e| self.edge_corners(e as usize).len() == 1).collect();
        if boundary.is_empty() {
            return Vec::new();
        }
        // Directed boundary half-edges (tail -> head) following the face orientation.
        let halfedges: Vec<(u32, u32)> = boundary
            .iter()
            .map(|&e| {
                let c = self.edge_corners(e as usize)[0] as usize;
                (face_vertices[c], corner_next[c])
            })
            .collect();
        let mut tails: Vec<u32> = halfedges.iter().map(|h| h.0).collect();
        let mut order: Vec<u32> = (0..halfedges.len() as u32).collect();
        order.sort_unstable_by_key(|&i| tails[i as usize]);
        tails.sort_unstable();
        let mut used = vec![false; halfedges.len()];
        let mut loops = Vec::new();
        for start in 0..halfedges.len() {
            if used[start] {
                continue;
            }
            let mut cycle = Vec::new();
            let mut h = start;
            loop {
                used[h] = true;
                let (tail, head) = halfedges[h];
                cycle.push(tail);
                // Next unused half-edge leaving `head`.
                let first = tails.partition_point(|&t| t < head);
                let next = order[first..].iter().take_while(|&&i| halfedges[i as usize].0 == head).map(|&i| i as usize).find(|&i| !used[i]);
                match next {
                    Some(n) => h = n,
                    None => {
                        // A chain that does not close (faces of opposite
                        // orientation meet here) still lists its last vertex.
                        if head != cycle[0] {
                            cycle.push(head);
                        }
                        break;
                    }
                }
            }
            loops.push(cycle);
        }
        loops
    }

    /// Union-find over the faces' vertices; isolated vertices are their own component.
    fn label_components(&self, vertex_count: usize, face_offsets: &[u32], face_vertices: &[u32]) -> (Vec<u32>, usize) {
        let mut parent: Vec<u32> = (0..vertex_count as u32).collect();
        fn find(parent: &mut [u32], mut x: u32) -> u32 {
            while parent[x as usize] != x {
                let grand = parent[parent[x as usize] as usize];
                parent[x as usize] = grand;
                x = grand;
            }
            x
        }
        for w in face_offsets.windows(2) {
            let face = &face_vertices[w[0] as usize..w[1] as usize];
            for &v in &face[1..] {
                let (r0, r) = (find(&mut parent, face[0]), find(&mut parent, v));
                if r != r0 {
                    parent[r.max(r0) as usize] = r.min(r0);
                }
            }
        }
        let mut label = vec![u32::MAX; vertex_count];
        let mut count = 0u32;
        let mut component = vec![0u32; vertex_count];
        for (v, slot) in component.iter_mut().enumerate() {
            let r = find(&mut parent, v as u32) as usize;
            if label[r] == u32::MAX {
                label[r] = count;
                count += 1;
            }
            *slot = label[r];
        }
        (component, count as usize)
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// Edges as `[lo, hi]` vertex pairs, `lo < hi`.
    pub fn edges(&self) -> &[[u32; 2]] {
        &self.edges
    }

    /// Global edge owned by corner `c`.
    pub fn corner_edge(&self, c: usize) -> usize {
        self.corner_edge[c] as usize
    }

    /// Global edge of every corner.
    pub fn corner_edges(&self) -> &[u32] {
        &self.corner_edge
    }

    /// +1 when corner `c`'s local edge agrees with the global orientation, −1 otherwise.
    pub fn corner_sign(&self, c: usize) -> f64 {
        self.corner_sign[c] as f64
    }

    /// Face of corner `c`.
    pub fn corner_face(&self, c: usize) -> usize {
        self.corner_face[c] as usize
    }

    /// Corners whose local edge is edge `e` (one on the boundary, two inside a manifold).
    pub fn edge_corners(&self, e: usize) -> &[u32] {
        &self.edge_corners[self.edge_corner_offsets[e] as usize..self.edge_corner_offsets[e + 1] as usize]
    }

    /// Corners at vertex `v` (one per incident face).
    pub fn vertex_corners(&self, v: usize) -> &[u32] {
        &self.vertex_corners[self.vertex_corner_offsets[v] as usize..self.vertex_corner_offsets[v + 1] as usize]
    }

    /// Faces incident to vertex `v`.
    pub fn vertex_faces(&self, v: usize) -> impl ExactSizeIterator<Item = usize> + '_ {
        self.vertex_corners(v).iter().map(move |&c| self.corner_face[c as usize] as usize)
    }

    /// True if edge `e` has exactly one incident face.
    pub fn is_boundary_edge(&self, e: usize) -> bool {
        self.edge_corners(e).len() == 1
    }

    /// Boundary loops as vertex cycles, each following the face orientation.
    /// Where faces of opposite orientation meet, a traced chain ends without
    /// closing (it then lists both its end vertices); every vertex of a
    /// boundary edge is in some loop.
    pub fn boundary_loops(&self) -> &[Vec<u32>] {
        &self.boundary_loops
    }

    /// A flag per vertex: true on a boundary edge.
    pub fn boundary_vertices(&self, vertex_count: usize) -> Vec<bool> {
        let mut flag = vec![false; vertex_count];
        for cycle in &self.boundary_loops {
            for &v in cycle {
                flag[v as usize] = true;
            }
        }
        flag
    }

    /// Connected component of each vertex (isolated vertices form their own).
    pub fn vertex_components(&self) -> &[u32] {
        &self.vertex_component
    }

    /// Number of connected components (counting isolated vertices).
    pub fn component_count(&self) -> usize {
        self.component_count
    }
}
