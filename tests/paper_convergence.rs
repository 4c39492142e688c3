//! The numerical experiments of §7.1, as acceptance tests: convergence
//! rates are least-squares log-log slopes over at least four refinements,
//! with resolution = 1 / mean edge length as in the paper.

mod common;

use common::log_log_slope;
use nalgebra::Vector3;
use polyddg::apps::curvature::mean_curvature;
use polyddg::apps::poisson::solve_poisson;
use polyddg::generate::{self, TorusTiling};
use polyddg::solve::PcgOptions;
use polyddg::{dec, sparse, PolyMesh};
use std::f64::consts::PI;

/// Area-weighted L2 error of the face gradient of sin(4πx)cos(4πy) at c_f.
fn gradient_error(mesh: &PolyMesh) -> f64 {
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

fn rate(name: &str, meshes: &[PolyMesh], error: impl Fn(&PolyMesh) -> f64) -> f64 {
    let resolution: Vec<f64> = meshes.iter().map(|m| 1.0 / m.mean_edge_length()).collect();
    let errors: Vec<f64> = meshes.iter().map(error).collect();
    let slope = log_log_slope(&resolution, &errors);
    eprintln!(
        "{name}: resolution {resolution:.1?} error {:?} slope {slope:.3}",
        errors.iter().map(|e| format!("{e:.3e}")).collect::<Vec<_>>()
    );
    slope
}

#[test]
fn fig3_gradient_converges_linearly_on_every_tessellation() {
    let levels = [8, 16, 32, 64, 128];
    // Measured slopes 1.04, 1.96, 1.97, 1.24: first order on triangles and
    // the concave zigzag, second (superconvergent) on regular quads and hexagons.
    let families: Vec<(&str, Vec<PolyMesh>, f64)> = vec![
        ("triangles", levels.iter().map(|&n| generate::grid_triangles(n, n)).collect(), 0.95),
        ("quads", levels.iter().map(|&n| generate::grid_quads(n, n)).collect(), 1.85),
        ("hexagons", levels.iter().map(|&n| generate::grid_hexagons(n)).collect(), 1.85),
        ("concave zigzag", levels.iter().map(|&n| generate::grid_zigzag(n, n, 0.25)).collect(), 1.1),
    ];
    for (name, meshes, bound) in &families {
        let slope = rate(name, meshes, gradient_error);
        assert!(slope >= *bound, "{name}: gradient convergence slope {slope:.3} < {bound}");
    }
}

/// L2 error of the Poisson solve L u = star0 Y against Y/20, Y = (x²−y²)(7z²−1).
fn poisson_error(mesh: &PolyMesh, lambda: f64) -> f64 {
    let y: Vec<f64> = mesh.positions().iter().map(|p| (p.x * p.x - p.y * p.y) * (7.0 * p.z * p.z - 1.0)).collect();
    let areas = dec::vertex_areas(mesh);
    let rhs: Vec<f64> = y.iter().zip(&areas).map(|(y, a)| y * a).collect();
    let options = PcgOptions { tolerance: 1e-12, ..PcgOptions::default() };
    let u = solve_poisson(mesh, &rhs, &[], lambda, &options).unwrap().x;
    let total: f64 = areas.iter().sum();
    let mean = u.iter().zip(&y).zip(&areas).map(|((u, y), a)| (u - y / 20.0) * a).sum::<f64>() / total;
    u.iter().zip(&y).zip(&areas).map(|((u, y), a)| a * (u - y / 20.0 - mean).powi(2)).sum::<f64>().sqrt()
}

#[test]
fn fig4_poisson_on_the_sphere_converges_quadratically_and_lambda_one_is_best() {
    let families: Vec<(&str, Vec<PolyMesh>)> = vec![
        ("quad sphere", [4, 8, 16, 32, 48].iter().map(|&n| generate::cube_sphere(n)).collect()),
        ("hexagon/pentagon sphere", (1..=5).map(generate::hexagon_sphere).collect()),
    ];
    for (name, meshes) in &families {
        let slope = rate(name, meshes, |m| poisson_error(m, 1.0));
        // Measured 1.96 on both.
        assert!(slope >= 1.85, "{name}: Poisson convergence slope {slope:.3} < 1.85");
        for mesh in &meshes[1..] {
            let errors: Vec<f64> = [0.5, 1.0, 2.0].iter().map(|&l| poisson_error(mesh, l)).collect();
            eprintln!(
                "{name} V={}: λ = 0.5, 1, 2 → {:?}",
                mesh.vertex_count(),
                errors.iter().map(|e| format!("{e:.4e}")).collect::<Vec<_>>()
            );
            assert!(errors[1] < errors[0] && errors[1] < errors[2], "{name}: λ = 1 is not the most accurate: {errors:?}");
        }
    }
}

/// H = (R + 2r cos v) / (2r (R + r cos v)) on the torus of radii (R, r).
fn torus_mean_curvature(p: &Vector3<f64>, major: f64, minor: f64) -> f64 {
    let rho = (p.x * p.x + p.y * p.y).sqrt();
    let cos_v = (rho - major) / minor;
    (major + 2.0 * minor * cos_v) / (2.0 * minor * (major + minor * cos_v))
}

fn max_curvature_error(mesh: &PolyMesh) -> f64 {
    let h = mean_curvature(mesh, 1.0).unwrap();
    mesh.positions().iter().zip(&h).map(|(p, h)| (h - torus_mean_curvature(p, 1.0, 0.4)).abs()).fold(0.0, f64::max)
}

#[test]
fn fig2_triangulating_a_hexagonal_torus_hurts_mean_curvature() {
    for (nu, nv) in [(24, 12), (36, 18)] {
        let hexagons = generate::torus(1.0, 0.4, nu, nv, TorusTiling::Hexagons);
        let fan = generate::fan_triangulate(&hexagons);
        let (polygon_error, fan_error) = (max_curvature_error(&hexagons), max_curvature_error(&fan));
        eprintln!(
            "hexagonal torus {} faces: L∞ error {polygon_error:.3} (polygons) vs {fan_error:.3} (fan triangles)",
            hexagons.face_count()
        );
        // Measured ratios 0.039 and 0.022; polygon errors 0.145 and 0.092.
        assert!(polygon_error <= 0.08 * fan_error, "polygon L∞ {polygon_error} not ≤ 0.08 of fan L∞ {fan_error}");
        assert!(polygon_error < 0.2, "polygon L∞ {polygon_error}");
    }
}

#[test]
fn mean_curvature_of_the_unit_sphere_converges_to_one() {
    // Pointwise H_v with the barycentric vertex area a_v = Σ a_f/n_f (the
    // paper's convention) is not consistent at irregular vertices (the 8
    // valence-3 corners of the cube sphere stay near 2, as cotan with
    // barycentric areas does on triangle meshes), so we measure the
    // area-weighted RMS error, which converges.
    // Measured slopes 1.05 and 0.57, finest errors 0.0149 and 0.0155.
    for (name, meshes, bound) in
        [("quad sphere", [6, 12, 24, 48].map(generate::cube_sphere), 0.95), ("hex sphere", [1, 2, 3, 4].map(generate::hexagon_sphere), 0.5)]
    {
        let rms = |m: &PolyMesh| {
            let h = mean_curvature(m, 1.0).unwrap();
            let a = dec::vertex_areas(m);
            (h.iter().zip(&a).map(|(h, a)| a * (h - 1.0).powi(2)).sum::<f64>() / a.iter().sum::<f64>()).sqrt()
        };
        let slope = rate(name, &meshes, rms);
        assert!(slope > bound, "{name}: mean curvature RMS error converges too slowly (slope {slope})");
        assert!(rms(&meshes[3]) < 0.02, "{name}: mean curvature RMS error {} too large", rms(&meshes[3]));
    }
}
