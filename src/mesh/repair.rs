//! Explicit, opt-in repairs of messy meshes (the steps a user would take in
//! a mesh editor): merging coincident vertices, dropping degenerate faces and
//! unreferenced vertices, and orienting faces consistently. Nothing here runs
//! unless asked for; the operators themselves accept every valid mesh.

use super::PolyMesh;
use crate::error::{Error, Result};
use crate::local::FaceFrame;
use nalgebra::Vector3;
use std::collections::HashMap;

/// What [`PolyMesh::cleaned`] does. The default runs every step, merging
/// exact duplicates only.
#[derive(Debug, Clone, PartialEq)]
pub struct CleanOptions {
    /// Merge vertices closer than this distance (0 merges exact duplicates).
    /// Faces that lose a vertex to a merge are kept when at least three
    /// distinct vertices remain and none repeats; otherwise they are removed.
    pub merge_vertices: Option<f64>,
    /// Remove faces that are degenerate by the rule of §4.4.
    pub remove_degenerate: bool,
    /// Remove vertices that belong to no face.
    pub remove_isolated: bool,
    /// Reverse faces so that neighbours across manifold edges agree, per
    /// component; a closed component is then turned to enclose positive
    /// volume (outward normals), an open one keeps the orientation of most
    /// of its faces.
    pub orient: bool,
}

impl Default for CleanOptions {
    fn default() -> Self {
        Self { merge_vertices: Some(0.0), remove_degenerate: true, remove_isolated: true, orient: true }
    }
}

/// A cleaned mesh and the maps from it back to the input.
#[derive(Debug, Clone)]
pub struct Cleaned {
    /// The new mesh.
    pub mesh: PolyMesh,
    /// Per input vertex: its index in the new mesh, `u32::MAX` if removed.
    pub vertex_map: Vec<u32>,
    /// Per new face: the input face it comes from.
    pub face_map: Vec<u32>,
    /// Input vertices merged into another one.
    pub merged_vertices: usize,
    /// Input faces removed (collapsed by merging, or degenerate).
    pub removed_faces: usize,
    /// Input vertices removed because no face uses them.
    pub removed_vertices: usize,
    /// Faces whose vertex order was reversed.
    pub flipped_faces: usize,
}

impl PolyMesh {
    /// A repaired copy of this mesh (see [`CleanOptions`]) and the index maps.
    /// Fails only when nothing would remain (every face removed). A mesh of
    /// extreme coordinates is cleaned at a safe scale ([`PolyMesh::at_safe_scale`],
    /// the merge distance divided alike) and its positions multiplied back
    /// exactly: areas, distances and orientations stay in double range.
    pub fn cleaned(&self, options: &CleanOptions) -> Result<Cleaned> {
        if let Some(tolerance) = options.merge_vertices.filter(|t| !(*t >= 0.0 && t.is_finite())) {
            return Err(Error::InvalidArgument(format!("the merge tolerance must be a finite distance ≥ 0, got {tolerance}")));
        }
        let (mesh, factor) = self.at_safe_scale()?;
        if factor == 1.0 {
            return self.cleaned_at_own_scale(options);
        }
        let options = CleanOptions { merge_vertices: options.merge_vertices.map(|d| d / factor), ..options.clone() };
        let mut cleaned = mesh.cleaned_at_own_scale(&options)?;
        let positions = cleaned.mesh.positions().iter().map(|p| p * factor).collect();
        cleaned.mesh.set_positions(positions)?;
        Ok(cleaned)
    }

    /// [`PolyMesh::cleaned`] on this mesh's own coordinates (a valid merge tolerance).
    fn cleaned_at_own_scale(&self, options: &CleanOptions) -> Result<Cleaned> {
        let nv = self.vertex_count();
        let mut representative: Vec<u32> = (0..nv as u32).collect();
        let mut merged_vertices = 0;
        if let Some(tolerance) = options.merge_vertices {
            representative = merge_representatives(self.positions(), tolerance);
            merged_vertices = representative.iter().enumerate().filter(|(v, &r)| r as usize != *v).count();
        }
        // Faces after merging: consecutive repeats collapse; faces left with
        // fewer than three vertices, or touching themselves, are removed.
        let mut faces: Vec<Vec<u32>> = Vec::with_capacity(self.face_count());
        let mut face_map = Vec::with_capacity(self.face_count());
        let mut x = Vec::new();
        for f in 0..self.face_count() {
            let mut face: Vec<u32> = Vec::with_capacity(self.face_degree(f));
            for &v in self.face(f) {
                let r = representative[v as usize];
                if face.last() != Some(&r) {
                    face.push(r);
                }
            }
            while face.len() > 1 && face.first() == face.last() {
                face.pop();
            }
            let mut sorted = face.clone();
            sorted.sort_unstable();
            sorted.dedup();
            if face.len() < 3 || sorted.len() != face.len() {
                continue;
            }
            if options.remove_degenerate {
                x.clear();
                x.extend(face.iter().map(|&v| self.positions()[v as usize]));
                if FaceFrame::new(&x).degenerate {
                    continue;
                }
            }
            faces.push(face);
            face_map.push(f as u32);
        }
        if faces.is_empty() {
            return Err(Error::UnsupportedMesh("cleaning would remove every face".into()));
        }
        let removed_faces = self.face_count() - faces.len();
        let flipped_faces = if options.orient { orient(self.positions(), &mut faces)? } else { 0 };
        // Vertex numbering: merged vertices take their representative's new
        // index; unreferenced ones are dropped when asked.
        let mut used = vec![false; nv];
        faces.iter().flatten().for_each(|&v| used[v as usize] = true);
        let mut new_index = vec![u32::MAX; nv];
        let mut positions = Vec::new();
        for v in 0..nv {
            if representative[v] as usize == v && (used[v] || !options.remove_isolated) {
                new_index[v] = positions.len() as u32;
                positions.push(self.positions()[v]);
            }
        }
        let vertex_map: Vec<u32> = (0..nv).map(|v| new_index[representative[v] as usize]).collect();
        let removed_vertices = (0..nv).filter(|&v| representative[v] as usize == v && new_index[v] == u32::MAX).count();
        let sizes: Vec<u32> = faces.iter().map(|f| f.len() as u32).collect();
        let ids: Vec<u32> = faces.iter().flatten().map(|&v| new_index[v as usize]).collect();
        let mesh = PolyMesh::from_flat_vectors(positions, &sizes, ids)?;
        Ok(Cleaned { mesh, vertex_map, face_map, merged_vertices, removed_faces, removed_vertices, flipped_faces })
    }
}

