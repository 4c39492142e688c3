//! Polygon meshes: [`PolyMesh`] (positions and faces, validated), its
//! [`Topology`], the OBJ reader and writer, and [`Diagnostics`].
//!
//! Faces are stored flat, CSR-like: `face_offsets[f]..face_offsets[f + 1]`
//! indexes `face_vertices`. A *corner* is one entry of `face_vertices`; corner
//! `c = face_offsets[f] + i` of face `f` owns the local edge `(v_i, v_{i+1})`.

mod components;
mod diagnostics;
mod display;
mod obj;
mod repair;
mod topology;

pub use components::{Component, Components, VertexData};
pub use diagnostics::{Diagnostics, ElementIssue};
pub use display::{display_triangles, DisplayTriangles};
pub use obj::{read_obj, write_obj};
pub use repair::{CleanOptions, Cleaned};
pub(crate) use topology::bucket;
pub use topology::Topology;

use crate::assembly::BlockPattern;
use crate::error::MeshError;
use nalgebra::Vector3;
use std::sync::OnceLock;

/// A polygon mesh: vertex positions, polygonal faces of any degree (listed
/// counter-clockwise seen from outside) and the topology derived from them.
///
/// Construction validates the data (indices in range, at least three distinct
/// vertices per face, finite coordinates) and builds the [`Topology`] once.
/// Polygon soups that are not manifold still load; see [`PolyMesh::diagnostics`].
#[derive(Debug, Clone)]
pub struct PolyMesh {
    positions: Vec<Vector3<f64>>,
    face_offsets: Vec<u32>,
    face_vertices: Vec<u32>,
    topology: Topology,
    vertex_pattern: OnceLock<BlockPattern>,
    edge_pattern: OnceLock<BlockPattern>,
}

/// Meshes whose largest coordinate is outside this range are solved on a
/// rescaled copy (at a largest coordinate of 1) by the smoothest field, the
/// geodesic distance, harmonic interpolation and the parameterizations:
/// areas (length²) and the products of areas in the solvers leave double
/// range near 1e±150, and the squares in the norms of vector areas and
/// gradients near 1e±77. (The coordinates, not the edge lengths, set the
/// scale: those underflow first.)
pub const SAFE_COORDINATES: std::ops::RangeInclusive<f64> = 1e-60..=1e60;

/// The power of two nearest `x` (positive and finite), by its binary
/// exponent: 2^round(log2 x), at most 2^1023.
fn power_of_two_near(x: f64) -> f64 {
    let exponent = (x.log2().round() as i32).min(f64::MAX_EXP - 1);
    // 2^e as the product of two representable halves: e may reach ±1074.
    2f64.powi(exponent / 2) * 2f64.powi(exponent - exponent / 2)
}

impl PolyMesh {
    /// Builds a mesh from positions and a list of faces (vertex ids, 0-based).
    pub fn new(positions: Vec<Vector3<f64>>, faces: &[Vec<usize>]) -> Result<Self, MeshError> {
        let sizes: Vec<u32> = faces.iter().map(|f| f.len() as u32).collect();
        let ids: Vec<u32> = faces.iter().flatten().map(|&v| v.min(u32::MAX as usize) as u32).collect();
        for (f, face) in faces.iter().enumerate() {
            if let Some(&v) = face.iter().find(|&&v| v >= positions.len()) {
                return Err(MeshError::VertexOutOfRange { face: f, vertex: v, count: positions.len() });
            }
        }
        Self::from_parts(positions, &sizes, ids)
    }

    /// Builds a mesh from flat arrays: `positions` (3 per vertex), `face_sizes`
    /// (one per face) and `face_vertices` (Σ face sizes vertex ids, 0-based).
    pub fn from_flat(positions: &[f64], face_sizes: &[u32], face_vertices: &[u32]) -> Result<Self, MeshError> {
        if positions.len() % 3 != 0 {
            return Err(MeshError::PositionsLength(positions.len()));
        }
        let points = positions.chunks_exact(3).map(|p| Vector3::new(p[0], p[1], p[2])).collect();
        Self::from_parts(points, face_sizes, face_vertices.to_vec())
    }

