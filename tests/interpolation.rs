//! Scalar and vector interpolation (Fig. 1) through both solvers: harmonic
//! where free, exact where given, on a real non-planar quad mesh; prepared
//! interpolators answer new values as a fresh call does without
//! refactoring; components without values stay NaN and cost nothing.

mod common;

use nalgebra::Vector3;
use polyddg::apps::interpolation::{interpolate_scalars, interpolate_vectors, ScalarInterpolator, VectorInterpolator};
use polyddg::solve::LinearSolver;
use polyddg::sparse::spmv;
use polyddg::vector::{vector_laplacian, Connection};
use polyddg::{dec, generate, PolyMesh};

fn spot() -> PolyMesh {
    let text = std::fs::read_to_string(common::shared_mesh_dir().join("spot_quadrangulated.obj")).unwrap();
    polyddg::read_obj(&text).unwrap()
}

/// Eight spread vertices with values that depend on `seed`.
fn given_values(n: usize, seed: f64) -> Vec<(usize, f64)> {
    (0..8).map(|k| ((k * 7919 * 13 + 17) % n, (k as f64 * 0.7 + seed).sin())).collect()
}

fn given_vectors(mesh: &PolyMesh, seed: f64) -> Vec<(usize, Vector3<f64>)> {
    let n = mesh.vertex_count();
    (0..5).map(|k| ((k * 7919 * 13 + 17) % n, Vector3::new((k as f64 + seed).cos(), (k as f64 * 1.3).sin(), 0.4 + seed))).collect()
}

/// ‖(A x)_F‖ / ‖(A x_C)_F‖ over the free unknowns, x_C the given ones (zero elsewhere).
fn free_residual(a: &polyddg::Csr, x: &[f64], given: &[bool]) -> f64 {
    let n = a.rows();
    let (mut ax, mut ac) = (vec![0.0; n], vec![0.0; n]);
    spmv(a, x, &mut ax);
    let held: Vec<f64> = (0..n).map(|i| if given[i] { x[i] } else { 0.0 }).collect();
    spmv(a, &held, &mut ac);
    let norm = |v: &[f64]| (0..n).filter(|&i| !given[i]).map(|i| v[i] * v[i]).sum::<f64>().sqrt();
    norm(&ax) / norm(&ac)
}

fn largest_difference<T: Copy>(a: &[T], b: &[T], d: impl Fn(T, T) -> f64) -> f64 {
    a.iter().zip(b).fold(0.0f64, |m, (&x, &y)| m.max(d(x, y)))
}

#[test]
fn interpolants_are_harmonic_where_free_and_exact_where_given() {
    let mesh = spot();
    let n = mesh.vertex_count();
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    let values = given_values(n, 0.0);
    let mut given = vec![false; n];
    values.iter().for_each(|&(v, _)| given[v] = true);
    let connection = Connection::levi_civita(&mesh).unwrap();
    let lv = vector_laplacian(&mesh, &connection, 1.0, 1).unwrap();
    let vectors = given_vectors(&mesh, 0.0);
    let mut given_pairs = vec![false; 2 * n];
    vectors.iter().for_each(|&(v, _)| (given_pairs[2 * v], given_pairs[2 * v + 1]) = (true, true));
    // Measured: direct 3.2e-15 (scalars) and 1.9e-15 (vectors), multigrid
    // 5.8e-11 and 7.4e-11 (CG to a relative residual of 1e-10).
    for (solver, bound) in [(LinearSolver::Direct, 8e-15), (LinearSolver::Multigrid, 1.5e-10)] {
        let u = ScalarInterpolator::new(&mesh, 1.0, solver).unwrap().interpolate(&mesh, &values).unwrap();
        assert!(values.iter().all(|&(v, x)| u[v] == x), "{solver:?}: a given value changed");
        let residual = free_residual(&l, &u, &given);
        assert!(residual < bound, "{solver:?}: scalar residual {residual:.1e}");
        let w = VectorInterpolator::new(&mesh, 1.0, solver).unwrap().interpolate(&mesh, &vectors).unwrap();
        for &(v, d) in &vectors {
            let frame = connection.vertex_frames[v];
            let tangent = frame * (frame.transpose() * d);
            assert!((w[v] - tangent).norm() < 1e-14 * d.norm(), "{solver:?}: vector at {v} is not its tangent part");
        }
        let local: Vec<f64> = connection.to_vertex_coordinates(&w).iter().flat_map(|u| [u.x, u.y]).collect();
        let residual = free_residual(&lv, &local, &given_pairs);
        assert!(residual < bound, "{solver:?}: vector residual {residual:.1e}");
    }
}

