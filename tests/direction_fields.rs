//! Smoothest n-direction fields checked on what a wrong field would change:
//! the energy (zero on flat meshes, minimal among nearby fields on curved
//! ones), the singular faces, the solved values at constraints, soft
//! alignment, and the options of every path.

mod common;

use common::Rng;
use nalgebra::{Vector2, Vector3};
use polyddg::apps::direction_field::{power_of, smoothest_direction_field, DirectionField, DirectionFieldOptions, DirectionFieldSolver};
use polyddg::generate::{self, TorusTiling};
use polyddg::solve::{smallest_eigenpairs, EigenOptions, LinearSolver};
use polyddg::sparse::mul_vec;
use polyddg::vector::{vector_laplacian, Connection};
use polyddg::{dec, PolyMesh};
use std::f64::consts::TAU;

/// The Rayleigh quotient uᵗ L^∇ u / uᵗ M u of a field's n-th power representation.
fn energy(mesh: &PolyMesh, degree: u32, power: &[Vector2<f64>]) -> f64 {
    let connection = Connection::levi_civita(mesh).unwrap();
    let l = vector_laplacian(mesh, &connection, 1.0, degree as i32).unwrap();
    let areas = dec::vertex_areas(mesh);
    let u: Vec<f64> = power.iter().flat_map(|p| [p.x, p.y]).collect();
    let lu = mul_vec(&l, &u);
    let numerator: f64 = u.iter().zip(&lu).map(|(a, b)| a * b).sum();
    let denominator: f64 = power.iter().zip(&areas).map(|(p, a)| a * p.norm_squared()).sum();
    numerator / denominator
}

fn field(mesh: &PolyMesh, degree: u32) -> DirectionField {
    smoothest_direction_field(mesh, &DirectionFieldOptions { degree, ..Default::default() }).unwrap()
}

/// A quad sheet rolled onto a cylinder of radius 1 (three quarters of a turn): developable.
fn rolled_sheet() -> PolyMesh {
    let mut mesh = generate::grid_quads(30, 12);
    let rolled = mesh
        .positions()
        .iter()
        .map(|p| {
            let angle = 0.75 * TAU * p.x;
            Vector3::new(angle.cos(), angle.sin(), p.y)
        })
        .collect();
    mesh.set_positions(rolled).unwrap();
    mesh
}

#[test]
fn smoothest_fields_are_parallel_on_flat_and_developable_meshes() {
    // A random field has energy of order 1/h²; the smoothest is parallel.
    for (name, mesh) in [("planar quad grid", generate::grid_quads(20, 20)), ("rolled sheet", rolled_sheet())] {
        for degree in [1, 4] {
            let e = energy(&mesh, degree, &field(&mesh, degree).power);
            eprintln!("{name}, n = {degree}: energy {e:.3e}");
            assert!(e < 1e-8, "{name}, n = {degree}: energy {e}");
        }
    }
}

#[test]
fn smoothest_fields_beat_nearby_and_constant_fields_on_curved_meshes() {
    let meshes = [
        ("cube sphere", generate::cube_sphere(10)),
        ("hexagon torus", generate::torus(1.0, 0.4, 24, 12, TorusTiling::Hexagons)),
        ("Spot", polyddg::read_obj(&std::fs::read_to_string("meshes/spot_quadrangulated.obj").unwrap()).unwrap()),
    ];
    let mut rng = Rng::new(7);
    for (name, mesh) in &meshes {
        let connection = Connection::levi_civita(mesh).unwrap();
        for degree in [1, 4] {
            let best = field(mesh, degree);
            let e = energy(mesh, degree, &best.power);
            // Turned by a small random angle per vertex.
            let turned: Vec<Vector2<f64>> = best
                .power
                .iter()
                .map(|u| {
                    let (s, c) = rng.range(-0.1, 0.1).sin_cos();
                    Vector2::new(c * u.x - s * u.y, s * u.x + c * u.y)
                })
                .collect();
            // A constant world direction projected to every tangent plane.
            let constant: Vec<Vector2<f64>> = connection
                .vertex_frames
                .iter()
                .map(|t| {
                    let local = t.transpose() * Vector3::new(0.3, 0.5, 0.8);
                    power_of(&local, degree) * local.norm()
                })
                .collect();
            let (e_turned, e_constant) = (energy(mesh, degree, &turned), energy(mesh, degree, &constant));
            eprintln!("{name}, n = {degree}: smoothest {e:.4}, turned {e_turned:.4}, constant {e_constant:.4}");
            assert!(e < e_turned && e < e_constant, "{name}, n = {degree}: {e} against {e_turned} and {e_constant}");
        }
    }
}

