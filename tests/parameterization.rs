//! Parameterization (§6.1 Eq. 22, §7.2, Figs. 7 and 10): Tutte, ARAP, spectral conformal and projected Newton on disk-like polygon meshes.

use polyddg::apps::parameterization::{
    arap, distortion, flipped_faces, mean_conformal_distortion, mean_distortion, minimize_distortion, require_disk, spectral_conformal,
    tutte, ArapOptions, DistortionEnergy, NewtonOptions, Parameterization, SpectralOptions,
};
use polyddg::solve::LinearSolver;
use polyddg::{generate, read_obj, PolyMesh};

fn shared(name: &str) -> PolyMesh {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes");
    read_obj(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap()
}

/// A quad mesh of a disk-like region: the cube sphere with a cap cut off.
fn cut_cube_sphere() -> PolyMesh {
    let sphere = generate::cube_sphere(16);
    let keep: Vec<bool> =
        sphere.faces().map(|f| f.iter().map(|&v| sphere.positions()[v as usize].z).sum::<f64>() / (f.len() as f64) < 0.6).collect();
    generate::keep_faces(&sphere, &keep).0
}

fn disks() -> Vec<(&'static str, PolyMesh)> {
    vec![("tetris.obj", shared("tetris.obj")), ("mountain.obj", shared("mountain.obj")), ("cut cube sphere (quads)", cut_cube_sphere())]
}

#[test]
fn non_disks_are_refused_with_their_topology() {
    let message = require_disk(&shared("suzanne-half.obj")).unwrap_err().to_string();
    assert!(message.contains("2 boundary loop(s)"), "{message}");
    let message = tutte(&generate::cube_sphere(4)).unwrap_err().to_string();
    assert!(message.contains("0 boundary loop(s)") && message.contains("genus 0"), "{message}");
    let torus = generate::torus(1.0, 0.3, 12, 8, generate::TorusTiling::Quads);
    assert!(arap(&torus, &ArapOptions::default()).unwrap_err().to_string().contains("genus 1"));
}

#[test]
fn tutte_embeddings_are_bijective_with_the_boundary_by_arc_length() {
    for (name, mesh) in disks() {
        let uv = tutte(&mesh).unwrap();
        assert!(flipped_faces(&mesh, &uv).is_empty(), "{name}: flipped faces {:?}", flipped_faces(&mesh, &uv));
        assert!(uv.iter().all(|u| u.norm() <= 1.0 + 1e-12), "{name}: inside the unit disk");
        // The boundary on the unit circle by arc length: the turn between
        // neighbours is 2π times their edge's share of the perimeter.
        let boundary = &mesh.topology().boundary_loops()[0];
        let p = mesh.positions();
        let edge = |i: usize| (p[boundary[(i + 1) % boundary.len()] as usize] - p[boundary[i] as usize]).norm();
        let perimeter: f64 = (0..boundary.len()).map(edge).sum();
        let worst = (0..boundary.len())
            .map(|i| {
                let (a, b) = (uv[boundary[i] as usize], uv[boundary[(i + 1) % boundary.len()] as usize]);
                assert!((a.norm() - 1.0).abs() < 1e-12, "{name}: boundary vertex off the circle");
                ((b.y * a.x - b.x * a.y).atan2(a.dot(&b)).abs() - std::f64::consts::TAU * edge(i) / perimeter).abs()
            })
            .fold(0.0, f64::max);
        assert!(worst < 1e-12, "{name}: a boundary edge's turn is off its share of the perimeter by {worst:.1e}");
    }
}

#[test]
fn arap_is_bijective_decreases_its_energy_and_converges() {
    for (name, mesh) in disks() {
        let result = arap(&mesh, &ArapOptions::default()).unwrap();
        let flipped = flipped_faces(&mesh, &result.uv);
        let d = distortion(&mesh, &result.uv).unwrap();
        let mean_area = d.iter().map(|x| x.area).sum::<f64>() / d.len() as f64;
        eprintln!(
            "{name}: ARAP {} iterations, energy {:.4e} → {:.4e}, |∇E|∞ {:.1e}, flipped {}, mean area distortion {mean_area:.3}",
            result.iterations,
            result.energies[0],
            result.energies.last().unwrap(),
            result.gradient_norm,
            flipped.len()
        );
        assert!(flipped.is_empty(), "{name}: flipped faces {flipped:?}");
        assert!(
            result.energies.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-12)),
            "{name}: energy must not increase: {:?}",
            result.energies
        );
        assert!(result.gradient_norm < 1e-4, "{name}: gradient {:.2e} after {} iterations", result.gradient_norm, result.iterations);
    }
}