#[test]
fn an_interpolator_answers_new_values_as_a_fresh_call_without_refactoring() {
    let mesh = spot();
    let n = mesh.vertex_count();
    let mut scalars = ScalarInterpolator::new(&mesh, 1.0, LinearSolver::Auto).unwrap();
    let mut vectors = VectorInterpolator::new(&mesh, 1.0, LinearSolver::Auto).unwrap();
    let mut amg = ScalarInterpolator::new(&mesh, 1.0, LinearSolver::Multigrid).unwrap();
    for seed in [0.0, 0.3, 1.1] {
        let values = given_values(n, seed);
        let u = scalars.interpolate(&mesh, &values).unwrap();
        // The same factor and right-hand side as a fresh call's: the same bits.
        assert_eq!(u, interpolate_scalars(&mesh, &values, 1.0).unwrap(), "seed {seed}: scalars differ from a fresh call");
        // The warm-started multigrid reaches the same interpolant.
        let v = amg.interpolate(&mesh, &values).unwrap();
        let difference = largest_difference(&u, &v, |a, b| (a - b).abs());
        // Measured 3.6e-11 to 8.1e-11 (values of order 1).
        assert!(difference < 1.6e-10, "seed {seed}: multigrid differs by {difference:.1e}");
        let d = given_vectors(&mesh, seed);
        let w = vectors.interpolate(&mesh, &d).unwrap();
        assert_eq!(w, interpolate_vectors(&mesh, &d, 1.0).unwrap(), "seed {seed}: vectors differ from a fresh call");
    }
    assert_eq!((scalars.factorizations(), vectors.factorizations(), amg.factorizations()), (1, 1, 0));
    // Another vertex: solved with a border on the same factors, as a fresh call would.
    let mut values = given_values(n, 0.0);
    values.push((n - 1, 3.0));
    let u = scalars.interpolate(&mesh, &values).unwrap();
    assert_eq!(u[n - 1], 3.0);
    let fresh = interpolate_scalars(&mesh, &values, 1.0).unwrap();
    let difference = largest_difference(&u, &fresh, |a, b| (a - b).abs());
    // Measured 2.9e-15 (values of order 1).
    assert!(difference < 6e-15, "scalars with one more vertex differ from a fresh call by {difference:.1e}");
    let mut d = given_vectors(&mesh, 0.0);
    d.push((n - 1, Vector3::new(0.0, 1.0, 1.0)));
    let w = vectors.interpolate(&mesh, &d).unwrap();
    let fresh = interpolate_vectors(&mesh, &d, 1.0).unwrap();
    let difference = largest_difference(&w, &fresh, |a, b| (a - b).norm());
    // Measured 8.9e-16.
    assert!(difference < 2e-15, "vectors with one more vertex differ from a fresh call by {difference:.1e}");
    assert_eq!((scalars.factorizations(), vectors.factorizations()), (1, 1));
}

#[test]
fn components_without_values_are_nan_and_build_nothing() {
    let (cube, torus) = (generate::cube_sphere(6), generate::torus(1.0, 0.4, 16, 8, generate::TorusTiling::Quads));
    let offset = cube.vertex_count();
    let mesh = common::union(&cube, &torus, Vector3::new(5.0, 0.0, 0.0));
    let mut interpolator = ScalarInterpolator::new(&mesh, 1.0, LinearSolver::Direct).unwrap();
    let u = interpolator.interpolate(&mesh, &[(0, 1.0), (5, -1.0)]).unwrap();
    assert!(u[..offset].iter().all(|x| x.is_finite()) && u[offset..].iter().all(|x| x.is_nan()));
    assert_eq!(interpolator.factorizations(), 1, "the torus has no value, so no factor");
    // The cube's interpolant is its own: the same as on the cube alone.
    let alone = interpolate_scalars(&cube, &[(0, 1.0), (5, -1.0)], 1.0).unwrap();
    let difference = largest_difference(&u[..offset], &alone, |a, b| (a - b).abs());
    // Measured 5.8e-16: rounding (the component is a copy, its vertices in another order).
    assert!(difference < 1.5e-15, "the cube's values differ from the cube alone's by {difference:.1e}");
    let u = interpolator.interpolate(&mesh, &[(0, 1.0), (offset + 3, 2.0)]).unwrap();
    assert!(u.iter().all(|x| x.is_finite()));
    // A constant on the cube (one value), 2 on the torus.
    assert!(u[..offset].iter().all(|x| (x - 1.0).abs() < 1e-12) && u[offset..].iter().all(|x| (x - 2.0).abs() < 1e-12));
    // The cube freed vertex 5 (a border on its factor); the torus factored once.
    assert_eq!(interpolator.factorizations(), 2);
    // Another mesh, no values, a bad λ: named errors.
    let message = |e: polyddg::Error| e.to_string();
    assert!(message(interpolator.interpolate(&cube, &[(0, 1.0)]).unwrap_err()).contains("built for"));
    assert!(message(interpolator.interpolate(&mesh, &[]).unwrap_err()).contains("at least one"));
    assert!(message(interpolator.interpolate(&mesh, &[(0, f64::NAN)]).unwrap_err()).contains("not finite"));
    assert!(ScalarInterpolator::new(&mesh, -1.0, LinearSolver::Auto).is_err());
    // It keeps working after the errors.
    assert_eq!(interpolator.interpolate(&mesh, &[(0, 1.0), (offset + 3, 2.0)]).unwrap(), u);
}

