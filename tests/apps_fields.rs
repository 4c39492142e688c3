//! Eigen-solver, smoothest n-direction fields, heat geodesics, interpolation.

use nalgebra::Vector3;
use polyddg::apps::direction_field::{smoothest_direction_field, DirectionFieldOptions};
use polyddg::apps::geodesic::{geodesic_distance, GeodesicOptions, GeodesicSolver};
use polyddg::apps::interpolation::{interpolate_scalars, interpolate_vectors};
use polyddg::generate::{self, TorusTiling};
use polyddg::solve::{smallest_eigenpairs, EigenOptions};
use polyddg::{dec, PolyMesh};

#[test]
fn sphere_laplacian_eigenvalues_are_l_times_l_plus_one() {
    let mesh = generate::hexagon_sphere(3);
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    let mass = dec::vertex_areas(&mesh);
    let ones = vec![vec![1.0; mesh.vertex_count()]];
    let eig = smallest_eigenpairs(&l, &mass, 4, &ones, &EigenOptions::default()).unwrap();
    eprintln!("sphere eigenvalues {:?} in {} iterations", eig.values, eig.iterations);
    for k in 0..3 {
        // Measured 6.9e-5.
        assert!((eig.values[k] - 2.0).abs() < 1.5e-4, "σ{k} = {}", eig.values[k]);
    }
    // Measured 5.5e-3.
    assert!((eig.values[3] - 6.0).abs() < 0.011, "σ3 = {}", eig.values[3]);
    for v in &eig.vectors {
        let mean: f64 = v.iter().zip(&mass).map(|(x, m)| x * m).sum();
        assert!(mean.abs() < 1e-9, "the constant vector must be excluded");
    }
}

fn index_sum(mesh: &PolyMesh, degree: u32, constraints: Vec<(usize, Vector3<f64>)>) -> (f64, usize) {
    let field = smoothest_direction_field(mesh, &DirectionFieldOptions { degree, constraints, ..Default::default() }).unwrap();
    (field.singularities.iter().map(|s| s.index).sum(), field.singularities.len())
}

/// A sanity check only: the index sum is χ for any field, so this cannot
/// tell a smooth field from a wrong one (`tests/direction_fields.rs` does).
#[test]
fn poincare_hopf_on_sphere_and_torus() {
    let sphere = generate::cube_sphere(10);
    for degree in [1, 2, 4, 6] {
        let (sum, count) = index_sum(&sphere, degree, vec![]);
        eprintln!("sphere, n = {degree}: {count} singular faces, index sum {sum}");
        assert!((sum - 2.0).abs() < 1e-9, "n = {degree}: index sum {sum}");
    }
    let hex_sphere = generate::hexagon_sphere(2);
    assert!((index_sum(&hex_sphere, 4, vec![]).0 - 2.0).abs() < 1e-9);
    let torus = generate::torus(1.0, 0.4, 24, 12, TorusTiling::Hexagons);
    for degree in [1, 4] {
        let (sum, _) = index_sum(&torus, degree, vec![(0, Vector3::new(0.0, 1.0, 0.0))]);
        assert!(sum.abs() < 1e-9, "torus n = {degree}: index sum {sum}");
    }
    // Indices are multiples of 1/n.
    let field = smoothest_direction_field(&sphere, &DirectionFieldOptions { degree: 4, ..Default::default() }).unwrap();
    assert!(field.singularities.iter().all(|s| (s.index * 4.0 - (s.index * 4.0).round()).abs() < 1e-12));
}