#[test]
fn arap_on_a_planar_disk_is_an_isometry() {
    for mesh in [generate::grid_quads(12, 9), generate::grid_hexagons(8)] {
        let result = arap(&mesh, &ArapOptions { gradient_tolerance: 1e-9, ..Default::default() }).unwrap();
        let worst =
            distortion(&mesh, &result.uv).unwrap().iter().map(|d| (d.conformal - 1.0).abs().max((d.area - 1.0).abs())).fold(0.0, f64::max);
        eprintln!("planar disk: ARAP {} iterations, worst distortion |σ − 1| {worst:.1e}", result.iterations);
        assert!(worst < 1e-6, "distortion off 1 by {worst}");
    }
}

#[test]
fn distortion_of_an_affine_map_is_its_singular_values_on_every_polygon() {
    // uv = A (x, y) with A = Rot(0.7) diag(3, 0.5) Rot(−0.2): σ₁ = 3 and
    // σ₂ = 0.5 on every face, so σ₁/σ₂ = 6 and σ₁σ₂ = 1.5, on squares,
    // hexagons and non-convex zigzag quads alike.
    let rotation = |a: f64| nalgebra::Matrix2::new(a.cos(), -a.sin(), a.sin(), a.cos());
    let a = rotation(0.7) * nalgebra::Matrix2::new(3.0, 0.0, 0.0, 0.5) * rotation(-0.2);
    for (name, mesh) in
        [("quads", generate::grid_quads(6, 5)), ("hexagons", generate::grid_hexagons(5)), ("zigzag", generate::grid_zigzag(6, 6, 0.3))]
    {
        let uv: Vec<nalgebra::Vector2<f64>> = mesh.positions().iter().map(|p| a * nalgebra::Vector2::new(p.x, p.y)).collect();
        for (f, d) in distortion(&mesh, &uv).unwrap().iter().enumerate() {
            assert!((d.conformal - 6.0).abs() < 1e-12 && (d.area - 1.5).abs() < 1e-12, "{name}, face {f}: {d:?}");
        }
        assert!((mean_conformal_distortion(&mesh, &uv).unwrap() - 6.0).abs() < 1e-12, "{name}");
    }
}

/// Closed quad meshes opened by a hole (breadth-first faces around face 0).
fn opened(name: &str, mesh: &PolyMesh, fraction: f64) -> (String, PolyMesh) {
    let (cut, _, _) = generate::cut_hole(mesh, 0, (mesh.face_count() as f64 * fraction) as usize);
    require_disk(&cut).unwrap();
    (format!("{name} with a hole"), cut)
}

