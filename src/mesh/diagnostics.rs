//! A report of what keeps a mesh from being a clean, consistently oriented
//! 2-manifold, plus the statistics a viewer shows.

use super::PolyMesh;
use crate::local;
use std::fmt;

/// How many elements have one problem, and the first few of them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ElementIssue {
    /// Number of affected elements.
    pub count: usize,
    /// Up to [`ElementIssue::MAX_EXAMPLES`] of their indices, smallest first.
    pub examples: Vec<usize>,
}

impl ElementIssue {
    /// How many example indices are kept.
    pub const MAX_EXAMPLES: usize = 8;

    fn add(&mut self, index: usize) {
        self.count += 1;
        if self.examples.len() < Self::MAX_EXAMPLES {
            self.examples.push(index);
        }
    }

    fn describe(&self, what: &str) -> Option<String> {
        (self.count > 0).then(|| {
            let list: Vec<String> = self.examples.iter().map(|i| i.to_string()).collect();
            let more = if self.count > self.examples.len() { ", …" } else { "" };
            format!("{} {what} (e.g. {}{more})", self.count, list.join(", "))
        })
    }
}

/// Mesh statistics and problems, from [`PolyMesh::diagnostics`].
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostics {
    /// Number of vertices.
    pub vertex_count: usize,
    /// Number of faces.
    pub face_count: usize,
    /// Number of edges.
    pub edge_count: usize,
    /// `(degree, number of faces)` pairs, by increasing degree.
    pub face_degrees: Vec<(usize, usize)>,
    /// Edges with exactly one face.
    pub boundary_edges: usize,
    /// Number of boundary loops.
    pub boundary_loops: usize,
    /// Connected components (isolated vertices count as components).
    pub components: usize,
    /// V − E + F.
    pub euler_characteristic: i64,
    /// Edges shared by more than two faces.
    pub non_manifold_edges: ElementIssue,
    /// Edges whose two faces traverse them in the same direction.
    pub inconsistently_oriented_edges: ElementIssue,
    /// Vertices in no face.
    pub isolated_vertices: ElementIssue,
    /// Vertices whose faces form more than one fan.
    pub non_manifold_vertices: ElementIssue,
    /// Faces with (near-)zero area, treated by the rule of §4.4.
    pub degenerate_faces: ElementIssue,
    /// Vertices whose normal is a fallback ([`crate::dec::NormalSource`]):
    /// their faces' vector areas cancel, or all their faces are degenerate.
    pub vertices_without_normal: ElementIssue,
    /// Vertices all of whose faces are degenerate: quantities divided by the
    /// vertex area (mean curvature, the adjoint operators) are `NaN` there.
    pub vertices_without_area: ElementIssue,
    /// Number of face-connected components (isolated vertices not counted);
    /// the applications solve each by itself.
    pub face_components: usize,
    /// Faces whose largest height |h_f| exceeds 10⁻³ of their mean edge length.
    pub non_planar_faces: ElementIssue,
    /// Largest |h_f| over all faces, relative to the face's mean edge length.
    pub max_non_planarity: f64,
}