#[test]
fn sphere_fields_have_2n_singularities_of_index_one_over_n() {
    // Poincaré–Hopf alone holds for any field; the smoothest field on a
    // sphere also has the fewest singularities, 2n of index 1/n.
    let sphere = generate::cube_sphere(10);
    for degree in [1, 2, 4, 6] {
        let f = field(&sphere, degree);
        let sum: f64 = f.singularities.iter().map(|s| s.index).sum();
        assert!((sum - 2.0).abs() < 1e-9, "n = {degree}: index sum {sum}");
        assert_eq!(f.singularities.len(), 2 * degree as usize, "n = {degree}");
        assert!(f.singularities.iter().all(|s| s.winding == 1), "n = {degree}: {:?}", f.singularities);
    }
    // A random field still sums to 2, with many singular faces: the count is what tells.
    let connection = Connection::levi_civita(&sphere).unwrap();
    let mut rng = Rng::new(3);
    let random: Vec<Vector2<f64>> = (0..sphere.vertex_count())
        .map(|_| {
            let a = rng.range(0.0, TAU);
            Vector2::new(a.cos(), a.sin())
        })
        .collect();
    let found = polyddg::apps::direction_field::singularities(&sphere, &connection, &random, 1).unwrap();
    let sum: f64 = found.iter().map(|s| s.index).sum();
    assert!((sum - 2.0).abs() < 1e-9 && found.len() > 20, "{} singular faces, sum {sum}", found.len());
}

#[test]
fn indices_of_any_field_sum_to_the_euler_characteristic_on_coarse_meshes() {
    // Poincaré–Hopf holds face by face only with the transport's holonomy
    // counted: on a coarse mesh n·Ω_f reaches π (the cube's faces each
    // enclose 2π/3 of curvature), so its sign and its factor n decide the
    // windings, where on fine meshes rounding would hide them.
    let meshes = [
        ("cube", generate::cube_sphere(1), 2.0),
        ("cube sphere 2", generate::cube_sphere(2), 2.0),
        ("hexagon sphere", generate::hexagon_sphere(1), 2.0),
        ("torus 6×4", generate::torus(1.0, 0.4, 6, 4, TorusTiling::Quads), 0.0),
    ];
    let mut rng = Rng::new(11);
    let mut singular_faces = 0;
    for (name, mesh, euler) in &meshes {
        let connection = Connection::levi_civita(mesh).unwrap();
        for degree in 1..=6 {
            for _ in 0..20 {
                let field: Vec<Vector2<f64>> = (0..mesh.vertex_count())
                    .map(|_| {
                        let a = rng.range(0.0, TAU);
                        Vector2::new(a.cos(), a.sin())
                    })
                    .collect();
                let found = polyddg::apps::direction_field::singularities(mesh, &connection, &field, degree).unwrap();
                let sum: f64 = found.iter().map(|s| s.index).sum();
                assert!((sum - euler).abs() < 1e-9, "{name}, n = {degree}: index sum {sum}, not {euler}");
                singular_faces += found.len();
            }
        }
    }
    assert!(singular_faces > 500, "{singular_faces} singular faces over all random fields");
}