/// The stabilization λ counts in the Dirichlet energy but measures no area,
/// so a larger λ pulls the map off conformal on non-planar faces; the
/// accuracy report's λ table, and the default λ = 0.01, rest on it.
/// Measured mean σ₁/σ₂ − 1 on the cube sphere with a 20% hole: 1.13e-2,
/// 1.8e-3 and 4.3e-4 at λ = 1, 0.1 and 0.01.
#[test]
fn a_smaller_stabilization_keeps_the_map_more_conformal() {
    let (_, disk) = opened("cube sphere", &generate::cube_sphere(16), 0.2);
    let by = polyddg::experiments::conformal_distortion_by_lambda(&disk, &[1.0, 0.1, 0.01]).unwrap();
    eprintln!("mean σ₁/σ₂ at λ = 1, 0.1, 0.01: {by:?}");
    let excess: Vec<f64> = by.iter().map(|q| q - 1.0).collect();
    assert!(excess[0] > 3.0 * excess[1] && excess[1] > 3.0 * excess[2] && excess[2] > 0.0, "{excess:?}");
    let default = spectral_conformal(&disk, &SpectralOptions::default()).unwrap();
    assert_eq!(by[2], mean_conformal_distortion(&disk, &default.uv).unwrap());
}

#[test]
fn spectral_conformal_is_conformal_within_one_percent_and_beats_triangulations() {
    // Fig. 10: the paper reports an area-weighted mean σ₁/σ₂ of 1.0014 on
    // Blub, against 1.0063 and 1.0085 for two triangulations.
    // Measured mean σ₁/σ₂ − 1: 4.3e-4, 1.6e-3, 1.3e-4.
    let cases = [
        (opened("cube sphere", &generate::cube_sphere(16), 0.2), 1e-3),
        (opened("spot", &shared("spot_quadrangulated.obj"), 0.05), 3.5e-3),
        (opened("hexagon sphere", &generate::hexagon_sphere(3), 0.05), 3e-4),
    ];
    for ((name, mesh), bound) in cases {
        let polygons = spectral_conformal(&mesh, &SpectralOptions::default()).unwrap();
        // The accuracy report's Fig. 10 table reads the same two numbers: the
        // polygon map's, measured here too, and its fan triangulation's.
        let (qc, qc_triangles) = polyddg::experiments::fig10_conformal_distortion(&mesh).unwrap();
        assert_eq!(qc, mean_conformal_distortion(&mesh, &polygons.uv).unwrap(), "{name}");
        let area: f64 = distortion(&mesh, &polygons.uv).unwrap().iter().zip(polyddg::dec::face_areas(&mesh)).map(|(d, a)| d.area * a).sum();
        eprintln!(
            "{name}: spectral conformal σ = {:.3e}, {} block iterations, {} CG iterations; mean QC {qc:.5} (fan triangulation {qc_triangles:.5}); area-weighted area distortion {area:.3}",
            polygons.eigenvalue, polygons.iterations, polygons.linear_iterations
        );
        assert!(flipped_faces(&mesh, &polygons.uv).is_empty(), "{name}: flipped faces");
        assert!(qc - 1.0 < bound, "{name}: mean quasi-conformal distortion {qc}");
        assert!(qc < qc_triangles, "{name}: polygons {qc} should beat the fan triangulation {qc_triangles}");
        // Multigrid CG reaches the same eigenpair as the factored solves (the map up to a rotation).
        let multigrid =
            spectral_conformal(&mesh, &SpectralOptions { solver: LinearSolver::Multigrid, ..SpectralOptions::default() }).unwrap();
        let qc_multigrid = mean_conformal_distortion(&mesh, &multigrid.uv).unwrap();
        let gap = (multigrid.eigenvalue - polygons.eigenvalue).abs() / polygons.eigenvalue;
        eprintln!(
            "{name}: multigrid σ gap {gap:.1e}, {} block iterations, {} CG; QC gap {:.1e}",
            multigrid.iterations,
            multigrid.linear_iterations,
            (qc_multigrid - qc).abs()
        );
        assert!(polygons.linear_iterations == 0 && multigrid.linear_iterations > 0);
        assert!(gap < 1e-9 && (qc_multigrid - qc).abs() < 1e-9, "{name}: σ gap {gap}, QC {qc_multigrid} against {qc}");
    }
    // A planar disk maps by a similarity, hexagons and concave zigzags included.
    for grid in [generate::grid_hexagons(6), generate::grid_zigzag(6, 5, 0.3)] {
        let map = spectral_conformal(&grid, &SpectralOptions::default()).unwrap();
        let qc = mean_conformal_distortion(&grid, &map.uv).unwrap();
        assert!((qc - 1.0).abs() < 1e-8, "planar: {qc}");
    }
}

