//! Suggestive contours and silhouettes (§7.2, Fig. 11).

use nalgebra::Vector3;
use polyddg::apps::contours::{contours, ContourExtractor};
use polyddg::apps::level_set::zero_level_set;
use polyddg::generate;

#[test]
fn a_sphere_seen_from_outside_has_no_suggestive_contours_and_a_circular_silhouette() {
    for (name, sphere) in [("cube sphere", generate::cube_sphere(24)), ("hexagon sphere", generate::hexagon_sphere(4))] {
        let h = sphere.mean_edge_length();
        for camera in [Vector3::new(0.0, 0.0, 3.0), Vector3::new(2.0, -1.5, 1.0), Vector3::new(0.3, 4.0, -0.2)] {
            let c = contours(&sphere, &camera, 0.0).unwrap();
            assert!(c.suggestive.is_empty(), "{name}: {} suggestive segments on a sphere", c.suggestive.len());
            assert!(c.silhouette.len() > 20, "{name}: the silhouette is traced");
            // The tangent cone from the camera touches the unit sphere on the
            // circle x · ô = 1/d, of radius √(1 − 1/d²) about the view axis.
            let d = camera.norm();
            let axis = camera / d;
            let radius = (1.0 - 1.0 / (d * d)).sqrt();
            let worst = c
                .silhouette
                .iter()
                .flatten()
                .map(|p| {
                    let along = p.dot(&axis);
                    let off = (p - axis * along).norm();
                    (along - 1.0 / d).abs().max((off - radius).abs())
                })
                .fold(0.0, f64::max);
            eprintln!(
                "{name}, camera at distance {d:.2}: {} silhouette segments, worst distance to the circle {worst:.2e} (h = {h:.3})",
                c.silhouette.len()
            );
            assert!(worst < 0.2 * h, "{name}: silhouette off the circle by {worst}");
        }
    }
}

#[test]
fn a_torus_has_suggestive_contours_on_its_inner_side_and_the_threshold_trims_them() {
    let torus = generate::torus(1.0, 0.4, 96, 48, generate::TorusTiling::Quads);
    let camera = Vector3::new(0.0, -4.0, 1.2);
    let extractor = ContourExtractor::new(&torus).unwrap();
    let all = extractor.extract(&torus, &camera, -f64::MAX).unwrap();
    let kept = extractor.extract(&torus, &camera, 0.0).unwrap();
    let strict = extractor.extract(&torus, &camera, 1e3).unwrap();
    eprintln!(
        "torus: {} zero-curvature segments, {} with positive derivative, {} above 1e3",
        all.suggestive.len(),
        kept.suggestive.len(),
        strict.suggestive.len()
    );
    assert!(kept.suggestive.len() > 10 && kept.suggestive.len() < all.suggestive.len());
    assert!(strict.suggestive.len() < kept.suggestive.len());
    // Radial curvature vanishes only where the surface is hyperbolic (inner half).
    for p in all.suggestive.iter().flatten() {
        let rho = (p.x * p.x + p.y * p.y).sqrt();
        assert!(rho < 1.0 + 0.05, "a zero of radial curvature on the outer, convex side at ρ = {rho}");
    }
    assert!(extractor.extract(&generate::cube_sphere(3), &camera, 0.0).is_err(), "another mesh is refused");
}

#[test]
fn level_sets_are_traced_per_polygon() {
    // The plane z = 0 cut by φ = x − 0.5 on a quad grid: one segment per crossed quad.
    let grid = generate::grid_quads(10, 10);
    let phi: Vec<f64> = grid.positions().iter().map(|p| p.x - 0.55).collect();
    let segments = zero_level_set(&grid, &phi, |_| true);
    assert_eq!(segments.len(), 10);
    for s in &segments {
        for p in s {
            assert!((p.x - 0.55).abs() < 1e-12);
        }
    }
}