#[test]
fn hard_constraints_are_met_by_the_solved_field() {
    let mesh = generate::cube_sphere(8);
    let connection = Connection::levi_civita(&mesh).unwrap();
    let constraints = vec![(0, Vector3::new(1.0, 2.0, 0.5)), (100, Vector3::new(0.0, 0.0, 1.0)), (250, Vector3::new(-1.0, 0.3, 0.2))];
    for degree in [1, 2, 4] {
        let f = smoothest_direction_field(&mesh, &DirectionFieldOptions { degree, constraints: constraints.clone(), ..Default::default() })
            .unwrap();
        for &(v, d) in &constraints {
            // The solved unknown u_v, not the echoed input.
            let target = power_of(&(connection.vertex_frames[v].transpose() * d).normalize(), degree);
            assert!((f.power[v] - target).norm() < 1e-12, "n = {degree}, vertex {v}: {} against {target}", f.power[v]);
        }
        // Elsewhere the representative is a root of the solved power.
        for (v, (d, u)) in f.directions.iter().zip(&f.power).enumerate() {
            let local = connection.vertex_frames[v].transpose() * d;
            assert!((d.norm() - 1.0).abs() < 1e-12 && (local.norm() - 1.0).abs() < 1e-12);
            assert!((power_of(&local, degree) - u.normalize()).norm() < 1e-9, "n = {degree}, vertex {v}");
        }
    }
}

#[test]
fn soft_constraints_return_the_solved_field() {
    let mesh = generate::cube_sphere(8);
    let connection = Connection::levi_civita(&mesh).unwrap();
    let constraints = vec![(0, Vector3::new(1.0, 2.0, 0.5)), (250, Vector3::new(-1.0, 0.3, 0.2))];
    let angle = |a: &Vector3<f64>, b: &Vector3<f64>| a.cross(b).norm().atan2(a.dot(b));
    let mut previous = f64::INFINITY;
    for weight in [1e-12, 1.0, 1e3, 1e8] {
        let options =
            DirectionFieldOptions { degree: 1, constraints: constraints.clone(), alignment_weight: Some(weight), ..Default::default() };
        let f = smoothest_direction_field(&mesh, &options).unwrap();
        let (v, d) = constraints[0];
        let local = connection.vertex_frames[v].transpose() * f.directions[v];
        assert!((power_of(&local, 1) - f.power[v].normalize()).norm() < 1e-9, "weight {weight}: the output is not the solved field");
        let projected = connection.vertex_frames[v] * (connection.vertex_frames[v].transpose() * d).normalize();
        let miss = angle(&f.directions[v], &projected);
        eprintln!("alignment weight {weight:e}: {:.3}° from the constraint", miss.to_degrees());
        // The stronger the weight, the closer; the weakest is far off.
        assert!(miss <= previous + 1e-12, "weight {weight}: {miss} after {previous}");
        previous = miss;
        if weight == 1e-12 {
            assert!(miss.to_degrees() > 5.0, "a negligible weight met the constraint: {miss}");
        }
        if weight == 1e8 {
            assert!(miss < 1e-4, "a huge weight missed by {miss}");
        }
    }
}

#[test]
fn every_option_is_honoured_on_every_path() {
    let mesh = generate::cube_sphere(12);
    // tolerance on the unconstrained (eigen) path.
    let run = |tolerance: f64| {
        smoothest_direction_field(&mesh, &DirectionFieldOptions { degree: 4, tolerance: Some(tolerance), ..Default::default() }).unwrap()
    };
    let (loose, tight) = (run(1e-2), run(1e-8));
    eprintln!("eigen path: tolerance 1e-2 {} iterations, 1e-8 {}", loose.iterations, tight.iterations);
    assert!(loose.iterations < tight.iterations);
    assert!(energy(&mesh, 4, &tight.power) <= energy(&mesh, 4, &loose.power) * (1.0 + 1e-12));
    // An invalid alignment weight or tolerance is refused on every path.
    for constraints in [vec![], vec![(0, Vector3::x())]] {
        for weight in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let options =
                DirectionFieldOptions { degree: 4, constraints: constraints.clone(), alignment_weight: Some(weight), ..Default::default() };
            let message = smoothest_direction_field(&mesh, &options).unwrap_err().to_string();
            assert!(message.contains("alignment weight"), "{message}");
        }
        for tolerance in [0.0, 1.0, f64::NAN] {
            let options =
                DirectionFieldOptions { degree: 4, constraints: constraints.clone(), tolerance: Some(tolerance), ..Default::default() };
            assert!(smoothest_direction_field(&mesh, &options).unwrap_err().to_string().contains("tolerance"));
        }
    }
}