#[test]
fn symmetric_dirichlet_newton_decreases_monotonically_and_converges() {
    let cases = vec![
        ("tetris.obj".to_string(), shared("tetris.obj")),
        ("cut cube sphere (quads)".to_string(), cut_cube_sphere()),
        opened("cube sphere", &generate::cube_sphere(12), 0.2),
    ];
    for (name, mesh) in cases {
        let result = minimize_distortion(&mesh, &NewtonOptions::default()).unwrap();
        eprintln!(
            "{name}: symmetric Dirichlet {} Newton iterations ({} CG), energy {:.4} → {:.6}, |∇E|∞ {:.1e}",
            result.iterations,
            result.linear_iterations,
            result.energies[0],
            result.energies.last().unwrap(),
            result.gradient_norm
        );
        assert!(
            result.iterations < 100 && result.gradient_norm < 1e-4,
            "{name}: {} iterations, gradient {}",
            result.iterations,
            result.gradient_norm
        );
        assert!(result.energies.windows(2).all(|w| w[1] < w[0]), "{name}: energy must decrease: {:?}", result.energies);
        assert!(flipped_faces(&mesh, &result.uv).is_empty(), "{name}: the line search must keep every face positive");
        // Unit-area mesh: Ψ ≥ 4 per unit area, with equality for an isometry.
        assert!(*result.energies.last().unwrap() >= 4.0 - 1e-9);
    }
}

#[test]
fn newton_pins_the_rotation_and_converges_quadratically() {
    // The energy is invariant under rotations of the plane. Unless one is
    // pinned, the exact Hessian is indefinite along the rotation near the
    // solution, every step falls back to the projected Hessian, and the tail
    // converges linearly: 45 steps on Spot through a small hole, 26 with the
    // pin (the last ones on the exact Hessian).
    let closed = shared("spot_quadrangulated.obj");
    let (spot, _, _) = generate::cut_hole(&closed, 0, closed.face_count() / 20);
    let result = minimize_distortion(&spot, &NewtonOptions::default()).unwrap();
    eprintln!(
        "Spot disk: {} Newton iterations, energy {:.10}, |∇E|∞ {:.1e}",
        result.iterations,
        result.energies.last().unwrap(),
        result.gradient_norm
    );
    assert!(result.iterations <= 32 && result.gradient_norm < 1e-4, "{} iterations, gradient {}", result.iterations, result.gradient_norm);
    // The pin is undone: from a given start, vertex 0 and the direction to
    // the vertex farthest from it stay where the start put them.
    let start = tutte(&spot).unwrap();
    let result = minimize_distortion(&spot, &NewtonOptions { initial: Some(start.clone()), ..Default::default() }).unwrap();
    let far = (0..start.len()).max_by(|&a, &b| (start[a] - start[0]).norm().total_cmp(&(start[b] - start[0]).norm())).unwrap();
    let angle = |uv: &[nalgebra::Vector2<f64>]| (uv[far].y - uv[0].y).atan2(uv[far].x - uv[0].x);
    assert!((result.uv[0] - start[0]).norm() < 1e-12 * start[far].norm(), "vertex 0 moved");
    assert!((angle(&result.uv) - angle(&start)).abs() < 1e-12, "turned by {}", angle(&result.uv) - angle(&start));
}

