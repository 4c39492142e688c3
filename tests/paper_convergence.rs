//! The numerical experiments of §7.1, as acceptance tests: convergence
//! rates are least-squares log-log slopes over at least four refinements,
//! with resolution = 1 / mean edge length as in the paper. The experiments
//! themselves live in `polyddg::experiments`, which the accuracy report
//! prints from too.

use polyddg::experiments::{self, standard, Series};
use polyddg::generate;

fn report(series: &Series) -> f64 {
    let slope = series.slope();
    eprintln!(
        "{}: resolution {:.1?} error {:?} slope {slope:.3}",
        series.family,
        series.resolution,
        series.error.iter().map(|e| format!("{e:.3e}")).collect::<Vec<_>>()
    );
    slope
}

#[test]
fn fig3_gradient_converges_linearly_on_every_tessellation() {
    // Measured slopes 1.04, 1.96, 1.97, 1.24: first order on triangles and
    // the concave zigzag, second (superconvergent) on regular quads and hexagons.
    let names = ["triangles", "quads", "hexagons", "concave zigzag"];
    let series = experiments::fig3_gradient(&standard::GRADIENT_LEVELS);
    assert_eq!(series.len(), names.len());
    for ((s, name), bound) in series.iter().zip(names).zip(standard::GRADIENT_RATES) {
        assert_eq!(s.family, name);
        let slope = report(s);
        assert!(slope >= bound, "{name}: gradient convergence slope {slope:.3} < {bound}");
    }
}

#[test]
fn fig4_poisson_on_the_sphere_converges_quadratically_and_lambda_one_is_best() {
    let families = experiments::sphere_families(&standard::POISSON_QUADS, &standard::POISSON_HEXAGONS);
    let by_lambda: Vec<Vec<Series>> = [0.5, 1.0, 2.0].iter().map(|&l| experiments::fig4_poisson(&families, l).unwrap()).collect();
    for (k, one) in by_lambda[1].iter().enumerate() {
        let slope = report(one);
        // Measured 1.96 on both.
        assert!(slope >= standard::POISSON_RATE, "{}: Poisson convergence slope {slope:.3} < {}", one.family, standard::POISSON_RATE);
        for level in 1..one.error.len() {
            let errors = [by_lambda[0][k].error[level], one.error[level], by_lambda[2][k].error[level]];
            eprintln!("{} F={}: λ = 0.5, 1, 2 → {:?}", one.family, one.faces[level], errors.map(|e| format!("{e:.4e}")));
            assert!(errors[1] < errors[0] && errors[1] < errors[2], "{}: λ = 1 is not the most accurate: {errors:?}", one.family);
        }
    }
}

#[test]
fn fig2_triangulating_a_hexagonal_torus_hurts_mean_curvature() {
    // Measured ratios 0.039 and 0.022; polygon errors 0.1453 and 0.0918 (a
    // deterministic computation, so the bounds sit just above them: an
    // exact mean curvature off by 5% of its cos v term moves them to 0.151
    // and 0.097).
    let bounds = [0.148, 0.094];
    let rows = experiments::fig2_mean_curvature(&standard::HEXAGONAL_TORI).unwrap();
    assert_eq!(rows.len(), bounds.len());
    for (row, bound) in rows.iter().zip(bounds) {
        eprintln!(
            "hexagonal torus {} faces: L∞ error {:.4} (polygons) vs {:.3} (fan triangles)",
            row.faces, row.polygons, row.fan_triangles
        );
        assert!(row.polygons <= 0.08 * row.fan_triangles, "polygon L∞ {} not ≤ 0.08 of fan L∞ {}", row.polygons, row.fan_triangles);
        assert!(row.polygons < bound, "polygon L∞ {}", row.polygons);
    }
}

#[test]
fn mean_curvature_of_the_unit_sphere_converges_to_one() {
    // The area-weighted RMS error (pointwise H_v is not consistent at the
    // cube sphere's valence-3 corners with the barycentric vertex area).
    // Measured slopes 1.05 and 0.57, finest errors 0.0149 and 0.0155.
    for (name, meshes, bound) in [
        ("quad sphere", [6, 12, 24, 48].map(generate::cube_sphere).to_vec(), 0.95),
        ("hex sphere", [1, 2, 3, 4].map(generate::hexagon_sphere).to_vec(), 0.5),
    ] {
        let series = Series::measure(name, &meshes, experiments::sphere_mean_curvature_error).unwrap();
        let slope = report(&series);
        assert!(slope > bound, "{name}: mean curvature RMS error converges too slowly (slope {slope})");
        assert!(series.error[3] < 0.02, "{name}: mean curvature RMS error {} too large", series.error[3]);
    }
}
