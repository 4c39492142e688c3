//! The paper's numerical experiments (§7.1, Figs. 2, 3, 4, 8 and 10) as
//! functions that return their measurements. The acceptance tests assert on
//! them, and the accuracy report (`npm run report`) prints and plots them, so
//! both read the same numbers.
//!
//! Convergence is measured as in the paper: errors against resolution = 1 /
//! mean edge length over a family of refinements, and the rate is the
//! least-squares slope of log error against log resolution.

use crate::apps::curvature::mean_curvature;
use crate::apps::parameterization::{mean_conformal_distortion, spectral_conformal, SpectralOptions};
use crate::apps::poisson::solve_poisson;
use crate::generate::{self, TorusTiling};
use crate::shape::face_curvatures;
use crate::solve::PcgOptions;
use crate::vector::{covariant_derivative, face_tensor_to_world, Connection};
use crate::{dec, sparse, PolyMesh, Result};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::PI;

/// The refinements and smallest rates of the acceptance tests, which the
/// accuracy report and `paperExperiment` use too, so that all three measure
/// the same meshes against the same bounds.
pub mod standard {
    use crate::generate::TorusTiling;

    /// Fig. 3 (top): cells per side of the unit-square grids.
    pub const GRADIENT_LEVELS: [usize; 5] = [8, 16, 32, 64, 128];
    /// Fig. 3 (top): smallest rates for triangles, quads, hexagons and concave zigzags.
    pub const GRADIENT_RATES: [f64; 4] = [0.95, 1.85, 1.85, 1.1];
    /// Fig. 3 (bottom): cube-sphere cells per edge.
    pub const COVARIANT_QUADS: [usize; 4] = [4, 8, 16, 32];
    /// Fig. 3 (bottom): subdivision levels of the hexagon and triangle spheres.
    pub const COVARIANT_LEVELS: [usize; 4] = [1, 2, 3, 4];
    /// Fig. 3 (bottom): smallest rates for quad, hexagon and triangle spheres.
    pub const COVARIANT_RATES: [f64; 3] = [1.65, 1.75, 0.95];
    /// Fig. 4: cube-sphere cells per edge.
    pub const POISSON_QUADS: [usize; 5] = [4, 8, 16, 32, 48];
    /// Fig. 4: hexagon/pentagon sphere levels.
    pub const POISSON_HEXAGONS: [usize; 5] = [1, 2, 3, 4, 5];
    /// Fig. 4: smallest rate of both sphere families.
    pub const POISSON_RATE: f64 = 1.85;
    /// Fig. 8: torus refinements k (12k × 6k cells).
    pub const SHAPE_REFINEMENTS: [usize; 4] = [1, 2, 4, 8];
    /// Fig. 8: the tilings and the smallest rate of their mean and Gaussian curvature.
    pub const SHAPE_RATES: [(TorusTiling, f64); 4] =
        [(TorusTiling::Triangles, 0.9), (TorusTiling::Hexagons, 1.8), (TorusTiling::Quads, 1.8), (TorusTiling::ShearedQuads, 1.8)];
    /// Fig. 2: the coarse hexagonal tori (cells around and across).
    pub const HEXAGONAL_TORI: [(usize, usize); 2] = [(24, 12), (36, 18)];
}

/// Errors of one mesh family over its refinements.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The family, e.g. "quads".
    pub family: String,
    /// 1 / mean edge length of each refinement.
    pub resolution: Vec<f64>,
    /// The error at each refinement.
    pub error: Vec<f64>,
    /// Faces of each refinement.
    pub faces: Vec<usize>,
}

impl Series {
    /// Measures `error` on each mesh of a family.
    pub fn measure(family: &str, meshes: &[PolyMesh], error: impl Fn(&PolyMesh) -> Result<f64>) -> Result<Self> {
        Ok(Self {
            family: family.to_string(),
            resolution: meshes.iter().map(|m| 1.0 / m.mean_edge_length()).collect(),
            error: meshes.iter().map(error).collect::<Result<_>>()?,
            faces: meshes.iter().map(PolyMesh::face_count).collect(),
        })
    }

    /// The convergence rate: the least-squares slope of −log error against log resolution.
    pub fn slope(&self) -> f64 {
        log_log_slope(&self.resolution, &self.error)
    }
}