#[test]
fn newton_on_the_arap_energy_reaches_the_local_global_minimum() {
    let mesh = cut_cube_sphere();
    let local_global = arap(&mesh, &ArapOptions { gradient_tolerance: 1e-7, ..Default::default() }).unwrap();
    let newton =
        minimize_distortion(&mesh, &NewtonOptions { energy: DistortionEnergy::Arap, gradient_tolerance: 1e-7, ..Default::default() })
            .unwrap();
    let (a, b) = (*local_global.energies.last().unwrap(), *newton.energies.last().unwrap());
    eprintln!(
        "ARAP: local/global {} iterations → {a:.10}; projected Newton {} iterations → {b:.10}",
        local_global.iterations, newton.iterations
    );
    assert!((a - b).abs() < 1e-8 * a.max(1e-3), "{a} vs {b}");
}

#[test]
fn newton_on_the_mips_energy_lowers_the_conformal_distortion() {
    // MIPS is scale invariant (two vertices held); with the stabilization its
    // Newton iteration converges slowly, so we assert progress, not 1e-4.
    let mesh = cut_cube_sphere();
    let start = mean_conformal_distortion(&mesh, &tutte(&mesh).unwrap()).unwrap();
    let result = minimize_distortion(&mesh, &NewtonOptions { energy: DistortionEnergy::Conformal, ..Default::default() }).unwrap();
    let qc = mean_conformal_distortion(&mesh, &result.uv).unwrap();
    eprintln!("MIPS: {} Newton iterations, |∇E|∞ {:.1e}, mean QC {start:.4} (Tutte) → {qc:.5}", result.iterations, result.gradient_norm);
    assert!(result.energies.windows(2).all(|w| w[1] <= w[0]));
    assert!(qc < 1.02 && qc < start && flipped_faces(&mesh, &result.uv).is_empty());
}

#[test]
fn conformal_energy_is_positive_semi_definite_for_every_lambda() {
    // With the deformation-gradient area, E_D − 𝒜 is a sum of per-face
    // anti-conformal energies; the polygons' vector areas make it indefinite
    // for λ < 1 on hexagons (and are identical on quads).
    use polyddg::apps::parameterization::{conformal_energy_matrix, AreaTerm};
    let dense = |a: &polyddg::Csr| nalgebra::DMatrix::from_fn(a.rows(), a.cols(), |i, j| *a.get(i, j).unwrap_or(&0.0));
    for mesh in [generate::grid_hexagons(5), generate::grid_zigzag(5, 4, 0.3)] {
        for lambda in [0.01, 0.1, 1.0] {
            let m = dense(&conformal_energy_matrix(&mesh, lambda, AreaTerm::DeformationGradient).unwrap());
            let smallest = m.clone().symmetric_eigen().eigenvalues.min();
            assert!(smallest > -1e-12, "λ = {lambda}: smallest eigenvalue {smallest}");
        }
        let boundary = dense(&conformal_energy_matrix(&mesh, 0.1, AreaTerm::PolygonAreas).unwrap());
        assert!(boundary.symmetric_eigen().eigenvalues.min() < -1e-3);
    }
    let quads = generate::cut_hole(&generate::cube_sphere(6), 0, 20).0;
    let a = dense(&conformal_energy_matrix(&quads, 0.1, AreaTerm::DeformationGradient).unwrap());
    let b = dense(&conformal_energy_matrix(&quads, 0.1, AreaTerm::PolygonAreas).unwrap());
    assert!((a - b).amax() < 1e-12, "quads: the two area terms agree");
}

/// A triangulated grid with one interior vertex moved onto the opposite edge
/// of one of its triangles: that triangle has zero area, its neighbours do not.
fn grid_with_a_collapsed_triangle() -> (PolyMesh, usize) {
    let grid = generate::grid_triangles(8, 8);
    let boundary = grid.topology().boundary_vertices(grid.vertex_count());
    for (f, face) in grid.faces().enumerate().filter(|(_, face)| !boundary[face[0] as usize]) {
        let mut mesh = grid.clone();
        let mut positions = mesh.positions().to_vec();
        positions[face[0] as usize] = (positions[face[1] as usize] + positions[face[2] as usize]) / 2.0;
        mesh.set_positions(positions).unwrap();
        let degenerate: Vec<usize> =
            polyddg::dec::face_frames(&mesh).iter().enumerate().filter(|(_, x)| x.degenerate).map(|(g, _)| g).collect();
        if degenerate == [f] {
            return (mesh, f);
        }
    }
    unreachable!("some interior vertex collapses exactly one triangle")
}