#[test]
fn vertices_in_no_face_keep_a_given_value_and_are_nan_otherwise() {
    // A 3 × 3 quad grid (16 vertices) and two vertices in no face: the one given
    // a value returns it, the other is NaN, and the grid is interpolated as
    // without them (here x, linear, from its values on the boundary).
    let grid = generate::grid_quads(3, 3);
    let mut positions = grid.positions().to_vec();
    positions.extend([Vector3::new(2.0, 2.0, 1.0), Vector3::new(-1.0, 3.0, 0.0)]);
    let mesh = PolyMesh::new(positions, &common::faces_of(&grid)).unwrap();
    let boundary = (0..16).filter(|v| ![5, 6, 9, 10].contains(v)).map(|v| (v, grid.positions()[v].x));
    for solver in [LinearSolver::Direct, LinearSolver::Multigrid] {
        let mut given: Vec<(usize, f64)> = boundary.clone().collect();
        given.push((16, 7.5));
        let u = ScalarInterpolator::new(&mesh, 1.0, solver).unwrap().interpolate(&mesh, &given).unwrap();
        assert_eq!(u[16], 7.5, "{solver:?}: the isolated vertex's own value");
        assert!(u[17].is_nan(), "{solver:?}: an isolated vertex without a value is {}", u[17]);
        let x_error = (0..16).map(|v| (u[v] - mesh.positions()[v].x).abs()).fold(0.0, f64::max);
        assert!(x_error < 1e-9, "{solver:?}: off the linear interpolant by {x_error:.1e}");
    }
}

#[test]
fn a_laplacian_singular_on_the_free_vertices_is_left_to_multigrid_by_auto_and_refused_by_direct() {
    // λ = 0 on a grid of squares: the checkerboard joins the constants in
    // L's kernel, so one given value leaves A_FF singular.
    let mesh = generate::grid_quads(10, 10);
    let n = mesh.vertex_count();
    let values = [(0usize, 1.0)];
    match ScalarInterpolator::new(&mesh, 0.0, LinearSolver::Direct).unwrap().interpolate(&mesh, &values) {
        Err(polyddg::Error::Solve(polyddg::error::SolveError::Factorization { column, .. })) => assert!(column < n),
        other => panic!("a singular system must fail by name on the direct path, got {:?}", other.map(|u| u.len())),
    }
    let mut auto = ScalarInterpolator::new(&mesh, 0.0, LinearSolver::Auto).unwrap();
    let u = auto.interpolate(&mesh, &values).unwrap();
    assert_eq!(u[0], 1.0);
    let mut given = vec![false; n];
    given[0] = true;
    let residual = free_residual(&dec::laplacian(&mesh, 0.0).unwrap(), &u, &given);
    // Measured 3.2e-15: the right-hand side lies in the range, and CG stays there.
    assert!(residual < 1e-12, "residual {residual:.1e}");
    // The component stays on multigrid: new values factor nothing.
    auto.interpolate(&mesh, &[(0, 2.0)]).unwrap();
    assert_eq!(auto.factorizations(), 0, "the component is left to multigrid");
    // With λ = 1 the same value factors and is the constant.
    let u = interpolate_scalars(&mesh, &values, 1.0).unwrap();
    assert!(u.iter().all(|x| (x - 1.0).abs() < 1e-12));
}