/// Least-squares slope of −log `error` against log `resolution` (a rate of
/// convergence: 2 means the error falls as resolution⁻²).
pub fn log_log_slope(resolution: &[f64], error: &[f64]) -> f64 {
    let xs: Vec<f64> = resolution.iter().map(|r| r.ln()).collect();
    let ys: Vec<f64> = error.iter().map(|e| e.ln()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let cov: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let var: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    -cov / var
}

/// Area-weighted L2 error of the face gradient G_f (Eq. 7) of
/// sin(4πx)cos(4πy), against the exact gradient at the face centres.
pub fn gradient_error(mesh: &PolyMesh) -> f64 {
    let phi: Vec<f64> = mesh.positions().iter().map(|p| (4.0 * PI * p.x).sin() * (4.0 * PI * p.y).cos()).collect();
    let grad = sparse::mul_vec(&dec::gradient(mesh), &phi);
    let frames = dec::face_frames(mesh);
    let mut sum = 0.0;
    for (f, fr) in frames.iter().enumerate() {
        let c = fr.center;
        let exact = Vector3::new(
            4.0 * PI * (4.0 * PI * c.x).cos() * (4.0 * PI * c.y).cos(),
            -4.0 * PI * (4.0 * PI * c.x).sin() * (4.0 * PI * c.y).sin(),
            0.0,
        );
        sum += fr.area * (Vector3::new(grad[3 * f], grad[3 * f + 1], grad[3 * f + 2]) - exact).norm_squared();
    }
    sum.sqrt()
}

/// A mesh family: the refinement with n cells per side.
type MeshOfLevel = fn(usize) -> PolyMesh;

/// Fig. 3 (top): the gradient on unit-square grids of triangles, quads,
/// hexagons and concave zigzag octagons with `levels` cells per side.
pub fn fig3_gradient(levels: &[usize]) -> Vec<Series> {
    let families: [(&str, MeshOfLevel); 4] = [
        ("triangles", |n| generate::grid_triangles(n, n)),
        ("quads", |n| generate::grid_quads(n, n)),
        ("hexagons", generate::grid_hexagons),
        ("concave zigzag", |n| generate::grid_zigzag(n, n, 0.25)),
    ];
    families
        .iter()
        .map(|(name, make)| {
            let meshes: Vec<PolyMesh> = levels.iter().map(|&n| make(n)).collect();
            Series::measure(name, &meshes, |m| Ok(gradient_error(m))).expect("the gradient error cannot fail")
        })
        .collect()
}

/// L2 error of the Poisson solve L u = a ⊙ Y on the unit sphere against the
/// exact Y/20, Y = (x²−y²)(7z²−1) (a degree-4 spherical harmonic), both with
/// zero mean.
pub fn poisson_error(mesh: &PolyMesh, lambda: f64) -> Result<f64> {
    let y: Vec<f64> = mesh.positions().iter().map(|p| (p.x * p.x - p.y * p.y) * (7.0 * p.z * p.z - 1.0)).collect();
    let areas = dec::vertex_areas(mesh);
    let rhs: Vec<f64> = y.iter().zip(&areas).map(|(y, a)| y * a).collect();
    let options = PcgOptions { tolerance: 1e-12, ..PcgOptions::default() };
    let u = solve_poisson(mesh, &rhs, &[], lambda, &options)?.x;
    let total: f64 = areas.iter().sum();
    let mean = u.iter().zip(&y).zip(&areas).map(|((u, y), a)| (u - y / 20.0) * a).sum::<f64>() / total;
    Ok(u.iter().zip(&y).zip(&areas).map(|((u, y), a)| a * (u - y / 20.0 - mean).powi(2)).sum::<f64>().sqrt())
}

/// The sphere families of Fig. 4: cube spheres of `quads` cells per cube
/// edge and hexagon/pentagon spheres of the given subdivision `hexagons` levels.
pub fn sphere_families(quads: &[usize], hexagons: &[usize]) -> Vec<(&'static str, Vec<PolyMesh>)> {
    vec![
        ("quad sphere", quads.iter().map(|&n| generate::cube_sphere(n)).collect()),
        ("hexagon/pentagon sphere", hexagons.iter().map(|&k| generate::hexagon_sphere(k)).collect()),
    ]
}

/// Fig. 4: Poisson on the unit sphere with stabilization λ.
pub fn fig4_poisson(families: &[(&str, Vec<PolyMesh>)], lambda: f64) -> Result<Vec<Series>> {
    families.iter().map(|(name, meshes)| Series::measure(name, meshes, |m| poisson_error(m, lambda))).collect()
}

/// u = √(1−z²)[−y, x, 0] on the unit sphere (a rotation field scaled to vanish at the poles).
fn sphere_field(p: &Vector3<f64>) -> Vector3<f64> {
    (1.0 - p.z * p.z).sqrt() * Vector3::new(-p.y, p.x, 0.0)
}

/// The exact covariant derivative of [`sphere_field`] as a world tensor
/// (row = direction): P ∇u P with the extrinsic part removed.
fn sphere_field_derivative(p: &Vector3<f64>) -> Matrix3<f64> {
    let n = p.normalize();
    let s = (1.0 - p.z * p.z).sqrt();
    let w = Vector3::new(-p.y, p.x, 0.0);
    // Euclidean Jacobian J_ij = ∂_i u_j of the extension u(x) = √(1−z²) (−y, x, 0).
    let mut j = Matrix3::zeros();
    j[(0, 1)] = s;
    j[(1, 0)] = -s;
    let dz = if s > 1e-12 { -p.z / s } else { 0.0 };
    for k in 0..3 {
        j[(2, k)] = dz * w[k];
    }
    let projection = Matrix3::identity() - n * n.transpose();
    projection * j * projection
}

/// Area-weighted L2 error of the covariant derivative (Eq. 17) of the
/// sphere field √(1−z²)[−y, x, 0] at the face centres.
pub fn covariant_derivative_error(mesh: &PolyMesh) -> Result<f64> {
    let c = Connection::levi_civita(mesh)?;
    let field: Vec<Vector3<f64>> = mesh.positions().iter().map(sphere_field).collect();
    let u = c.to_vertex_coordinates(&field);
    let grad = covariant_derivative(mesh, &c, &u)?;
    let mut sum = 0.0;
    for (f, g) in grad.iter().enumerate() {
        let center = c.faces[f].center.normalize();
        sum += c.faces[f].area * (face_tensor_to_world(&c, f, g) - sphere_field_derivative(&center)).norm_squared();
    }
    Ok(sum.sqrt())
}

/// Fig. 3 (bottom): the covariant derivative on quad, hexagon/pentagon and
/// triangle spheres (`quads` cube-sphere sizes, `levels` subdivision levels).
pub fn fig3_covariant_derivative(quads: &[usize], levels: &[usize]) -> Result<Vec<Series>> {
    let families: Vec<(&str, Vec<PolyMesh>)> = vec![
        ("quad sphere", quads.iter().map(|&n| generate::cube_sphere(n)).collect()),
        ("hex sphere", levels.iter().map(|&k| generate::hexagon_sphere(k)).collect()),
        ("triangle sphere", levels.iter().map(|&k| generate::icosphere(k)).collect()),
    ];
    families.iter().map(|(name, meshes)| Series::measure(name, meshes, covariant_derivative_error)).collect()
}

/// Exact mean and Gaussian curvature of the torus of radii (1, 0.4) at the
/// point of the torus nearest `p`.
fn torus_curvatures(p: &Vector3<f64>) -> (f64, f64) {
    let (major, minor) = (1.0, 0.4);
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    let cos_v = ((rho - major) / minor).clamp(-1.0, 1.0);
    let (k1, k2) = (1.0 / minor, cos_v / (major + minor * cos_v));
    ((k1 + k2) / 2.0, k1 * k2)
}

/// Fig. 8 for one tiling: area-weighted L2 errors of the face mean and
/// Gaussian curvature of the shape operator (Eq. 23) on tori of radii
/// (1, 0.4) with 12k × 6k cells for each k of `refinements`.
pub fn fig8_shape_operator(tiling: TorusTiling, refinements: &[usize]) -> Result<(Series, Series)> {
    let meshes: Vec<PolyMesh> = refinements.iter().map(|&k| generate::torus(1.0, 0.4, 12 * k, 6 * k, tiling)).collect();
    let errors = |which: fn(f64, f64, &crate::shape::Curvatures) -> f64| {
        move |m: &PolyMesh| -> Result<f64> {
            let c = Connection::levi_civita(m)?;
            let mut sum = 0.0;
            for (f, k) in face_curvatures(m, &c).iter().enumerate() {
                let (h, g) = torus_curvatures(&c.faces[f].center);
                sum += c.faces[f].area * which(h, g, k).powi(2);
            }
            Ok(sum.sqrt())
        }
    };
    let name = match tiling {
        TorusTiling::Triangles => "triangles",
        TorusTiling::Quads => "quads",
        TorusTiling::ShearedQuads => "sheared quads",
        TorusTiling::Hexagons => "hexagons",
    };
    let mean = Series::measure(&format!("{name}, mean"), &meshes, errors(|h, _, k| k.mean - h))?;
    let gaussian = Series::measure(&format!("{name}, Gaussian"), &meshes, errors(|_, g, k| k.gaussian - g))?;
    Ok((mean, gaussian))
}

/// H = (R + 2r cos v) / (2r (R + r cos v)) on the torus of radii (R, r).
fn torus_mean_curvature(p: &Vector3<f64>, major: f64, minor: f64) -> f64 {
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    let cos_v = (rho - major) / minor;
    (major + 2.0 * minor * cos_v) / (2.0 * minor * (major + minor * cos_v))
}

/// L∞ error of the vertex mean curvature (§7.1) on a torus of radii (1, 0.4).
pub fn torus_mean_curvature_error(mesh: &PolyMesh) -> Result<f64> {
    let h = mean_curvature(mesh, 1.0)?;
    Ok(mesh.positions().iter().zip(&h).map(|(p, h)| (h - torus_mean_curvature(p, 1.0, 0.4)).abs()).fold(0.0, f64::max))
}

/// One row of Fig. 2: a hexagonal torus and its fan triangulation.
#[derive(Debug, Clone, PartialEq)]
pub struct TriangulationComparison {
    /// Hexagons of the torus.
    pub faces: usize,
    /// L∞ error of the vertex mean curvature on the polygons.
    pub polygons: f64,
    /// The same on the fan triangulation of the same polygons.
    pub fan_triangles: f64,
}

/// Fig. 2: vertex mean curvature on hexagonal tori of `nu` × `nv` cells,
/// polygons against their fan triangulation.
pub fn fig2_mean_curvature(sizes: &[(usize, usize)]) -> Result<Vec<TriangulationComparison>> {
    sizes
        .iter()
        .map(|&(nu, nv)| {
            let hexagons = generate::torus(1.0, 0.4, nu, nv, TorusTiling::Hexagons);
            let fan = generate::fan_triangulate(&hexagons);
            Ok(TriangulationComparison {
                faces: hexagons.face_count(),
                polygons: torus_mean_curvature_error(&hexagons)?,
                fan_triangles: torus_mean_curvature_error(&fan)?,
            })
        })
        .collect()
}

/// Area-weighted RMS error of the vertex mean curvature on the unit sphere
/// (exact: 1). Pointwise H_v with the paper's vertex area Σ a_f / n_f is not
/// consistent at irregular vertices, so the RMS, which converges, is measured.
pub fn sphere_mean_curvature_error(mesh: &PolyMesh) -> Result<f64> {
    let h = mean_curvature(mesh, 1.0)?;
    let a = dec::vertex_areas(mesh);
    Ok((h.iter().zip(&a).map(|(h, a)| a * (h - 1.0).powi(2)).sum::<f64>() / a.iter().sum::<f64>()).sqrt())
}

/// Fig. 10: the area-weighted mean quasi-conformal distortion σ₁/σ₂ of the
/// spectral conformal map of a disk, on its polygons and on their fan
/// triangulation (both measured on the polygons).
pub fn fig10_conformal_distortion(disk: &PolyMesh) -> Result<(f64, f64)> {
    let polygons = spectral_conformal(disk, &SpectralOptions::default())?;
    let triangles = spectral_conformal(&generate::fan_triangulate(disk), &SpectralOptions::default())?;
    Ok((mean_conformal_distortion(disk, &polygons.uv)?, mean_conformal_distortion(disk, &triangles.uv)?))
}

/// The area-weighted mean σ₁/σ₂ of the spectral conformal map of a disk at
/// each stabilization λ (the stabilization measures no area, so larger λ
/// pulls the map off conformal on non-planar faces).
pub fn conformal_distortion_by_lambda(disk: &PolyMesh, lambdas: &[f64]) -> Result<Vec<f64>> {
    lambdas
        .iter()
        .map(|&lambda| {
            let map = spectral_conformal(disk, &SpectralOptions { lambda, ..SpectralOptions::default() })?;
            mean_conformal_distortion(disk, &map.uv)
        })
        .collect()
}