#[test]
fn degenerate_rest_faces_are_skipped_in_distortion_and_energies() {
    let (mesh, collapsed) = grid_with_a_collapsed_triangle();
    let start = tutte(&mesh).unwrap();
    let per_face = distortion(&mesh, &start).unwrap();
    assert!(per_face[collapsed].conformal.is_nan() && per_face[collapsed].area.is_nan());
    let bad: Vec<(usize, f64, f64)> = per_face
        .iter()
        .enumerate()
        .filter(|(f, d)| *f != collapsed && !(d.conformal.is_finite() && d.area.is_finite()))
        .map(|(f, d)| (f, d.conformal, d.area))
        .collect();
    assert!(bad.is_empty(), "collapsed {collapsed}, not finite: {bad:?}");
    let mean = mean_distortion(&mesh, &start).unwrap();
    assert!(mean.mean.is_finite() && mean.mean >= 1.0 && mean.skipped_faces == 1, "{mean:?}");
    // The mean over the other faces, computed here.
    let areas = polyddg::dec::face_areas(&mesh);
    let (sum, weight) =
        per_face.iter().zip(&areas).filter(|(d, _)| !d.conformal.is_nan()).fold((0.0, 0.0), |(s, w), (d, a)| (s + d.conformal * a, w + a));
    assert!((mean.mean - sum / weight).abs() < 1e-14);
    for energy in [DistortionEnergy::SymmetricDirichlet, DistortionEnergy::Arap, DistortionEnergy::Conformal] {
        let result = minimize_distortion(&mesh, &NewtonOptions { energy, ..Default::default() }).unwrap();
        assert_eq!(result.skipped_faces, 1);
        assert!(
            result.energies.iter().all(|e| e.is_finite()) && result.energies.last() < result.energies.first(),
            "{energy:?}: {:?}",
            result.energies
        );
        let flipped: Vec<usize> = flipped_faces(&mesh, &result.uv).into_iter().filter(|&f| f != collapsed).collect();
        assert!(flipped.is_empty(), "{energy:?}: flipped {flipped:?}");
    }
    let result = arap(&mesh, &ArapOptions::default()).unwrap();
    assert!(result.skipped_faces == 1 && result.energies.iter().all(|e| e.is_finite()));
}

/// The factored path runs no CG and reaches the multigrid path's minimum (up
/// to its inexact solves); both converge.
fn assert_same_minimum(label: &str, direct: &Parameterization, multigrid: &Parameterization) {
    let (ed, em) = (*direct.energies.last().unwrap(), *multigrid.energies.last().unwrap());
    eprintln!(
        "{label}: direct {ed:.10} in {} iterations ({} CG), multigrid {em:.10} in {} iterations ({} CG)",
        direct.iterations, direct.linear_iterations, multigrid.iterations, multigrid.linear_iterations
    );
    assert_eq!(direct.linear_iterations, 0, "{label}");
    assert!(multigrid.linear_iterations > 0, "{label}");
    assert!(direct.gradient_norm < 1e-4 && multigrid.gradient_norm < 1e-4, "{label}");
    assert!((ed - em).abs() < 1e-6 * em, "{label}: energies {ed} and {em}");
}