#[test]
fn every_path_warm_starts_the_next_constrained_solve() {
    let mesh = generate::cube_sphere(20);
    let nv = mesh.vertex_count();
    let spread: Vec<usize> = (0..40).map(|k| k * nv / 40).collect();
    let along = |f: &DirectionField| DirectionFieldOptions {
        degree: 4,
        constraints: spread.iter().map(|&v| (v, f.directions[v])).collect(),
        ..Default::default()
    };
    let cold = |options: &DirectionFieldOptions| DirectionFieldSolver::new(&mesh, 4, 1.0).unwrap().solve(&mesh, options).unwrap();
    // The unconstrained field is kept for the next solve.
    let mut solver = DirectionFieldSolver::new(&mesh, 4, 1.0).unwrap();
    assert!(solver.last_field().is_none());
    let free = solver.solve(&mesh, &DirectionFieldOptions { degree: 4, ..Default::default() }).unwrap();
    let kept = solver.last_field().unwrap();
    let directions_of = |u: &[f64]| -> Vec<Vector2<f64>> { u.chunks_exact(2).map(|c| Vector2::new(c[0], c[1]).normalize()).collect() };
    assert!(directions_of(&kept).iter().zip(&free.power).all(|(k, p)| (k - p.normalize()).norm() < 1e-12));
    // After a soft solve with a stiff weight.
    let soft = DirectionFieldOptions { alignment_weight: Some(1e8), ..along(&free) };
    let soft_field = solver.solve(&mesh, &soft).unwrap();
    let (warm, cold_run) = (solver.solve(&mesh, &along(&soft_field)).unwrap(), cold(&along(&soft_field)));
    eprintln!("after a soft solve: warm {} iterations, cold {}", warm.iterations, cold_run.iterations);
    // Measured 10 against 16.
    assert!(warm.iterations + 4 <= cold_run.iterations, "warm {}, cold {}", warm.iterations, cold_run.iterations);
}

#[test]
fn fields_do_not_depend_on_the_mesh_scale() {
    // The smoothest field is a property of the shape, not of its units: the
    // same field at every scale, including ones whose areas leave double
    // range (1e-300, whose edge lengths underflow, and 1e±150: areas near 1e±300). The vertex frames are a
    // gauge (rounding picks other axes at other scales), so each solved field
    // is carried to the unscaled mesh's frames through its world directions
    // and magnitudes, and its energy there is compared.
    let mesh = generate::cube_sphere(5);
    let frames = Connection::levi_civita(&mesh).unwrap().vertex_frames.clone();
    let reference = energy(&mesh, 4, &field(&mesh, 4).power);
    for scale in [1e-300, 1e-150, 1e-8, 0.1, 10.0, 1e4, 1e150] {
        let mut scaled = mesh.clone();
        scaled.set_positions(mesh.positions().iter().map(|p| p * scale).collect()).unwrap();
        let f = smoothest_direction_field(&scaled, &DirectionFieldOptions { degree: 4, ..Default::default() })
            .unwrap_or_else(|e| panic!("scale {scale:e}: {e}"));
        let power: Vec<Vector2<f64>> =
            f.directions.iter().zip(&f.power).zip(&frames).map(|((d, u), t)| power_of(&(t.transpose() * d), 4) * u.norm()).collect();
        let e = energy(&mesh, 4, &power);
        assert!((e - reference).abs() < 1e-6 * reference, "scale {scale:e}: energy {e}, against {reference}");
    }
}