    /// Like [`Self::from_flat`], taking ownership of already-built arrays.
    pub fn from_flat_vectors(positions: Vec<Vector3<f64>>, face_sizes: &[u32], face_vertices: Vec<u32>) -> Result<Self, MeshError> {
        Self::from_parts(positions, face_sizes, face_vertices)
    }

    fn from_parts(positions: Vec<Vector3<f64>>, face_sizes: &[u32], face_vertices: Vec<u32>) -> Result<Self, MeshError> {
        if face_sizes.is_empty() {
            return Err(MeshError::NoFaces);
        }
        if positions.len() >= u32::MAX as usize {
            return Err(MeshError::TooLarge(positions.len()));
        }
        // Summed in u64: on wasm32 a usize sum of hostile sizes could wrap around.
        let expected: u64 = face_sizes.iter().map(|&s| s as u64).sum();
        if expected != face_vertices.len() as u64 {
            return Err(MeshError::FaceVerticesLength { expected: expected.min(usize::MAX as u64) as usize, actual: face_vertices.len() });
        }
        let expected = expected as usize;
        if expected >= u32::MAX as usize {
            return Err(MeshError::TooLarge(expected));
        }
        for (v, p) in positions.iter().enumerate() {
            if let Some(&value) = p.iter().find(|c| !c.is_finite()) {
                return Err(MeshError::NonFiniteCoordinate { vertex: v, value });
            }
        }
        let mut face_offsets = Vec::with_capacity(face_sizes.len() + 1);
        face_offsets.push(0u32);
        let mut start = 0usize;
        for (f, &size) in face_sizes.iter().enumerate() {
            let size = size as usize;
            if size < 3 {
                return Err(MeshError::FaceTooSmall { face: f, size });
            }
            let face = &face_vertices[start..start + size];
            for (i, &v) in face.iter().enumerate() {
                if v as usize >= positions.len() {
                    return Err(MeshError::VertexOutOfRange { face: f, vertex: v as usize, count: positions.len() });
                }
                if face[..i].contains(&v) {
                    return Err(MeshError::RepeatedVertex { face: f, vertex: v as usize });
                }
            }
            start += size;
            face_offsets.push(start as u32);
        }
        let topology = Topology::build(positions.len(), &face_offsets, &face_vertices);
        Ok(Self { positions, face_offsets, face_vertices, topology, vertex_pattern: OnceLock::new(), edge_pattern: OnceLock::new() })
    }

