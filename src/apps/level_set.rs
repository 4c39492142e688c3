//! Zero level sets of per-vertex scalars, traced on the polygons themselves.
//!
//! A polygon whose vertex values change sign is crossed by the level set an
//! even number of times along its edges; the crossings, in order around the
//! polygon, are joined in pairs (first–second, third–fourth, …). Values that
//! are exactly zero count as positive, so every crossing is counted once. A
//! face with a value that is not finite (undefined there) has no segment.

use crate::mesh::PolyMesh;
use nalgebra::Vector3;

/// Segments of {φ = 0} on the faces where `keep(face)` holds.
pub fn zero_level_set(mesh: &PolyMesh, values: &[f64], keep: impl Fn(usize) -> bool) -> Vec<[Vector3<f64>; 2]> {
    let positions = mesh.positions();
    let mut segments = Vec::new();
    let mut crossings: Vec<Vector3<f64>> = Vec::new();
    for (f, face) in mesh.faces().enumerate() {
        let negative = |v: u32| values[v as usize] < 0.0;
        if face.iter().all(|&v| negative(v))
            || !face.iter().any(|&v| negative(v))
            || face.iter().any(|&v| !values[v as usize].is_finite())
            || !keep(f)
        {
            continue;
        }
        crossings.clear();
        for i in 0..face.len() {
            let (a, b) = (face[i], face[(i + 1) % face.len()]);
            if negative(a) != negative(b) {
                let (fa, fb) = (values[a as usize], values[b as usize]);
                let t = fa / (fa - fb);
                crossings.push(positions[a as usize] + (positions[b as usize] - positions[a as usize]) * t);
            }
        }
        segments.extend(crossings.chunks_exact(2).map(|c| [c[0], c[1]]));
    }
    segments
}