impl Diagnostics {
    pub(crate) fn of(mesh: &PolyMesh) -> Self {
        let topo = mesh.topology();
        let mut histogram = std::collections::BTreeMap::new();
        let mut degenerate_faces = ElementIssue::default();
        let mut non_planar_faces = ElementIssue::default();
        let mut max_non_planarity = 0.0f64;
        let mut x = Vec::new();
        for f in 0..mesh.face_count() {
            *histogram.entry(mesh.face_degree(f)).or_insert(0usize) += 1;
            mesh.face_positions_into(f, &mut x);
            let frame = local::FaceFrame::new(&x);
            if frame.degenerate {
                degenerate_faces.add(f);
                continue;
            }
            let height = x.iter().map(|p| (p - frame.center).dot(&frame.normal).abs()).fold(0.0, f64::max);
            let relative = height / frame.mean_edge_length;
            max_non_planarity = max_non_planarity.max(relative);
            if relative > 1e-3 {
                non_planar_faces.add(f);
            }
        }
        let mut non_manifold_edges = ElementIssue::default();
        let mut inconsistently_oriented_edges = ElementIssue::default();
        let mut boundary_edges = 0;
        for e in 0..topo.edge_count() {
            let corners = topo.edge_corners(e);
            match corners.len() {
                1 => boundary_edges += 1,
                2 if topo.corner_sign(corners[0] as usize) == topo.corner_sign(corners[1] as usize) => inconsistently_oriented_edges.add(e),
                2 => {}
                _ => non_manifold_edges.add(e),
            }
        }
        let mut isolated_vertices = ElementIssue::default();
        let mut non_manifold_vertices = ElementIssue::default();
        let offsets = mesh.face_offsets();
        let mut incident: Vec<(u32, usize)> = Vec::new();
        for v in 0..mesh.vertex_count() {
            let corners = topo.vertex_corners(v);
            if corners.is_empty() {
                isolated_vertices.add(v);
                continue;
            }
            // Fans: corners at v are joined when their faces share an edge at v.
            incident.clear();
            for (k, &c) in corners.iter().enumerate() {
                let f = topo.corner_face(c as usize);
                let (s, e) = (offsets[f] as usize, offsets[f + 1] as usize);
                let previous = if c as usize == s { e - 1 } else { c as usize - 1 };
                incident.push((topo.corner_edge(c as usize) as u32, k));
                incident.push((topo.corner_edge(previous) as u32, k));
            }
            incident.sort_unstable();
            let mut parent: Vec<usize> = (0..corners.len()).collect();
            let root = |parent: &mut Vec<usize>, mut a: usize| {
                while parent[a] != a {
                    a = parent[a];
                }
                a
            };
            let mut fans = corners.len();
            for pair in incident.windows(2) {
                if pair[0].0 == pair[1].0 {
                    let (a, b) = (root(&mut parent, pair[0].1), root(&mut parent, pair[1].1));
                    if a != b {
                        parent[a.max(b)] = a.min(b);
                        fans -= 1;
                    }
                }
            }
            if fans > 1 {
                non_manifold_vertices.add(v);
            }
        }
        let (_, sources) = crate::dec::vertex_normals_with_sources(mesh, &crate::dec::face_frames(mesh));
        let mut vertices_without_normal = ElementIssue::default();
        let mut vertices_without_area = ElementIssue::default();
        for (v, source) in sources.iter().enumerate() {
            match source {
                crate::dec::NormalSource::LargestFace => vertices_without_normal.add(v),
                crate::dec::NormalSource::NeighbourPlane => {
                    vertices_without_normal.add(v);
                    vertices_without_area.add(v);
                }
                _ => {}
            }
        }
        Self {
            vertices_without_normal,
            vertices_without_area,
            face_components: topo.component_count() - isolated_vertices.count,
            vertex_count: mesh.vertex_count(),
            face_count: mesh.face_count(),
            edge_count: mesh.edge_count(),
            face_degrees: histogram.into_iter().collect(),
            boundary_edges,
            boundary_loops: topo.boundary_loops().len(),
            components: topo.component_count(),
            euler_characteristic: mesh.vertex_count() as i64 - mesh.edge_count() as i64 + mesh.face_count() as i64,
            non_manifold_edges,
            inconsistently_oriented_edges,
            isolated_vertices,
            non_manifold_vertices,
            degenerate_faces,
            non_planar_faces,
            max_non_planarity,
        }
    }

    /// True for a consistently oriented 2-manifold (with or without boundary)
    /// without isolated vertices.
    pub fn is_manifold(&self) -> bool {
        self.non_manifold_edges.count == 0
            && self.inconsistently_oriented_edges.count == 0
            && self.non_manifold_vertices.count == 0
            && self.isolated_vertices.count == 0
    }

    /// True for a manifold without boundary.
    pub fn is_closed(&self) -> bool {
        self.is_manifold() && self.boundary_edges == 0
    }

    /// True for a topological disk: a connected manifold with one boundary
    /// loop and genus 0, what the parameterizations of §7.2 accept.
    pub fn is_disk(&self) -> bool {
        self.genus() == Some(0) && self.boundary_loops == 1
    }

    /// True for a closed connected manifold of genus 0 (a topological sphere),
    /// which becomes a disk once a hole is cut.
    pub fn is_sphere(&self) -> bool {
        self.genus() == Some(0) && self.boundary_loops == 0
    }

    /// Genus of a connected orientable manifold: (2 − χ − b) / 2.
    pub fn genus(&self) -> Option<i64> {
        (self.is_manifold() && self.components == 1).then(|| (2 - self.euler_characteristic - self.boundary_loops as i64) / 2)
    }

    /// One sentence per problem found (empty for a clean manifold).
    pub fn problems(&self) -> Vec<String> {
        [
            self.non_manifold_edges.describe("edges are shared by more than two faces"),
            self.inconsistently_oriented_edges.describe("edges join faces of inconsistent orientation"),
            self.non_manifold_vertices.describe("vertices join faces that form more than one fan"),
            self.isolated_vertices.describe("vertices belong to no face"),
            self.degenerate_faces.describe("faces have zero area (no gradient there; per-face derivatives are NaN)"),
            self.vertices_without_normal
                .describe("vertices have no normal of their own (their faces' vector areas cancel or vanish; a fallback normal is used)"),
            self.vertices_without_area
                .describe("vertices touch only zero-area faces (mean curvature and other per-area values are NaN there)"),
        ]
        .into_iter()
        .flatten()
        .collect()
    }
}

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} vertices, {} faces, {} edges; ", self.vertex_count, self.face_count, self.edge_count)?;
        write!(
            f,
            "{} components, {} boundary loops, Euler characteristic {}",
            self.components, self.boundary_loops, self.euler_characteristic
        )?;
        for problem in self.problems() {
            write!(f, "; {problem}")?;
        }
        Ok(())
    }
}
