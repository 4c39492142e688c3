//! Triangles for *display only* (GPU rasterization); no operator ever uses them.
//!
//! Each polygon is cut by ear clipping in the plane orthogonal to its vector
//! area (Eq. 6's a_f), so non-convex polygons are covered exactly and the
//! triangles keep the polygon's orientation. The polygon's own edges stay
//! available for wireframes through [`crate::mesh::Topology`] edges.
//!
//! Commentary: ear clipping is O(n²) per face, which is nothing for mesh
//! polygons. A polygon that is degenerate in its plane (zero area, or
//! self-overlapping after projection) falls back to a fan from its first
//! vertex, so every polygon still gets n − 2 triangles.

use super::PolyMesh;
use nalgebra::{Vector2, Vector3};

/// Display triangles: vertex ids (3 per triangle) and the face of each triangle.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct DisplayTriangles {
    /// Vertex ids, 3 per triangle, counter-clockwise like their face.
    pub indices: Vec<u32>,
    /// The polygon each triangle belongs to.
    pub faces: Vec<u32>,
}

fn cross(o: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>) -> f64 {
    (a - o).perp(&(b - o))
}

fn inside_triangle(p: Vector2<f64>, a: Vector2<f64>, b: Vector2<f64>, c: Vector2<f64>) -> bool {
    cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0
}

/// Ear clipping of a counter-clockwise simple polygon; `None` when no ear is
/// found (degenerate or self-intersecting input).
fn ear_clip(points: &[Vector2<f64>]) -> Option<Vec<[usize; 3]>> {
    let mut remaining: Vec<usize> = (0..points.len()).collect();
    let mut out = Vec::with_capacity(points.len().saturating_sub(2));
    while remaining.len() > 3 {
        let m = remaining.len();
        let ear = (0..m).find(|&i| {
            let (a, b, c) = (remaining[(i + m - 1) % m], remaining[i], remaining[(i + 1) % m]);
            cross(points[a], points[b], points[c]) > 0.0
                && remaining.iter().all(|&k| k == a || k == b || k == c || !inside_triangle(points[k], points[a], points[b], points[c]))
        })?;
        out.push([remaining[(ear + m - 1) % m], remaining[ear], remaining[(ear + 1) % m]]);
        remaining.remove(ear);
    }
    out.push([remaining[0], remaining[1], remaining[2]]);
    Some(out)
}

/// Triangulates every face for display (see the module notes).
pub fn display_triangles(mesh: &PolyMesh) -> DisplayTriangles {
    let mut result = DisplayTriangles::default();
    let positions = mesh.positions();
    for (f, face) in mesh.faces().enumerate() {
        let n = face.len();
        let corners: Vec<Vector3<f64>> = face.iter().map(|&v| positions[v as usize]).collect();
        let normal: Vector3<f64> = (0..n).map(|i| corners[i].cross(&corners[(i + 1) % n])).sum::<Vector3<f64>>();
        let triangles = if n == 3 {
            Some(vec![[0, 1, 2]])
        } else if normal.norm() > 0.0 {
            let normal = normal.normalize();
            let helper = if normal.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
            let u = normal.cross(&helper).normalize();
            let w = normal.cross(&u);
            let points: Vec<Vector2<f64>> = corners.iter().map(|p| Vector2::new(p.dot(&u), p.dot(&w))).collect();
            ear_clip(&points)
        } else {
            None
        };
        let triangles = triangles.unwrap_or_else(|| (1..n - 1).map(|i| [0, i, i + 1]).collect());
        for t in triangles {
            result.indices.extend(t.iter().map(|&i| face[i]));
            result.faces.push(f as u32);
        }
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_convex_polygons_are_covered_by_ears_inside_them() {
        // An L-shaped hexagon: a fan from vertex 0 would leave the polygon.
        let positions = vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(2.0, 0.0, 0.0),
            Vector3::new(2.0, 1.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
            Vector3::new(1.0, 2.0, 0.0),
            Vector3::new(0.0, 2.0, 0.0),
        ];
        let mesh = PolyMesh::new(positions.clone(), &[vec![1, 2, 3, 4, 5, 0]]).unwrap();
        let t = display_triangles(&mesh);
        assert_eq!(t.faces, vec![0; 4]);
        let mut area = 0.0;
        for tri in t.indices.chunks(3) {
            let (a, b, c) = (positions[tri[0] as usize], positions[tri[1] as usize], positions[tri[2] as usize]);
            let signed = (b - a).cross(&(c - a)).z / 2.0;
            assert!(signed > 0.0, "every triangle keeps the face's orientation");
            area += signed;
        }
        assert!((area - 3.0).abs() < 1e-12, "triangles tile the polygon exactly: area {area}");
    }
}