    /// Number of vertices.
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.face_offsets.len() - 1
    }

    /// Number of (undirected) edges.
    pub fn edge_count(&self) -> usize {
        self.topology.edge_count()
    }

    /// Number of face corners, Σ_f n_f.
    pub fn corner_count(&self) -> usize {
        self.face_vertices.len()
    }

    /// Vertex positions x_v.
    pub fn positions(&self) -> &[Vector3<f64>] {
        &self.positions
    }

    /// Replaces the vertex positions, keeping the connectivity.
    pub fn set_positions(&mut self, positions: Vec<Vector3<f64>>) -> Result<(), MeshError> {
        if positions.len() != self.positions.len() {
            return Err(MeshError::PositionsLength(positions.len() * 3));
        }
        for (v, p) in positions.iter().enumerate() {
            if let Some(&value) = p.iter().find(|c| !c.is_finite()) {
                return Err(MeshError::NonFiniteCoordinate { vertex: v, value });
            }
        }
        self.positions = positions;
        Ok(())
    }

    /// This mesh at a safe scale, and the factor its coordinates were divided
    /// by: when its largest coordinate is outside [`SAFE_COORDINATES`], a copy
    /// whose largest coordinate is within a factor 2 of 1, divided by the
    /// power of two nearest that coordinate (so that dividing and scaling
    /// back are exact), and that power; otherwise the mesh itself and 1.
    /// The applications whose results do not depend on the scale (or scale
    /// with it) solve on this mesh; the operators and curvatures, computed
    /// at the mesh's own scale, hold from about 1e-75 to 1e75, and beyond
    /// that a caller computes them here and scales them back (areas by the
    /// factor², gradients and curvatures by its inverse powers).
    pub fn at_safe_scale(&self) -> Result<(std::borrow::Cow<'_, PolyMesh>, f64), MeshError> {
        let largest = self.positions.iter().map(|p| p.amax()).fold(0.0, f64::max);
        if SAFE_COORDINATES.contains(&largest) || !(largest.is_finite() && largest > 0.0) {
            return Ok((std::borrow::Cow::Borrowed(self), 1.0));
        }
        let factor = power_of_two_near(largest);
        let mut scaled = self.clone();
        scaled.set_positions(self.positions.iter().map(|p| p / factor).collect())?;
        Ok((std::borrow::Cow::Owned(scaled), factor))
    }

    /// The vertex ids of face `f`, counter-clockwise.
    pub fn face(&self, f: usize) -> &[u32] {
        &self.face_vertices[self.face_offsets[f] as usize..self.face_offsets[f + 1] as usize]
    }

    /// Degree n_f of face `f`.
    pub fn face_degree(&self, f: usize) -> usize {
        (self.face_offsets[f + 1] - self.face_offsets[f]) as usize
    }

    /// Offsets of the faces into [`Self::face_vertices`] (length F + 1).
    pub fn face_offsets(&self) -> &[u32] {
        &self.face_offsets
    }

    /// All faces' vertex ids, concatenated.
    pub fn face_vertices(&self) -> &[u32] {
        &self.face_vertices
    }

    /// Iterator over the faces as vertex-id slices.
    pub fn faces(&self) -> impl ExactSizeIterator<Item = &[u32]> + '_ {
        self.face_offsets.windows(2).map(move |w| &self.face_vertices[w[0] as usize..w[1] as usize])
    }

    /// Fills `out` with the positions of face `f` (X_f, row i = x_{v_i}).
    pub fn face_positions_into(&self, f: usize, out: &mut Vec<Vector3<f64>>) {
        out.clear();
        out.extend(self.face(f).iter().map(|&v| self.positions[v as usize]));
    }

    /// The positions of face `f` (X_f).
    pub fn face_positions(&self, f: usize) -> Vec<Vector3<f64>> {
        let mut out = Vec::with_capacity(self.face_degree(f));
        self.face_positions_into(f, &mut out);
        out
    }

    /// The mesh topology (edges, incidences, boundary, components).
    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// Largest Σ_f (k n_f)² (entries of all dense face blocks, k unknowns
    /// per corner) the assembled operators accept: about 2.4 GB of
    /// assembly buffers natively (a single 10,000-gon fits), 0.8 GB in wasm,
    /// whose memory ends at 4 GiB.
    pub const MAX_BLOCK_ENTRIES: u64 = if cfg!(target_arch = "wasm32") { 1 << 25 } else { 1 << 27 };

    /// Largest Σ_f n_f³ the operations that work on dense per-face matrices
    /// accept (the covariant projection of vector energies): about a second
    /// of work, one 1,000-gon.
    pub const MAX_DENSE_FACE_WORK: u64 = 1_000_000_000;

    /// Fails when the dense (k n_f) × (k n_f) face blocks of an assembled
    /// operator (k = `unknowns_per_corner`: 1 for the Laplacian, 2 for the
    /// vector Laplacian and Newton Hessians) would not fit in memory, e.g.
    /// one polygon with tens of thousands of vertices. Assembly takes
    /// O(Σ (k n_f)²) time, so this bounds its time too.
    pub fn require_assemblable(&self, operation: &str, unknowns_per_corner: u64) -> crate::Result<()> {
        let k = unknowns_per_corner;
        let total: u64 = self.face_offsets.windows(2).map(|w| (k * (w[1] - w[0]) as u64).pow(2)).sum();
        if total > Self::MAX_BLOCK_ENTRIES {
            let (f, n) = self.largest_face();
            return Err(crate::Error::UnsupportedMesh(format!(
                "{operation} needs {total} dense face-block entries (more than {}); the largest face, {f}, has {n} vertices",
                Self::MAX_BLOCK_ENTRIES
            )));
        }
        Ok(())
    }

    /// Fails when dense per-face matrix products (O(n_f³) each) would take
    /// more than [`PolyMesh::MAX_DENSE_FACE_WORK`] operations.
    pub fn require_dense_faces(&self, operation: &str) -> crate::Result<()> {
        let total: u64 = self.face_offsets.windows(2).map(|w| ((w[1] - w[0]) as u64).pow(3)).sum();
        if total > Self::MAX_DENSE_FACE_WORK {
            let (f, n) = self.largest_face();
            return Err(crate::Error::UnsupportedMesh(format!(
                "{operation} needs Σ n_f³ = {total} operations of dense per-face algebra (more than {}); the largest face, {f}, has {n} vertices",
                Self::MAX_DENSE_FACE_WORK
            )));
        }
        Ok(())
    }

    /// Fails before any assembly when an application's linear systems
    /// (`unknowns_per_corner` unknowns per vertex) would have rows longer
    /// than the solvers accept ([`crate::solve::MAX_ROW_ENTRIES`]): a face
    /// with n_f vertices couples them all, so its rows have at least
    /// k n_f entries. The operators themselves accept any polygon.
    pub fn require_solvable(&self, operation: &str, unknowns_per_corner: usize) -> crate::Result<()> {
        let (f, n) = self.largest_face();
        let limit = crate::solve::MAX_ROW_ENTRIES;
        if unknowns_per_corner * n > limit {
            return Err(crate::Error::UnsupportedMesh(format!(
                "{operation} solves systems whose rows would have at least {} entries: face {f} has {n} vertices, and the solvers accept {limit} entries per row (polygons of up to {} vertices here); split larger faces",
                unknowns_per_corner * n,
                limit / unknowns_per_corner
            )));
        }
        Ok(())
    }

    /// The face with the most vertices and its degree.
    fn largest_face(&self) -> (usize, usize) {
        (0..self.face_count()).map(|f| (f, self.face_degree(f))).max_by_key(|p| p.1).unwrap_or((0, 0))
    }

    /// Pattern of vertex-indexed face blocks (the Laplacian's), built on first use.
    pub(crate) fn vertex_block_pattern(&self) -> &BlockPattern {
        self.vertex_pattern.get_or_init(|| BlockPattern::new(self.vertex_count(), &self.face_offsets, &self.face_vertices))
    }

    /// Pattern of edge-indexed face blocks (star1's), built on first use.
    pub(crate) fn edge_block_pattern(&self) -> &BlockPattern {
        self.edge_pattern.get_or_init(|| BlockPattern::new(self.edge_count(), &self.face_offsets, self.topology.corner_edges()))
    }

    /// Mean length of the edges.
    pub fn mean_edge_length(&self) -> f64 {
        let edges = self.topology.edges();
        let total: f64 = edges.iter().map(|&[a, b]| (self.positions[a as usize] - self.positions[b as usize]).norm()).sum();
        total / edges.len().max(1) as f64
    }

    /// A report of everything that is not a clean oriented 2-manifold. Its
    /// geometric tests (degenerate faces, planarity, normals) are ratios,
    /// taken at a safe scale ([`PolyMesh::at_safe_scale`]) so that they hold
    /// for coordinates of any size.
    pub fn diagnostics(&self) -> Diagnostics {
        match self.at_safe_scale() {
            Ok((safe, _)) => Diagnostics::of(&safe),
            Err(_) => Diagnostics::of(self),
        }
    }

    /// Fails with a message naming the problem if some vertex belongs to no face.
    pub fn require_no_isolated_vertices(&self, operation: &str) -> crate::Result<()> {
        let topo = &self.topology;
        if let Some(v) = (0..self.vertex_count()).find(|&v| topo.vertex_corners(v).is_empty()) {
            let count = (0..self.vertex_count()).filter(|&v| topo.vertex_corners(v).is_empty()).count();
            return Err(crate::Error::UnsupportedMesh(format!(
                "{operation} needs every vertex to belong to a face, but {count} vertices are isolated (first: vertex {v})"
            )));
        }
        Ok(())
    }
}