/// The smallest eigenvalue of L^∇ (λ = 1) converged on the eigen-residual alone.
fn converged_smallest_energy(mesh: &PolyMesh, degree: i32) -> (f64, usize) {
    let connection = Connection::levi_civita(mesh).unwrap();
    let l = vector_laplacian(mesh, &connection, 1.0, degree).unwrap();
    let mass: Vec<f64> = dec::vertex_areas(mesh).iter().flat_map(|&a| [a, a]).collect();
    let strict = EigenOptions { tolerance: 1e-9, max_iterations: 5000, ..EigenOptions::default() };
    let reference = smallest_eigenpairs(&l, &mass, 1, &[], &strict).unwrap();
    (reference.values[0], reference.iterations)
}

/// On a symmetric mesh the bottom of the spectrum clusters and the
/// eigenvector residual stalls long after the energy has converged: the
/// unconstrained solve stops on the energy, which must match a fully
/// converged reference, in far fewer iterations. From a generic start the
/// energy on the icosphere and the knot first settles on a plateau, a
/// higher member of the cluster (1e-5 and 6e-6 above the minimum), before
/// the residual grows and the iteration moves on to the bottom: a test of
/// the energy alone stops there. The start from the multigrid's smallest
/// coarse modes lies nearer the bottom: the icosphere's iterations and the
/// knot's error bounds fail with a generic start (25 iterations, 8.5e-7).
#[test]
fn the_unconstrained_field_stops_once_its_energy_has_settled_at_the_bottom() {
    let knot = polyddg::read_obj(&std::fs::read_to_string("meshes/quadknot.obj").unwrap()).unwrap();
    // (mesh, bound on the relative energy error, bound on the iterations); measured in the comments.
    let cases = [
        ("cube sphere 16", generate::cube_sphere(16), 1e-8, 90), // 3.3e-9 in 57 iterations; 420 for the reference
        ("icosphere 5", generate::icosphere(5), 5e-8, 20),       // 2.5e-8 in 12
        ("quad knot", knot, 5e-7, 40),                           // 2.4e-7 in 22
    ];
    for (name, mesh, bound, most) in cases {
        let field = smoothest_direction_field(&mesh, &DirectionFieldOptions { degree: 4, ..Default::default() }).unwrap();
        let e = energy(&mesh, 4, &field.power);
        let (r, reference_iterations) = converged_smallest_energy(&mesh, 4);
        let error = (e - r) / r;
        eprintln!(
            "{name}: energy {e:.13} in {} iterations; reference {r:.13} in {reference_iterations}; error {error:.1e}",
            field.iterations
        );
        assert!(error > -1e-12, "{name}: below the converged minimum ({error:e})");
        assert!(error <= bound, "{name}: energy {e} against the converged {r} ({error:.1e})");
        assert!(field.iterations <= most, "{name}: {} iterations", field.iterations);
    }
}

/// Elongated faces: on wingnut (3k vertices, a quarter of them in strongly
/// coupled aggregates) the eigen-solve keeps the multigrid's block sweeps,
/// which cut its LOBPCG iterations from 25 to 19, and still ends within
/// 3e-10 of the fully converged energy (measured 1.3e-10).
#[test]
fn the_unconstrained_field_on_elongated_faces_uses_block_sweeps() {
    let wingnut = polyddg::read_obj(&std::fs::read_to_string("meshes/wingnut.obj").unwrap()).unwrap();
    let field = smoothest_direction_field(&wingnut, &DirectionFieldOptions { degree: 4, ..Default::default() }).unwrap();
    let e = energy(&wingnut, 4, &field.power);
    let (r, _) = converged_smallest_energy(&wingnut, 4);
    let error = (e - r) / r;
    eprintln!("wingnut: energy {e:.13} in {} iterations; reference {r:.13}; error {error:.1e}", field.iterations);
    assert!(error > -1e-12 && error <= 3e-10, "energy {e} against the converged {r} ({error:.1e})");
    assert!(field.iterations <= 22, "{} iterations (25 with point smoothing alone)", field.iterations);
}

