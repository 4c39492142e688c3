//! Suggestive contours and silhouettes (§7.2, Fig. 11).

mod common;

use nalgebra::Vector3;
use polyddg::apps::contours::{contours, ContourExtractor};
use polyddg::apps::level_set::{level_sets, zero_level_set};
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

#[test]
fn isolines_along_rows_of_edges_are_traced_once() {
    // φ = 10 y on a 10 × 10 grid of the unit square: every interior level
    // k = 1 … 9 runs along a row of edges, where each vertex is exactly at the
    // level. It is traced once, by the faces below it (the values at the level
    // count as positive there, so the faces above have no crossing), as ten
    // segments of length 0.1 covering [0, 1].
    let grid = generate::grid_quads(10, 10);
    let phi: Vec<f64> = grid.positions().iter().map(|p| (10.0 * p.y).round()).collect();
    let segments = level_sets(&grid, &phi, 1.0, usize::MAX).unwrap();
    for k in 1..10 {
        let y = k as f64 / 10.0;
        let on_level: Vec<_> = segments.iter().filter(|s| (s[0].y - y).abs() < 1e-12 && (s[1].y - y).abs() < 1e-12).collect();
        assert_eq!(on_level.len(), 10, "level {k}: {} segments", on_level.len());
        let length: f64 = on_level.iter().map(|s| (s[1] - s[0]).norm()).sum();
        assert!((length - 1.0).abs() < 1e-12, "level {k}: length {length}");
    }
}

/// The view vector x − o projected on the smooth torus' tangent plane at `p`,
/// and |x − o|.
fn torus_projected_view(major: f64, minor: f64, camera: &Vector3<f64>, p: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let normal = common::nearest_torus_point(major, minor, p).normal;
    let view = p - camera;
    (view - normal * normal.dot(&view), view.norm())
}

/// Radial curvature of the smooth torus (R, r) at the torus point nearest
/// `p`, seen from `camera`: κ_r = κ_v cos²φ + κ_u sin²φ with the meridian
/// curvature κ_v and the parallel one κ_u, φ the angle from the meridian to
/// the projected view vector.
fn torus_radial_curvature(major: f64, minor: f64, camera: &Vector3<f64>, p: &Vector3<f64>) -> f64 {
    let torus = common::nearest_torus_point(major, minor, p);
    let (tangent, _) = torus_projected_view(major, minor, camera, &torus.point);
    let (c, s) = (tangent.dot(&torus.meridian), tangent.dot(&torus.parallel));
    (c * c * torus.meridian_curvature + s * s * torus.parallel_curvature) / (c * c + s * s)
}

#[test]
fn suggestive_contours_of_a_torus_lie_where_its_smooth_radial_curvature_vanishes_and_grows_away_from_the_camera() {
    // DeCarlo et al. 2003: the zero set of the radial curvature κ_r, kept
    // where its derivative along the projected view vector w is positive.
    // Both are checked against the smooth torus, whose principal curvatures
    // and directions are known in closed form.
    let (major, minor) = (1.0, 0.4);
    let torus = generate::torus(major, minor, 192, 96, generate::TorusTiling::Quads);
    let camera = Vector3::new(0.0, -4.0, 1.2);
    let kept = contours(&torus, &camera, 0.0).unwrap();
    let points: Vec<&Vector3<f64>> = kept.suggestive.iter().flatten().collect();
    // Where the view meets the surface nearly head-on, the projected view
    // direction, and with it κ_r, turns fast across a face: the zero set is
    // compared where the view is oblique (|w| > |x − o| / 4).
    let worst = points
        .iter()
        .filter(|p| {
            let (w, distance) = torus_projected_view(major, minor, &camera, p);
            w.norm() > 0.25 * distance
        })
        .map(|p| torus_radial_curvature(major, minor, &camera, p).abs())
        .fold(0.0, f64::max);
    // The derivative along w, by central differences on the smooth torus.
    let grows = points
        .iter()
        .filter(|p| {
            let step = torus_projected_view(major, minor, &camera, p).0.normalize() * 1e-4;
            torus_radial_curvature(major, minor, &camera, &(**p + step)) > torus_radial_curvature(major, minor, &camera, &(**p - step))
        })
        .count();
    let share = grows as f64 / points.len() as f64;
    eprintln!(
        "torus 192×96: {} suggestive segments, worst |κ_r| of the smooth torus on them where the view is oblique {worst:.2e} (κ_v = {:.1}), derivative positive at {:.1}% of their points",
        kept.suggestive.len(),
        1.0 / minor,
        100.0 * share
    );
    assert!(kept.suggestive.len() > 40);
    assert!(worst < 0.03, "a suggestive contour where the smooth radial curvature is {worst}");
    assert!(share > 0.99, "the radial curvature grows along the view at only {:.1}% of the contour's points", 100.0 * share);
}
