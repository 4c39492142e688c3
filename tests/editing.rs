//! §6.1: deformation gradients and Poisson shape editing (Eq. 21, Fig. 6, Fig. 9).

mod common;

use nalgebra::{Matrix3, Rotation3, Vector3};
use polyddg::apps::editing::{
    blend_poses, deformation_gradients, full_jacobians, poisson_editing, EditingOptions, PoissonEditor, Stabilization,
};
use polyddg::local::Face;
use polyddg::solve::LinearSolver;
use polyddg::{dec, generate, read_obj, PolyMesh};

fn spot() -> PolyMesh {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes");
    read_obj(&std::fs::read_to_string(dir.join("spot_quadrangulated.obj")).unwrap()).unwrap()
}

fn max_distance(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> f64 {
    a.iter().zip(b).map(|(p, q)| (p - q).norm()).fold(0.0, f64::max)
}

fn mean_height(mesh: &PolyMesh, positions: &[Vector3<f64>]) -> f64 {
    let total: f64 = mesh
        .faces()
        .map(|face| {
            let f = Face::new(face.iter().map(|&v| positions[v as usize]).collect()).unwrap();
            f.heights().iter().map(|h| h.abs()).sum::<f64>() / face.len() as f64
        })
        .sum();
    total / mesh.face_count() as f64
}

#[test]
fn deformation_gradient_of_an_affine_map_is_it_projected_on_the_tangent_plane() {
    // Non-planar, non-convex polygons (lifted_grid grid).
    let mesh = generate::grid_zigzag(12, 9, 0.4);
    let a = Matrix3::new(1.3, -0.2, 0.4, 0.1, 0.8, -0.5, 0.7, 0.3, 1.1);
    let t = Vector3::new(0.3, -2.0, 5.0);
    let pose: Vec<Vector3<f64>> = mesh.positions().iter().map(|x| a * x + t).collect();
    let gradients = deformation_gradients(&mesh, &pose).unwrap();
    for (face, g) in mesh.faces().zip(&gradients) {
        let f = Face::new(face.iter().map(|&v| mesh.positions()[v as usize]).collect()).unwrap();
        let expected = f.tangent_projector() * a.transpose();
        assert!((g - expected).norm() < 1e-10 * a.norm(), "G_f Y_f = {g}, expected {expected}");
    }
    // Completed with the normal map, the identity pose gives J_f = I.
    for j in full_jacobians(&mesh, mesh.positions()).unwrap() {
        assert!((j - Matrix3::identity()).norm() < 1e-12);
    }
}

#[test]
fn figure_6_identity_jacobians_reproduce_the_rest_shape_and_flattening_or_lambda_0_do_not() {
    let mesh = spot();
    let identity = vec![Matrix3::identity(); mesh.face_count()];
    // Closed mesh, no fixed vertices: translation is fixed by the centroid.
    let rest = poisson_editing(&mesh, &identity, &[], &EditingOptions::default()).unwrap();
    let scale = mesh.mean_edge_length();
    let error = max_distance(&rest, mesh.positions());
    eprintln!("Eq. 21 with J = I: max |Y − X| = {error:.2e} (mean edge {scale:.3})");
    assert!(error < 1e-7 * scale, "the rest shape must come back exactly: {error}");
    // Without the rest points in the stabilization, polygons flatten.
    let flattened =
        poisson_editing(&mesh, &identity, &[], &EditingOptions { stabilization: Stabilization::Flatten, ..Default::default() }).unwrap();
    let (before, after) = (mean_height(&mesh, mesh.positions()), mean_height(&mesh, &flattened));
    eprintln!("mean |height| per vertex: rest {before:.3e}, flattening variant {after:.3e}");
    assert!(after < 0.92 * before, "heights must shrink: {before} → {after}");
    // More so on strongly non-planar quads (alternating heights) held by their boundary.
    let grid = generate::grid_quads(16, 16);
    let lifted: Vec<Vector3<f64>> = grid
        .positions()
        .iter()
        .enumerate()
        .map(|(v, p)| p + Vector3::z() * if (v % 17 + v / 17) % 2 == 0 { 0.02 } else { -0.02 })
        .collect();
    let faces: Vec<Vec<usize>> = grid.faces().map(|f| f.iter().map(|&v| v as usize).collect()).collect();
    let lifted_grid = PolyMesh::new(lifted, &faces).unwrap();
    let boundary = lifted_grid.topology().boundary_vertices(lifted_grid.vertex_count());
    let fixed: Vec<(usize, Vector3<f64>)> =
        (0..lifted_grid.vertex_count()).filter(|&v| boundary[v]).map(|v| (v, lifted_grid.positions()[v])).collect();
    let ids = vec![Matrix3::identity(); lifted_grid.face_count()];
    let kept = poisson_editing(&lifted_grid, &ids, &fixed, &EditingOptions::default()).unwrap();
    assert!(max_distance(&kept, lifted_grid.positions()) < 1e-8);
    let flat = poisson_editing(&lifted_grid, &ids, &fixed, &EditingOptions { stabilization: Stabilization::Flatten, ..Default::default() })
        .unwrap();
    let (before, after) = (mean_height(&lifted_grid, lifted_grid.positions()), mean_height(&lifted_grid, &flat));
    eprintln!("alternating-height quads, boundary fixed: mean |height| rest {before:.3e}, flattening variant {after:.3e}");
    assert!(after < 0.8 * before, "heights must shrink: {before} → {after}");
    // λ = 0: the Laplacian of quads gains spurious kernel modes (the
    // alternating "hourglass" on every quad), so Eq. 21 no longer determines Y.
    let grid = generate::grid_quads(10, 10);
    let checkerboard: Vec<f64> = (0..grid.vertex_count()).map(|v| if (v % 11 + v / 11) % 2 == 0 { 1.0 } else { -1.0 }).collect();
    for (lambda, singular) in [(0.0, true), (1.0, false)] {
        let l = dec::laplacian(&grid, lambda).unwrap();
        let lc = polyddg::sparse::mul_vec(&l, &checkerboard);
        let norm = lc.iter().map(|x| x * x).sum::<f64>().sqrt();
        eprintln!("λ = {lambda}: |L checkerboard| = {norm:.2e}");
        assert_eq!(norm < 1e-12, singular, "λ = {lambda}: |L c| = {norm}");
    }
    // On Spot (quads) the spurious modes make the identity edit drift from
    // the rest shape; with λ = 1 it reproduces it (asserted above).
    let y = poisson_editing(&mesh, &identity, &[], &EditingOptions { lambda: 0.0, ..Default::default() }).unwrap();
    let d = max_distance(&y, mesh.positions());
    eprintln!("λ = 0 on Spot: max |Y − X| = {d:.2e} (mesh scale {scale:.2e})");
    // Measured 1.3e-3, 0.03 mean edges.
    assert!(d > 0.015 * scale, "λ = 0 should not reproduce the rest shape: max |Y − X| = {d}");
}

#[test]
fn blending_a_rigidly_moved_pose_reproduces_it_and_fixed_vertices_hold() {
    let mesh = generate::torus(1.0, 0.35, 24, 12, generate::TorusTiling::Quads);
    let rotation = Rotation3::from_euler_angles(0.3, -0.5, 0.8);
    let pose: Vec<Vector3<f64>> = mesh.positions().iter().map(|x| rotation * x + Vector3::new(1.0, 2.0, 3.0)).collect();
    let ones = vec![1.0; mesh.face_count()];
    let zeros = vec![0.0; mesh.face_count()];
    let full = blend_poses(&mesh, &[&pose], &[&ones], &[(0, pose[0])], &EditingOptions::default()).unwrap();
    assert!(max_distance(&full, &pose) < 1e-7, "weight 1 gives the pose: {}", max_distance(&full, &pose));
    let none = blend_poses(&mesh, &[&pose], &[&zeros], &[], &EditingOptions::default()).unwrap();
    assert!(max_distance(&none, mesh.positions()) < 1e-7, "weight 0 gives the rest shape");
    // Half way with two fixed vertices: they stay put.
    let half = vec![0.5; mesh.face_count()];
    let fixed = [(0, mesh.positions()[0]), (100, pose[100])];
    let blended = blend_poses(&mesh, &[&pose], &[&half], &fixed, &EditingOptions::default()).unwrap();
    assert_eq!(blended[0], mesh.positions()[0]);
    assert_eq!(blended[100], pose[100]);
    assert!(blend_poses(&mesh, &[&pose], &[&half[1..]], &[], &EditingOptions::default()).is_err());
}

#[test]
fn a_prepared_editor_re_solves_to_the_one_shot_result() {
    let mesh = spot();
    let options = EditingOptions::default();
    let mut editor = PoissonEditor::new(&mesh, &options).unwrap();
    let fixed = [(0usize, mesh.positions()[0])];
    for step in 0..4 {
        // A growing stretch, as an interactive drag would make.
        let s = 1.0 + 0.05 * step as f64;
        let pose: Vec<Vector3<f64>> = mesh.positions().iter().map(|p| Vector3::new(p.x * s, p.y, p.z / s)).collect();
        let targets = full_jacobians(&mesh, &pose).unwrap();
        let again = editor.solve(&mesh, &targets, &fixed).unwrap();
        let once = poisson_editing(&mesh, &targets, &fixed, &options).unwrap();
        let d = max_distance(&again, &once);
        assert!(d < 1e-7, "step {step}: re-solve differs from the one-shot solve by {d}");
    }
    // One fixed set over the drag: one factorization.
    assert_eq!(editor.factorizations(), 1);
    // Closed editing (no fixed vertices) keeps the centroid in both paths.
    let targets = vec![Matrix3::identity(); mesh.face_count()];
    let again = editor.solve(&mesh, &targets, &[]).unwrap();
    assert!(max_distance(&again, mesh.positions()) < 1e-6);
    assert!(editor.solve(&mesh, &targets[1..], &[]).is_err());
}

#[test]
fn the_factored_and_the_multigrid_editor_agree_pinned_and_closed() {
    let mesh = spot();
    let direct = EditingOptions { solver: LinearSolver::Direct, ..EditingOptions::default() };
    let multigrid = EditingOptions { solver: LinearSolver::Multigrid, ..EditingOptions::default() };
    let (mut factored, mut iterative) = (PoissonEditor::new(&mesh, &direct).unwrap(), PoissonEditor::new(&mesh, &multigrid).unwrap());
    let pose: Vec<Vector3<f64>> = mesh.positions().iter().map(|p| Vector3::new(p.x * 1.2 + 0.1 * p.y, p.y, p.z / 1.2)).collect();
    let targets = full_jacobians(&mesh, &pose).unwrap();
    let size = mesh.positions().iter().map(|p| p.norm()).fold(0.0, f64::max);
    let handles = [(0usize, pose[0]), (500, pose[500] + Vector3::new(0.0, 0.05, 0.0))];
    for fixed in [&handles[..], &[]] {
        let a = factored.solve(&mesh, &targets, fixed).unwrap();
        let b = iterative.solve(&mesh, &targets, fixed).unwrap();
        let d = max_distance(&a, &b) / size;
        // Measured: 1.7e-11 with handles, 5.2e-12 closed (CG to 1e-10).
        assert!(d < 3.5e-11, "{} fixed: the two solvers differ by {d:.1e} of the size", fixed.len());
        for &(v, p) in fixed {
            assert_eq!(a[v], p, "a handle moved");
        }
    }
    // With handles, then closed (vertex 0 pinned internally): the second set
    // frees vertex 500, a border on the first factor.
    assert_eq!((factored.factorizations(), iterative.factorizations()), (1, 0));
}

#[test]
fn a_component_without_fixed_vertices_keeps_its_area_weighted_centroid() {
    // A planar grid spaced unevenly (x², y^1.5: vertex areas vary, so the
    // area-weighted centroid c is not the vertex mean) asked to double in size
    // (J_f = 2I) has the exact minimizer Y = 2(X − c) + c + t; the documented
    // centroid rule fixes t = 0. Alone (the closed solve) and beside a second
    // component that holds fixed vertices (the first floats), by both solvers.
    let grid = generate::grid_quads(6, 4);
    let uneven: Vec<Vector3<f64>> = grid.positions().iter().map(|p| Vector3::new(p.x * p.x, p.y.powf(1.5), 0.0)).collect();
    let alone = PolyMesh::new(uneven.clone(), &common::faces_of(&grid)).unwrap();
    let anchor = generate::grid_quads(3, 3);
    let n = alone.vertex_count();
    let both = common::union(&alone, &anchor, Vector3::new(5.0, 0.0, 0.0));
    let areas = dec::vertex_areas(&alone);
    let centroid = uneven.iter().zip(&areas).map(|(p, a)| p * *a).sum::<Vector3<f64>>() / areas.iter().sum::<f64>();
    let mean = uneven.iter().sum::<Vector3<f64>>() / n as f64;
    assert!((centroid - mean).norm() > 0.05, "the test needs the two centroids apart");
    let expected: Vec<Vector3<f64>> = uneven.iter().map(|p| (p - centroid) * 2.0 + centroid).collect();
    // Measured: 6e-15 factored; 3e-15 closed and 1.0e-10 pinned by CG (tolerance 1e-10).
    for (solver, bound) in [(LinearSolver::Direct, 2e-14), (LinearSolver::Multigrid, 3e-10)] {
        let options = EditingOptions { solver, ..EditingOptions::default() };
        let closed = poisson_editing(&alone, &vec![Matrix3::identity() * 2.0; alone.face_count()], &[], &options).unwrap();
        let error = max_distance(&closed, &expected);
        assert!(error < bound, "{solver:?}, alone: off the doubled grid about its centroid by {error:.1e}");
        let mut targets = vec![Matrix3::identity() * 2.0; alone.face_count()];
        targets.extend(vec![Matrix3::identity(); anchor.face_count()]);
        let fixed: Vec<(usize, Vector3<f64>)> = [0, 3, 12, 15].iter().map(|&v| (n + v, both.positions()[n + v])).collect();
        let pinned = poisson_editing(&both, &targets, &fixed, &options).unwrap();
        let error = max_distance(&pinned[..n], &expected);
        assert!(error < bound, "{solver:?}, floating beside a fixed component: off by {error:.1e}");
        assert!(max_distance(&pinned[n..], &both.positions()[n..]) < bound, "{solver:?}: the fixed component moved");
    }
}
