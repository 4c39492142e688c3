//! Zero level sets of per-vertex scalars, traced on the polygons themselves.
//!
//! A polygon whose vertex values change sign is crossed by the level set an
//! even number of times along its edges; the crossings, in order around the
//! polygon, are joined in pairs (first–second, third–fourth, …). Values that
//! are exactly zero count as positive, so every crossing is counted once. A
//! face with a value that is not finite (undefined there) has no segment.
//! [`level_sets`] traces every multiple of a spacing at once (isolines).

use crate::mesh::PolyMesh;
use crate::{Error, Result};
use nalgebra::Vector3;

/// Segments of {φ = 0} on the faces where `keep(face)` holds.
pub fn zero_level_set(mesh: &PolyMesh, values: &[f64], keep: impl Fn(usize) -> bool) -> Vec<[Vector3<f64>; 2]> {
    let mut segments = Vec::new();
    let mut crossings = Vec::new();
    for (f, face) in mesh.faces().enumerate() {
        if keep(f) {
            face_level(mesh, face, values, 0.0, &mut crossings, &mut segments);
        }
    }
    segments
}

/// Segments of {φ = k · spacing} for every integer k, traced per polygon
/// (isolines of a distance, say), at most `max_segments` in all. Refuses a
/// `values` of the wrong length and a spacing that is not positive and finite.
pub fn level_sets(mesh: &PolyMesh, values: &[f64], spacing: f64, max_segments: usize) -> Result<Vec<[Vector3<f64>; 2]>> {
    if values.len() != mesh.vertex_count() {
        return Err(Error::InvalidArgument(format!("expected one value per vertex ({}), got {}", mesh.vertex_count(), values.len())));
    }
    if !(spacing.is_finite() && spacing > 0.0) {
        return Err(Error::InvalidArgument(format!("the isoline spacing must be positive and finite, got {spacing}")));
    }
    let mut segments = Vec::new();
    let mut crossings = Vec::new();
    for face in mesh.faces() {
        let (lo, hi) = face.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
            let x = values[v as usize];
            (lo.min(x), hi.max(x))
        });
        if !(lo.is_finite() && hi.is_finite()) {
            continue;
        }
        let mut k = (lo / spacing).ceil();
        while k * spacing <= hi && segments.len() < max_segments {
            face_level(mesh, face, values, k * spacing, &mut crossings, &mut segments);
            k += 1.0;
        }
    }
    Ok(segments)
}

/// The segments of {φ = level} in one polygon, appended to `segments`.
fn face_level(
    mesh: &PolyMesh,
    face: &[u32],
    values: &[f64],
    level: f64,
    crossings: &mut Vec<Vector3<f64>>,
    segments: &mut Vec<[Vector3<f64>; 2]>,
) {
    let positions = mesh.positions();
    let value = |v: u32| values[v as usize] - level;
    let negative = |v: u32| value(v) < 0.0;
    if face.iter().all(|&v| negative(v)) || !face.iter().any(|&v| negative(v)) || face.iter().any(|&v| !values[v as usize].is_finite()) {
        return;
    }
    crossings.clear();
    for i in 0..face.len() {
        let (a, b) = (face[i], face[(i + 1) % face.len()]);
        if negative(a) != negative(b) {
            let (fa, fb) = (value(a), value(b));
            let t = fa / (fa - fb);
            crossings.push(positions[a as usize] + (positions[b as usize] - positions[a as usize]) * t);
        }
    }
    segments.extend(crossings.chunks_exact(2).map(|c| [c[0], c[1]]));
}
