//! Shared helpers of the integration tests: a seeded RNG, random polygons,
//! meshes put side by side, norms, residuals and log-log slopes.
#![allow(dead_code)]

use nalgebra::{DMatrix, Rotation3, Vector3};

/// SplitMix64: small, seeded, reproducible.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    pub fn index(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub fn vector(&mut self, scale: f64) -> Vector3<f64> {
        Vector3::new(self.range(-scale, scale), self.range(-scale, scale), self.range(-scale, scale))
    }
    pub fn rotation(&mut self) -> Rotation3<f64> {
        let axis = self.vector(1.0);
        Rotation3::new(axis.normalize() * self.range(0.0, std::f64::consts::PI))
    }
}

/// A random simple polygon with 3..=12 vertices: star-shaped (radii in
/// [0.25, 1], so usually non-convex), non-planar (heights up to ±0.4),
/// randomly rotated, scaled by 10^[-3, 3] and translated.
pub fn random_polygon(rng: &mut Rng) -> (Vec<Vector3<f64>>, f64) {
    let n = 3 + rng.index(10);
    random_polygon_of(rng, n)
}

/// [`random_polygon`] with `n` vertices.
pub fn random_polygon_of(rng: &mut Rng, n: usize) -> (Vec<Vector3<f64>>, f64) {
    let scale = 10f64.powf(rng.range(-3.0, 3.0));
    let rotation = rng.rotation();
    let offset = rng.vector(3.0 * scale);
    let points = (0..n)
        .map(|k| {
            let angle = std::f64::consts::TAU * (k as f64 + rng.range(-0.3, 0.3)) / n as f64;
            let radius = rng.range(0.25, 1.0);
            let p = Vector3::new(radius * angle.cos(), radius * angle.sin(), rng.range(-0.4, 0.4));
            rotation * p * scale + offset
        })
        .collect();
    (points, scale)
}

/// Largest absolute entry.
pub fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, v| a.max(v.abs()))
}

/// Numerical rank by singular values above `tolerance` × the largest.
pub fn rank(m: &DMatrix<f64>, tolerance: f64) -> usize {
    let sv = m.clone().svd(false, false).singular_values;
    let max = sv.iter().fold(0.0f64, |a, &b| a.max(b));
    sv.iter().filter(|&&s| s > tolerance * max).count()
}

pub fn shared_mesh_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes")
}

/// ‖A x − b‖ / ‖b‖.
pub fn relative_residual(a: &polyddg::Csr, x: &[f64], b: &[f64]) -> f64 {
    let ax = polyddg::sparse::mul_vec(a, x);
    let r: f64 = ax.iter().zip(b).map(|(p, q)| (p - q).powi(2)).sum::<f64>().sqrt();
    r / b.iter().map(|v| v * v).sum::<f64>().sqrt()
}

/// The smooth torus of radii (R, r) at the torus point nearest some point:
/// the unit normal, the meridian and parallel directions (its principal
/// directions) and their curvatures 1/r and cos v / (R + r cos v).
pub struct TorusPoint {
    pub point: Vector3<f64>,
    pub normal: Vector3<f64>,
    pub meridian: Vector3<f64>,
    pub parallel: Vector3<f64>,
    pub meridian_curvature: f64,
    pub parallel_curvature: f64,
}

/// [`TorusPoint`] nearest `p` on the torus of radii (`major`, `minor`) about the z axis.
pub fn nearest_torus_point(major: f64, minor: f64, p: &Vector3<f64>) -> TorusPoint {
    let u = p.y.atan2(p.x);
    let v = p.z.atan2((p.x * p.x + p.y * p.y).sqrt() - major);
    let normal = Vector3::new(v.cos() * u.cos(), v.cos() * u.sin(), v.sin());
    let parallel = Vector3::new(-u.sin(), u.cos(), 0.0);
    TorusPoint {
        point: polyddg::generate::torus_point(major, minor, u, v),
        normal,
        meridian: normal.cross(&parallel),
        parallel,
        meridian_curvature: 1.0 / minor,
        parallel_curvature: v.cos() / (major + minor * v.cos()),
    }
}

/// The faces of `mesh` as vertex-id lists, as [`polyddg::PolyMesh::new`] takes them.
pub fn faces_of(mesh: &polyddg::PolyMesh) -> Vec<Vec<usize>> {
    mesh.faces().map(|f| f.iter().map(|&v| v as usize).collect()).collect()
}

/// `mesh` with `extra` appended, moved by `offset`: `extra`'s vertex v is
/// vertex `mesh.vertex_count() + v` of the result.
pub fn union(mesh: &polyddg::PolyMesh, extra: &polyddg::PolyMesh, offset: Vector3<f64>) -> polyddg::PolyMesh {
    let mut positions = mesh.positions().to_vec();
    positions.extend(extra.positions().iter().map(|p| p + offset));
    let mut faces = faces_of(mesh);
    let n = mesh.vertex_count();
    faces.extend(faces_of(extra).into_iter().map(|f| f.into_iter().map(|v| v + n).collect()));
    polyddg::PolyMesh::new(positions, &faces).unwrap()
}