/// Per vertex, the smallest index among the vertices within `tolerance` of
/// it (transitively: chains of close vertices merge into one).
fn merge_representatives(positions: &[Vector3<f64>], tolerance: f64) -> Vec<u32> {
    let mut parent: Vec<u32> = (0..positions.len() as u32).collect();
    fn root(parent: &mut [u32], mut a: u32) -> u32 {
        while parent[a as usize] != a {
            parent[a as usize] = parent[parent[a as usize] as usize];
            a = parent[a as usize];
        }
        a
    }
    // Cells of side `tolerance` (exact coordinates when it is 0): close
    // vertices are in the same or a neighbouring cell.
    let cell = |p: &Vector3<f64>| -> [i64; 3] {
        if tolerance > 0.0 {
            [(p.x / tolerance).floor() as i64, (p.y / tolerance).floor() as i64, (p.z / tolerance).floor() as i64]
        } else {
            [p.x.to_bits() as i64, p.y.to_bits() as i64, p.z.to_bits() as i64]
        }
    };
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    for (v, p) in positions.iter().enumerate() {
        grid.entry(cell(p)).or_default().push(v as u32);
    }
    let reach: i64 = if tolerance > 0.0 { 1 } else { 0 };
    for (v, p) in positions.iter().enumerate() {
        let c = cell(p);
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                for dz in -reach..=reach {
                    let Some(bucket) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else { continue };
                    for &w in bucket {
                        if (w as usize) < v && (positions[w as usize] - p).norm() <= tolerance {
                            let (a, b) = (root(&mut parent, v as u32), root(&mut parent, w));
                            if a != b {
                                parent[a.max(b) as usize] = a.min(b);
                            }
                        }
                    }
                }
            }
        }
    }
    (0..positions.len() as u32).map(|v| root(&mut parent, v)).collect()
}

/// Orients `faces` consistently per component (see [`CleanOptions::orient`]);
/// returns how many were reversed.
fn orient(positions: &[Vector3<f64>], faces: &mut [Vec<u32>]) -> Result<usize> {
    // Manifold edges (exactly two faces): (face, traversed low → high).
    let mut edges: HashMap<(u32, u32), Vec<(u32, bool)>> = HashMap::new();
    for (f, face) in faces.iter().enumerate() {
        for i in 0..face.len() {
            let (a, b) = (face[i], face[(i + 1) % face.len()]);
            edges.entry((a.min(b), a.max(b))).or_default().push((f as u32, a < b));
        }
    }
    let mut neighbours: Vec<Vec<(u32, bool)>> = vec![Vec::new(); faces.len()];
    for sharing in edges.values().filter(|s| s.len() == 2) {
        let ((f, df), (g, dg)) = (sharing[0], sharing[1]);
        // Same direction along the edge: one of the two must turn.
        neighbours[f as usize].push((g, df == dg));
        neighbours[g as usize].push((f, df == dg));
    }
    let mut flip: Vec<Option<bool>> = vec![None; faces.len()];
    let mut flipped = 0;
    for start in 0..faces.len() {
        if flip[start].is_some() {
            continue;
        }
        flip[start] = Some(false);
        let mut component = vec![start as u32];
        let mut queue = std::collections::VecDeque::from([start as u32]);
        while let Some(f) = queue.pop_front() {
            let flip_f = flip[f as usize].unwrap_or(false);
            for &(g, disagree) in &neighbours[f as usize] {
                if flip[g as usize].is_none() {
                    flip[g as usize] = Some(flip_f ^ disagree);
                    component.push(g);
                    queue.push_back(g);
                }
            }
        }
        let turned = component.iter().filter(|&&f| flip[f as usize] == Some(true)).count();
        let closed = component.iter().all(|&f| {
            let face = &faces[f as usize];
            (0..face.len()).all(|i| {
                let (a, b) = (face[i], face[(i + 1) % face.len()]);
                edges.get(&(a.min(b), a.max(b))).is_some_and(|s| s.len() == 2)
            })
        });
        let reverse_all = if closed {
            // Signed volume after the flips: negative means inward normals.
            let volume: f64 = component
                .iter()
                .map(|&f| {
                    let face = &faces[f as usize];
                    let sign = if flip[f as usize] == Some(true) { -1.0 } else { 1.0 };
                    let p0 = positions[face[0] as usize];
                    (1..face.len() - 1).map(|i| p0.dot(&positions[face[i] as usize].cross(&positions[face[i + 1] as usize]))).sum::<f64>()
                        * sign
                })
                .sum();
            volume < 0.0
        } else {
            2 * turned > component.len()
        };
        for &f in &component {
            let turn = flip[f as usize] == Some(true);
            if turn != reverse_all {
                faces[f as usize].reverse();
                flipped += 1;
            }
        }
    }
    Ok(flipped)
}