/// The factored and the multigrid paths solve the same systems.
#[test]
fn direct_and_multigrid_solvers_reach_the_same_maps() {
    for (name, disk) in disks() {
        let arap_with = |solver| arap(&disk, &ArapOptions { solver, ..Default::default() }).unwrap();
        assert_same_minimum(&format!("{name}, ARAP"), &arap_with(LinearSolver::Direct), &arap_with(LinearSolver::Multigrid));
        if name == "mountain.obj" {
            continue; // 51k Newton unknowns: the other two disks cover the comparison in a fraction of the time
        }
        let newton_with = |solver| minimize_distortion(&disk, &NewtonOptions { solver, ..Default::default() }).unwrap();
        let label = format!("{name}, symmetric Dirichlet");
        assert_same_minimum(&label, &newton_with(LinearSolver::Direct), &newton_with(LinearSolver::Multigrid));
    }
}

/// The maps scale with the mesh, at any scale: areas of coordinates near
/// 1e±150 leave double range, and the maps are computed at unit scale.
#[test]
fn maps_scale_with_the_mesh_at_any_scale() {
    let mesh = cut_cube_sphere();
    let spectral = spectral_conformal(&mesh, &SpectralOptions::default()).unwrap().uv;
    let arap_uv = arap(&mesh, &ArapOptions::default()).unwrap().uv;
    let newton = minimize_distortion(&mesh, &NewtonOptions::default()).unwrap().uv;
    let disk = tutte(&mesh).unwrap();
    let spectral_distortion = mean_conformal_distortion(&mesh, &spectral).unwrap();
    for scale in [1e-300, 1e-150, 1e150, 1e300] {
        let mut scaled = mesh.clone();
        scaled.set_positions(mesh.positions().iter().map(|p| p * scale).collect()).unwrap();
        for (name, uv, reference) in [
            ("spectral", spectral_conformal(&scaled, &SpectralOptions::default()).map(|r| r.uv), &spectral),
            ("ARAP", arap(&scaled, &ArapOptions::default()).map(|r| r.uv), &arap_uv),
            ("Newton", minimize_distortion(&scaled, &NewtonOptions::default()).map(|r| r.uv), &newton),
            // The Tutte embedding is on the unit disk at every scale.
            ("Tutte", tutte(&scaled).map(|uv| uv.iter().map(|p| p * scale).collect()), &disk),
        ] {
            let uv = uv.unwrap_or_else(|e| panic!("{name} at scale {scale:e}: {e}"));
            if name == "spectral" {
                // Its distortion, measured on the scaled mesh, as on the unit one (measured within 2.9e-15).
                let measured = mean_conformal_distortion(&scaled, &uv).unwrap();
                eprintln!("mean σ₁/σ₂ at scale {scale:e}: {measured} against {spectral_distortion}");
                assert!(
                    (measured - spectral_distortion).abs() < 6e-15,
                    "scale {scale:e}: mean distortion {measured}, against {spectral_distortion}"
                );
            }
            // Each map is defined up to a rigid motion: their edge lengths are compared.
            let mut gap = 0.0f64;
            let mut longest = 0.0f64;
            for face in mesh.faces() {
                for (i, &a) in face.iter().enumerate() {
                    let b = face[(i + 1) % face.len()] as usize;
                    let length = (reference[a as usize] - reference[b]).norm();
                    gap = gap.max(((uv[a as usize] / scale - uv[b] / scale).norm() - length).abs());
                    longest = longest.max(length);
                }
            }
            eprintln!("{name} at scale {scale:e}: edge lengths differ by {:.1e} of the longest", gap / longest);
            // Measured: spectral 2.4e-12 to 3.1e-12, ARAP 4.1e-14 to 1.2e-13, Newton 6.7e-15 to 1.9e-14, Tutte 1.7e-15 to 1.4e-14.
            let bound = match name {
                "spectral" => 1e-11,
                "ARAP" => 5e-13,
                _ => 5e-14,
            };
            assert!(gap < bound * longest, "{name} at scale {scale:e}: edge lengths differ by {:e} of the longest", gap / longest);
        }
    }
}