/// Strokes of 12 spread vertices drawn, undone and erased on `mesh` with
/// `solver` (a kept solver): the iterations of each solve, after checking
/// each field against a fresh CG solve to 1e-12.
fn edit_session(mesh: &PolyMesh, solver: LinearSolver) -> Vec<usize> {
    let nv = mesh.vertex_count();
    let stroke = |start: usize| -> Vec<(usize, Vector3<f64>)> {
        (0..12).map(|k| ((start + 37 * k) % nv, Vector3::new(1.0, 0.2 * k as f64, 0.3))).collect()
    };
    let drawn = [stroke(0), stroke(1000)].concat();
    let with = |constraints: &[(usize, Vector3<f64>)], solver: LinearSolver| DirectionFieldOptions {
        degree: 4,
        constraints: constraints.to_vec(),
        tolerance: Some(1e-12),
        solver,
        ..Default::default()
    };
    let mut editor = DirectionFieldSolver::new(mesh, 4, 1.0).unwrap();
    // Drawn, a stroke added, undone, another added, the first of the two erased.
    let edits = [drawn.clone(), [&drawn[..], &stroke(2000)].concat(), drawn.clone(), [&drawn[..], &stroke(500)].concat(), stroke(1000)];
    let mut iterations = Vec::new();
    for constraints in &edits {
        let field = editor.solve(mesh, &with(constraints, solver)).unwrap();
        iterations.push(field.iterations);
        let reference = smoothest_direction_field(mesh, &with(constraints, LinearSolver::Multigrid)).unwrap();
        assert!(reference.iterations > 0);
        let largest = reference.power.iter().fold(0.0f64, |m, p| m.max(p.norm()));
        let difference = field.power.iter().zip(&reference.power).fold(0.0f64, |m, (a, b)| m.max((a - b).norm())) / largest;
        // Measured up to 1.8e-12 on Spot with a hole, 1.2e-12 on the mountain (CG to a relative residual of 1e-12).
        assert!(difference < 3.5e-12, "{} constraints: the field differs from a fresh CG solve by {difference:.1e}", constraints.len());
        let faces = |f: &DirectionField| f.singularities.iter().map(|s| (s.face, s.winding)).collect::<Vec<_>>();
        assert_eq!(faces(&field), faces(&reference));
    }
    iterations
}

#[test]
fn a_factored_field_editor_solves_strokes_exactly() {
    // Spot with a hole: a real quad mesh with a boundary. Direct factors at
    // the first solve; strokes and undos are borders on that factor.
    let spot = polyddg::read_obj(&std::fs::read_to_string("meshes/spot_quadrangulated.obj").unwrap()).unwrap();
    let (mesh, _, _) = generate::cut_hole(&spot, 0, 60);
    assert!(edit_session(&mesh, LinearSolver::Direct).iter().all(|&i| i == 0));
    // Auto leaves a mesh this small to CG, and Multigrid never factors.
    assert!(edit_session(&mesh, LinearSolver::Auto).iter().all(|&i| i > 0));
    assert!(edit_session(&mesh, LinearSolver::Multigrid).iter().all(|&i| i > 0));
}

#[test]
fn auto_factors_a_large_field_editor_from_its_second_constrained_solve() {
    // The mountain (25.6k vertices, a terrain with a boundary).
    let mountain = polyddg::read_obj(&std::fs::read_to_string("meshes/mountain.obj").unwrap()).unwrap();
    let iterations = edit_session(&mountain, LinearSolver::Auto);
    assert!(iterations[0] > 0, "the first constrained solve runs CG");
    assert!(iterations[1..].iter().all(|&i| i == 0), "later ones use the factor: {iterations:?}");
}