#[test]
fn fields_change_little_under_small_perturbations() {
    let mesh = generate::torus(1.0, 0.4, 24, 12, TorusTiling::Quads);
    let constraints = vec![(0, Vector3::new(0.0, 1.0, 0.0)), (150, Vector3::new(0.0, 0.0, 1.0))];
    let base =
        smoothest_direction_field(&mesh, &DirectionFieldOptions { degree: 4, constraints: constraints.clone(), ..Default::default() })
            .unwrap();
    let other_lambda = smoothest_direction_field(
        &mesh,
        &DirectionFieldOptions { degree: 4, lambda: 1.05, constraints: constraints.clone(), ..Default::default() },
    )
    .unwrap();
    let mut moved = mesh.clone();
    let mut rng = 1u64;
    let jitter: Vec<Vector3<f64>> = mesh
        .positions()
        .iter()
        .map(|p| {
            rng = rng.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            p + Vector3::new(((rng >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 1e-4, 0.0, 0.0)
        })
        .collect();
    moved.set_positions(jitter).unwrap();
    let other_positions =
        smoothest_direction_field(&moved, &DirectionFieldOptions { degree: 4, constraints, ..Default::default() }).unwrap();
    // Mean change of the 4-direction field: angles between the fields' directions modulo 2π/4.
    let normals = dec::vertex_normals(&mesh);
    let change = |a: &polyddg::apps::direction_field::DirectionField, b: &polyddg::apps::direction_field::DirectionField| {
        let total: f64 = a
            .directions
            .iter()
            .zip(&b.directions)
            .zip(&normals)
            .map(|((d, e), n)| {
                let angle = n.dot(&d.cross(e)).atan2(d.dot(e));
                let quarter = std::f64::consts::FRAC_PI_2;
                (angle - quarter * (angle / quarter).round()).abs()
            })
            .sum();
        total / a.directions.len() as f64
    };
    let (dl, dx) = (change(&base, &other_lambda), change(&base, &other_positions));
    eprintln!("mean change of the 4-direction field (radians): λ 1 → 1.05: {dl:.2e}; positions ±5e-5: {dx:.2e}");
    // Measured 1.7e-3 and 3.1e-5.
    assert!(dl < 3.5e-3 && dx < 6.5e-5, "λ: {dl}, positions: {dx}");
}

fn great_circle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.normalize().cross(&b.normalize()).norm().atan2(a.normalize().dot(&b.normalize()))
}

fn geodesic_mean_error(mesh: &PolyMesh) -> f64 {
    let d = geodesic_distance(mesh, &[0], &GeodesicOptions::default()).unwrap();
    assert_eq!(d[0], 0.0);
    let x = mesh.positions();
    d.iter().zip(x).map(|(d, p)| (d - great_circle(&x[0], p)).abs()).sum::<f64>() / d.len() as f64
}

#[test]
fn heat_geodesics_on_spheres_converge() {
    // Finest mean errors measured: 0.0103 (quads), 0.0116 (hexagons).
    for (name, meshes, bound) in [
        ("quad sphere", [8, 16, 32].map(generate::cube_sphere).to_vec(), 0.02),
        ("hex sphere", (2..=4).map(generate::hexagon_sphere).collect(), 0.023),
    ] {
        let errors: Vec<f64> = meshes.iter().map(geodesic_mean_error).collect();
        eprintln!("{name}: faces {:?}, mean errors {errors:?}", meshes.iter().map(|m| m.face_count()).collect::<Vec<_>>());
        assert!(errors.windows(2).all(|w| w[1] < w[0]), "{name}: error must decrease");
        assert!(errors[2] < bound, "{name}: mean error {} at {} faces", errors[2], meshes[2].face_count());
    }
}

#[test]
fn heat_geodesics_with_several_sources() {
    let mesh = generate::cube_sphere(16);
    let sources = [0, 700, 1300];
    let d = geodesic_distance(&mesh, &sources, &GeodesicOptions::default()).unwrap();
    let x = mesh.positions();
    let mut mean = 0.0;
    for (v, p) in x.iter().enumerate() {
        let exact = sources.iter().map(|&s| great_circle(&x[s], p)).fold(f64::MAX, f64::min);
        mean += (d[v] - exact).abs() / x.len() as f64;
    }
    eprintln!("three sources on a 1536-quad sphere: mean error {mean:.4}");
    assert!(sources.iter().all(|&s| d[s] == 0.0));
    // Measured 0.0184.
    assert!(mean < 0.035, "mean error {mean}");
    assert!(geodesic_distance(&mesh, &[], &GeodesicOptions::default()).is_err());
    assert!(geodesic_distance(&mesh, &[99_999], &GeodesicOptions::default()).unwrap_err().to_string().contains("99999"));
}

/// Several queries on one kept solver: each is the great-circle distance from
/// its own source (nothing of the previous query leaks into the next), and the
/// solver refuses another mesh.
#[test]
fn a_kept_geodesic_solver_answers_each_query_for_its_own_source() {
    let mesh = generate::cube_sphere(16);
    let x = mesh.positions();
    let mut solver = GeodesicSolver::new(&mesh, &GeodesicOptions::default()).unwrap();
    // Twelve sources: more than PINNED_POISSON_SOURCES, so the Poisson step refactors L with them held.
    let many: Vec<usize> = (0..12).map(|k| 97 + 127 * k).collect();
    assert!(many.len() > polyddg::apps::geodesic::PINNED_POISSON_SOURCES);
    for (query, sources) in [vec![0], vec![700], vec![0, 1300, 900], many, vec![0]].into_iter().enumerate() {
        let d = solver.distance(&mesh, &sources).unwrap();
        let mut mean = 0.0;
        for (v, p) in x.iter().enumerate() {
            let exact = sources.iter().map(|&s| great_circle(&x[s], p)).fold(f64::MAX, f64::min);
            mean += (d[v] - exact).abs() / x.len() as f64;
        }
        // The same distances as a one-off solve of that query at the kept solver's heat time.
        let time_factor = solver.time_factors()[0].unwrap();
        let fresh = geodesic_distance(&mesh, &sources, &GeodesicOptions { time_factor, adapt_time: false, ..Default::default() }).unwrap();
        let gap = d.iter().zip(&fresh).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        eprintln!("sources {sources:?}: mean error {mean:.4}, kept vs fresh {gap:.1e}");
        assert!(sources.iter().all(|&s| d[s] == 0.0));
        // Measured 0.0152-0.0211; 0.0159 from the twelve sources, 0.0299 there with
        // the held sources' columns left in L.
        let bound = if sources.len() > polyddg::apps::geodesic::PINNED_POISSON_SOURCES { 0.025 } else { 0.04 };
        assert!(mean < bound, "sources {sources:?}: mean error {mean}");
        assert!(gap < 1e-12, "sources {sources:?}: kept and fresh solvers differ by {gap}");
        // The component is factored on the first query.
        assert_eq!(solver.factored_components(), 1, "query {query}");
    }
    let other = generate::cube_sphere(8);
    assert!(solver.distance(&other, &[0]).unwrap_err().to_string().contains("another mesh"));
}

/// The distance scales with the mesh and the harmonic interpolant does not
/// change, at any scale: areas of coordinates near 1e±150 leave double range
/// (and the squares of gradients near 1e±77), so both are computed at unit scale.
#[test]
fn geodesics_and_interpolation_do_not_depend_on_the_scale() {
    let mesh = generate::cube_sphere(6);
    let distance = geodesic_distance(&mesh, &[0], &GeodesicOptions::default()).unwrap();
    let given = [(0, 0.0), (100, 1.0)];
    let u = interpolate_scalars(&mesh, &given, 1.0).unwrap();
    let vectors = [(0, Vector3::new(0.0, 1.0, 0.0)), (100, Vector3::new(1.0, 0.0, 0.0))];
    let w = interpolate_vectors(&mesh, &vectors, 1.0).unwrap();
    let gap = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    for scale in [1e-300, 1e-150, 1e-80, 1e80, 1e150, 1e300] {
        let mut scaled = mesh.clone();
        scaled.set_positions(mesh.positions().iter().map(|p| p * scale).collect()).unwrap();
        let d: Vec<f64> = geodesic_distance(&scaled, &[0], &GeodesicOptions::default())
            .unwrap_or_else(|e| panic!("geodesic at scale {scale:e}: {e}"))
            .iter()
            .map(|d| d / scale)
            .collect();
        let us = interpolate_scalars(&scaled, &given, 1.0).unwrap_or_else(|e| panic!("scalars at scale {scale:e}: {e}"));
        let ws = interpolate_vectors(&scaled, &vectors, 1.0).unwrap_or_else(|e| panic!("vectors at scale {scale:e}: {e}"));
        let vector_gap = ws.iter().zip(&w).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
        eprintln!("scale {scale:e}: geodesic {:.1e}, scalars {:.1e}, vectors {vector_gap:.1e}", gap(&d, &distance), gap(&us, &u));
        // Measured: geodesic 4.0e-15 to 2.2e-14 (distances up to π), scalars 5.4e-15 to 1.5e-14, vectors 9.1e-16 to 1.4e-15.
        assert!(gap(&d, &distance) < 1e-13, "geodesic at scale {scale:e}: off by {:e}", gap(&d, &distance));
        assert!(gap(&us, &u) < 5e-14, "scalars at scale {scale:e}: off by {:e}", gap(&us, &u));
        assert!(vector_gap < 5e-15, "vectors at scale {scale:e}: off by {vector_gap:e}");
    }
}

/// A component too large to factor its Poisson step still factors its heat
/// step, on which the distance far from the sources depends.
#[test]
fn a_large_component_factors_its_heat_step() {
    let mesh = generate::cube_sphere(170);
    assert!(mesh.vertex_count() > polyddg::apps::geodesic::DIRECT_GEODESIC_VERTICES);
    let mut solver = GeodesicSolver::new(&mesh, &GeodesicOptions::default()).unwrap();
    let d = solver.distance(&mesh, &[0]).unwrap();
    let x = mesh.positions();
    let mean = d.iter().zip(x).map(|(d, p)| (d - great_circle(&x[0], p)).abs()).sum::<f64>() / d.len() as f64;
    eprintln!("{} vertices: mean error {mean:.5}", mesh.vertex_count());
    assert_eq!((solver.factored_heat_steps(), solver.factored_components()), (1, 0));
    // Measured 0.0056; with the heat step by CG, 0.0234.
    assert!(mean < 0.011, "mean error {mean}");
}

/// A strip of `long` × 4 unit squares in the plane, whose geodesic distance
/// is the Euclidean one.
fn square_strip(long: usize) -> PolyMesh {
    let mut mesh = generate::grid_quads(long, 4);
    let positions = mesh.positions().iter().map(|p| Vector3::new(p.x * long as f64, p.y * 4.0, 0.0)).collect();
    mesh.set_positions(positions).unwrap();
    mesh
}

/// Mean and largest |d − |x − x₀|| over the strip's vertices, from vertex 0.
fn strip_errors(mesh: &PolyMesh, options: &GeodesicOptions) -> (f64, f64, Option<f64>) {
    let mut solver = GeodesicSolver::new(mesh, options).unwrap();
    let d = solver.distance(mesh, &[0]).unwrap();
    let x = mesh.positions();
    let errors: Vec<f64> = d.iter().zip(x).map(|(d, p)| (d - (p - x[0]).norm()).abs()).collect();
    (errors.iter().sum::<f64>() / errors.len() as f64, errors.iter().cloned().fold(0.0, f64::max), solver.time_factors()[0])
}

/// Four hundred edges from the source the heat is about 10⁻²³⁰ of its peak,
/// and its gradient's squared length is below the smallest normal number:
/// the normalization must not underflow there.
#[test]
fn heat_geodesics_keep_their_direction_where_the_heat_is_tiny() {
    let mesh = square_strip(400);
    let (mean, largest, _) = strip_errors(&mesh, &GeodesicOptions { adapt_time: false, ..Default::default() });
    eprintln!("400 × 4 squares, time factor 0.5: mean error {mean:.3}, largest {largest:.3} (edge lengths; the strip is 400 long)");
    // Measured 0.335 and 0.531; normalizing ∇u without scaling it first gives 17.6 and 118.
    assert!(mean < 0.6 && largest < 0.9, "mean error {mean}, largest {largest}");
}

/// Seven hundred edges from the source the heat at the default time leaves
/// the range of floating point: the adapted time is longer, and the
/// distance is right to the far end.
#[test]
fn heat_geodesics_lengthen_the_time_where_the_heat_would_underflow() {
    let mesh = square_strip(700);
    let (fixed_mean, fixed_largest, _) = strip_errors(&mesh, &GeodesicOptions { adapt_time: false, ..Default::default() });
    let (mean, largest, time_factor) = strip_errors(&mesh, &GeodesicOptions::default());
    eprintln!(
        "700 × 4 squares: at time factor 0.5 mean error {fixed_mean:.3}, largest {fixed_largest:.3}; adapted to {time_factor:?}: {mean:.3}, {largest:.3}"
    );
    // Measured: 13.5 and 136 at 0.5; 0.530 and 0.754 at 2.
    assert_eq!(time_factor, Some(2.0));
    assert!(mean < 1.0 && largest < 1.3, "adapted: mean error {mean}, largest {largest}");
    assert!(fixed_largest > 20.0, "at the default time the far end should have no direction: largest error {fixed_largest}");
}

#[test]
fn interpolation_reproduces_linear_scalars_and_parallel_vectors_on_planes() {
    let mesh = generate::grid_hexagons(8);
    let boundary = mesh.topology().boundary_vertices(mesh.vertex_count());
    let f = |p: &Vector3<f64>| 3.0 * p.x - p.y;
    let given: Vec<(usize, f64)> = (0..mesh.vertex_count()).filter(|&v| boundary[v]).map(|v| (v, f(&mesh.positions()[v]))).collect();
    let u = interpolate_scalars(&mesh, &given, 1.0).unwrap();
    assert!(u.iter().zip(mesh.positions()).all(|(u, p)| (u - f(p)).abs() < 1e-8));
    let vectors: Vec<(usize, Vector3<f64>)> = given.iter().map(|&(v, _)| (v, Vector3::new(0.6, 0.8, 0.0))).collect();
    let w = interpolate_vectors(&mesh, &vectors[..3], 1.0).unwrap();
    assert!(w.iter().all(|w| (w - Vector3::new(0.6, 0.8, 0.0)).norm() < 1e-8));
}