/// The mountain with a 12-gon hung off one boundary edge. Ten of its
/// vertices lie in no other face, and at λ = 0 only the consistent part of
/// its energy is left, which sees a few averaged derivatives of their 20
/// unknowns: L^∇ is singular on the free vertices however the strokes fall.
fn mountain_with_a_loose_polygon() -> PolyMesh {
    let mountain = polyddg::read_obj(&std::fs::read_to_string("meshes/mountain.obj").unwrap()).unwrap();
    let boundary = &mountain.topology().boundary_loops()[0];
    let (a, b) = (boundary[0] as usize, boundary[1] as usize);
    let mut x = mountain.positions().to_vec();
    let mut faces: Vec<Vec<usize>> = mountain.faces().map(|f| f.iter().map(|&v| v as usize).collect()).collect();
    let inside = faces.iter().find(|f| f.contains(&a) && f.contains(&b)).unwrap();
    let centroid = inside.iter().map(|&v| x[v]).sum::<Vector3<f64>>() / inside.len() as f64;
    let (pa, pb) = (x[a], x[b]);
    let middle = (pa + pb) / 2.0;
    let outward = (middle - centroid).normalize() * (pb - pa).norm();
    // The boundary loop follows the faces' orientation, so the new face runs b → a.
    let mut face = vec![b, a];
    for i in 1..=10 {
        let t = std::f64::consts::PI * i as f64 / 11.0;
        face.push(x.len());
        x.push(middle - (pb - pa) * 0.5 * t.cos() + outward * t.sin());
    }
    faces.push(face);
    PolyMesh::new(x, &faces).unwrap()
}

#[test]
fn auto_leaves_a_field_editor_whose_factor_fails_to_cg() {
    let mesh = mountain_with_a_loose_polygon();
    let nv = mesh.vertex_count();
    let stroke = |start: usize| -> Vec<(usize, Vector3<f64>)> {
        (0..12).map(|k| ((start + 37 * k) % nv, Vector3::new(1.0, 0.2 * k as f64, 0.3))).collect()
    };
    let edits = [stroke(0), [stroke(0), stroke(1000)].concat(), stroke(0)];
    let with = |constraints: &[(usize, Vector3<f64>)], solver: LinearSolver| DirectionFieldOptions {
        degree: 4,
        lambda: 0.0,
        constraints: constraints.to_vec(),
        tolerance: Some(1e-10),
        solver,
        ..Default::default()
    };
    // Direct names the failed pivot, and the editor keeps working after it.
    let mut direct = DirectionFieldSolver::new(&mesh, 4, 0.0).unwrap();
    let error = direct.solve(&mesh, &with(&edits[0], LinearSolver::Direct)).unwrap_err().to_string();
    assert!(error.contains("not positive definite") && error.contains("pivot"), "{error}");
    assert!(direct.solve(&mesh, &with(&edits[0], LinearSolver::Multigrid)).unwrap().iterations > 0);
    // Auto tries the factor at its second solve (the mesh is large enough) and goes on with CG, as Multigrid does.
    let mut auto = DirectionFieldSolver::new(&mesh, 4, 0.0).unwrap();
    let mut multigrid = DirectionFieldSolver::new(&mesh, 4, 0.0).unwrap();
    for constraints in &edits {
        let field = auto.solve(&mesh, &with(constraints, LinearSolver::Auto)).unwrap();
        let reference = multigrid.solve(&mesh, &with(constraints, LinearSolver::Multigrid)).unwrap();
        assert!(field.iterations > 0);
        assert_eq!(field.iterations, reference.iterations);
        assert!(field.power.iter().zip(&reference.power).all(|(a, b)| a == b));
    }
}
