//! Every application on meshes as they come: isolated vertices, extra
//! components, collapsed and zero-area faces, cancelling normals, flipped
//! faces, non-manifold edges and vertices, slivers and duplicated vertices,
//! generated here and loaded from real files (`meshes/messy/`). Each entry
//! point must return values that are finite wherever they are defined, `NaN`
//! exactly where the documentation says, and the same values as on the
//! clean mesh where the defect is far away.

mod common;

use common::{faces_of, union};
use nalgebra::{Matrix3, Vector3};
use polyddg::apps::direction_field::{smoothest_direction_field, DirectionFieldOptions};
use polyddg::apps::editing::{poisson_editing, EditingOptions};
use polyddg::apps::geodesic::{geodesic_distance, GeodesicOptions, GeodesicSolver};
use polyddg::apps::{contours, curvature, interpolation, parameterization, poisson};
use polyddg::dec::{self, NormalSource};
use polyddg::generate::{cube_sphere, fan_triangulate, grid_quads};
use polyddg::mesh::CleanOptions;
use polyddg::solve::PcgOptions;
use polyddg::vector::{covariant_derivative, Connection};
use polyddg::{shape, PolyMesh};

/// A bent, non-planar quad grid on [0, 1]² (a disk).
fn bent_grid(n: usize) -> PolyMesh {
    let flat = grid_quads(n, n);
    let bent = flat.positions().iter().map(|p| Vector3::new(p.x, p.y, 0.3 * (2.0 * p.x).sin() * (1.0 + p.y * p.y))).collect();
    with_positions(&flat, bent)
}

fn with_positions(mesh: &PolyMesh, positions: Vec<Vector3<f64>>) -> PolyMesh {
    PolyMesh::new(positions, &faces_of(mesh)).unwrap()
}

/// Which elements a defect leaves undefined.
struct Undefined {
    /// Vertices in no face.
    isolated: Vec<bool>,
    /// Vertices whose faces are all degenerate.
    without_area: Vec<bool>,
    /// Degenerate faces.
    degenerate_faces: Vec<bool>,
}

impl Undefined {
    fn of(mesh: &PolyMesh) -> Self {
        let frames = dec::face_frames(mesh);
        let (_, sources) = dec::vertex_normals_with_sources(mesh, &frames);
        Self {
            isolated: sources.iter().map(|s| *s == NormalSource::Isolated).collect(),
            without_area: sources.iter().map(|s| !s.has_area()).collect(),
            degenerate_faces: frames.iter().map(|f| f.degenerate).collect(),
        }
    }
}

/// Asserts that `values` (`width` per element) are NaN exactly where
/// `undefined` holds and finite elsewhere.
fn assert_nan_exactly(what: &str, values: &[f64], width: usize, undefined: &[bool]) {
    assert_eq!(values.len(), width * undefined.len(), "{what}: length");
    for (i, (chunk, &u)) in values.chunks_exact(width).zip(undefined).enumerate() {
        if u {
            assert!(chunk.iter().all(|x| x.is_nan()), "{what}: element {i} should be NaN, is {chunk:?}");
        } else {
            assert!(chunk.iter().all(|x| x.is_finite()), "{what}: element {i} should be finite, is {chunk:?}");
        }
    }
}

fn flat3(v: &[Vector3<f64>]) -> Vec<f64> {
    v.iter().flat_map(|p| [p.x, p.y, p.z]).collect()
}

/// The first vertex of the largest face-connected component.
fn vertex_in_largest_component(mesh: &PolyMesh) -> usize {
    let split = mesh.components();
    let largest = split.parts().iter().max_by_key(|c| c.vertices.len()).unwrap();
    largest.vertices[0] as usize
}

/// Runs every entry point and checks finiteness and NaN placement.
fn check_every_entry_point(name: &str, mesh: &PolyMesh) {
    let u = Undefined::of(mesh);
    let nv = mesh.vertex_count();
    let normals = dec::vertex_normals(mesh);
    assert_nan_exactly(&format!("{name}: normals"), &flat3(&normals), 3, &u.isolated);
    for (v, n) in normals.iter().enumerate().filter(|(v, _)| !u.isolated[*v]) {
        assert!((n.norm() - 1.0).abs() < 1e-12, "{name}: normal {v} has length {}", n.norm());
    }
    let h = curvature::mean_curvature(mesh, 1.0).unwrap_or_else(|e| panic!("{name}: step 1: {e}"));
    assert_nan_exactly(&format!("{name}: mean curvature"), &h, 1, &u.without_area);
    let connection = Connection::levi_civita(mesh).unwrap_or_else(|e| panic!("{name}: step 2: {e}"));
    let faces = shape::face_curvatures(mesh, &connection);
    let face_mean: Vec<f64> = faces.iter().map(|k| k.mean).collect();
    assert_nan_exactly(&format!("{name}: face curvature"), &face_mean, 1, &u.degenerate_faces);
    let vertex = shape::vertex_curvatures(mesh, &connection).unwrap_or_else(|e| panic!("{name}: step 3: {e}"));
    let k1: Vec<f64> = vertex.iter().map(|k| k.principal[0]).collect();
    assert_nan_exactly(&format!("{name}: principal curvature"), &k1, 1, &u.without_area);
    let tangent: Vec<_> = (0..nv).map(|v| nalgebra::Vector2::new(1.0 + v as f64 * 1e-3, 0.5)).collect();
    let derivative = covariant_derivative(mesh, &connection, &tangent).unwrap_or_else(|e| panic!("{name}: step 4: {e}"));
    let derivative: Vec<f64> = derivative.iter().flat_map(|m| m.iter().copied().collect::<Vec<_>>()).collect();
    assert_nan_exactly(&format!("{name}: covariant derivative"), &derivative, 4, &u.degenerate_faces);

    // Fields: unconstrained (every component by its eigenvector) and through
    // one constraint in the largest component.
    let free = smoothest_direction_field(mesh, &DirectionFieldOptions { degree: 4, ..Default::default() })
        .unwrap_or_else(|e| panic!("{name}: step 5: {e}"));
    assert_nan_exactly(&format!("{name}: smoothest field"), &flat3(&free.directions), 3, &u.isolated);
    let anchor = vertex_in_largest_component(mesh);
    let tangent = connection.vertex_frames[anchor].column(0).into_owned();
    let constrained =
        smoothest_direction_field(mesh, &DirectionFieldOptions { degree: 4, constraints: vec![(anchor, tangent)], ..Default::default() })
            .unwrap_or_else(|e| panic!("{name}: step 6: {e}"));
    assert_nan_exactly(&format!("{name}: constrained field"), &flat3(&constrained.directions), 3, &u.isolated);
    assert!(free.singularities.iter().chain(&constrained.singularities).all(|s| s.face < mesh.face_count()));

    // Geodesics from the anchor: +∞ on other components, NaN off the surface.
    let distance = geodesic_distance(mesh, &[anchor], &GeodesicOptions::default()).unwrap_or_else(|e| panic!("{name}: step 7: {e}"));
    let split = mesh.components();
    let home = split.slot(anchor).expect("anchor on a face").0;
    for (v, d) in distance.iter().enumerate() {
        match split.slot(v) {
            None => assert!(d.is_nan(), "{name}: distance at isolated vertex {v} is {d}"),
            Some((p, _)) if p == home => assert!(d.is_finite() && *d >= -1e-9, "{name}: distance at {v} is {d}"),
            Some(_) => assert_eq!(*d, f64::INFINITY, "{name}: distance at {v} on another component"),
        }
    }
    // A kept solver answers its second query (factored, or iterative where a
    // pivot is at rounding level) as the one-off solve does.
    let mut kept = GeodesicSolver::new(mesh, &GeodesicOptions::default()).unwrap();
    kept.distance(mesh, &[anchor]).unwrap_or_else(|e| panic!("{name}: step 7, first query: {e}"));
    let again = kept.distance(mesh, &[anchor]).unwrap_or_else(|e| panic!("{name}: step 7, second query: {e}"));
    let largest = distance.iter().filter(|d| d.is_finite()).fold(0.0f64, |m, d| m.max(d.abs()));
    for (v, (a, d)) in again.iter().zip(&distance).enumerate() {
        let same =
            if d.is_finite() { (a - d).abs() <= 1e-5 * largest.max(1e-300) } else { a.is_nan() == d.is_nan() && (a.is_nan() || a == d) };
        assert!(same, "{name}: vertex {v}: second query {a}, one-off {d}");
    }
    assert_eq!(distance[anchor], 0.0);

    // Poisson without boundary values: zero mean per component.
    let rhs: Vec<f64> = mesh.positions().iter().zip(dec::vertex_areas(mesh)).map(|(p, a)| p.x * a).collect();
    let solution = poisson::solve_poisson(mesh, &rhs, &[], 1.0, &PcgOptions::default()).unwrap_or_else(|e| panic!("{name}: step 9: {e}"));
    assert_nan_exactly(&format!("{name}: Poisson"), &solution.x, 1, &u.isolated);
    let scalars = interpolation::interpolate_scalars(mesh, &[(anchor, 2.0)], 1.0).unwrap_or_else(|e| panic!("{name}: step 10: {e}"));
    for (v, x) in scalars.iter().enumerate() {
        let on_home = split.slot(v).is_some_and(|(p, _)| p == home);
        assert!(if on_home { (x - 2.0).abs() < 1e-6 } else { x.is_nan() }, "{name}: interpolated {x} at {v}");
    }
    let vectors = interpolation::interpolate_vectors(mesh, &[(anchor, tangent)], 1.0).unwrap_or_else(|e| panic!("{name}: step 11: {e}"));
    for (v, x) in vectors.iter().enumerate() {
        let on_home = split.slot(v).is_some_and(|(p, _)| p == home);
        assert_eq!(x.iter().all(|c| c.is_finite()), on_home, "{name}: interpolated vector {x:?} at {v}");
    }

    // Editing with the identity targets and nothing fixed reproduces the
    // rest shape, every component and vertex in place.
    let identity = vec![Matrix3::identity(); mesh.face_count()];
    let edited = poisson_editing(mesh, &identity, &[], &EditingOptions::default()).unwrap_or_else(|e| panic!("{name}: step 12: {e}"));
    let extent = mesh.mean_edge_length();
    for (v, (p, q)) in edited.iter().zip(mesh.positions()).enumerate() {
        assert!((p - q).norm() < 1e-5 * extent.max(1.0), "{name}: edited vertex {v} moved by {}", (p - q).norm());
    }

    let lines = contours::contours(mesh, &Vector3::new(3.0, 2.0, 5.0), 0.0).unwrap_or_else(|e| panic!("{name}: step 13: {e}"));
    for s in lines.suggestive.iter().chain(&lines.silhouette) {
        assert!(s.iter().all(|p| p.iter().all(|c| c.is_finite())), "{name}: contour segment {s:?}");
    }
}

/// The defect classes, generated.
fn defect_meshes() -> Vec<(&'static str, PolyMesh)> {
    let grid = bent_grid(12);
    let n = grid.vertex_count();
    let mut out = Vec::new();

    // Unreferenced vertices (a file with extra `v` lines).
    let mut positions = grid.positions().to_vec();
    positions.extend([Vector3::new(5.0, 5.0, 5.0), Vector3::new(0.5, 0.5, 0.0), Vector3::new(-1.0, 0.0, 0.0)]);
    out.push(("isolated vertices", PolyMesh::new(positions, &faces_of(&grid)).unwrap()));

    // Several components: a closed one beside the disk.
    out.push(("several components", union(&grid, &cube_sphere(3), Vector3::new(4.0, 0.0, 0.0))));

    // Collapsed triangles: an interior edge of a triangulation shrunk to a point.
    let triangles = fan_triangulate(&grid);
    let edge = triangles.topology().edges().iter().find(|&&[a, b]| a as usize == 5 * 13 + 6 && b as usize == 5 * 13 + 7).copied().unwrap();
    let mut positions = triangles.positions().to_vec();
    positions[edge[1] as usize] = positions[edge[0] as usize];
    out.push(("collapsed triangles", PolyMesh::new(positions, &faces_of(&triangles)).unwrap()));

    // A vertex whose only face has zero area (collinear with a boundary edge).
    let mut positions = grid.positions().to_vec();
    let (a, b) = (0usize, 1usize);
    positions.push((positions[a] + positions[b]) / 2.0);
    let mut faces = faces_of(&grid);
    faces.push(vec![b, a, n]);
    out.push(("vertex with only a zero-area face", PolyMesh::new(positions, &faces).unwrap()));

    // Collapsed quads: four quads of a closed mesh shrunk to their centroids
    // (zero area, coincident corners; the demo's messy scan).
    let sphere = cube_sphere(12);
    let mut positions = sphere.positions().to_vec();
    for k in 0..4 {
        let corners = sphere.face(37 + 131 * k).to_vec();
        let centroid = corners.iter().map(|&v| positions[v as usize]).sum::<Vector3<f64>>() / 4.0;
        for v in corners {
            positions[v as usize] = centroid;
        }
    }
    out.push(("collapsed quads", PolyMesh::new(positions, &faces_of(&sphere)).unwrap()));

    // Cancelling normals: a double-sided triangle beside the disk.
    let mut positions = grid.positions().to_vec();
    positions.extend([Vector3::new(3.0, 0.0, 0.0), Vector3::new(4.0, 0.0, 0.0), Vector3::new(3.0, 1.0, 0.2)]);
    let mut faces = faces_of(&grid);
    faces.extend([vec![n, n + 1, n + 2], vec![n, n + 2, n + 1]]);
    out.push(("cancelling normals", PolyMesh::new(positions, &faces).unwrap()));

    // A flipped face.
    let mut faces = faces_of(&grid);
    faces[40].reverse();
    out.push(("flipped face", PolyMesh::new(grid.positions().to_vec(), &faces).unwrap()));

    // A non-manifold edge: a fin on an interior edge.
    let mut positions = grid.positions().to_vec();
    let [p, q] = grid.topology().edges()[100];
    positions.push((positions[p as usize] + positions[q as usize]) / 2.0 + Vector3::new(0.0, 0.0, 0.2));
    let mut faces = faces_of(&grid);
    faces.push(vec![p as usize, q as usize, n]);
    out.push(("non-manifold edge", PolyMesh::new(positions, &faces).unwrap()));

    // A non-manifold vertex: a second disk touching the first at a corner.
    let second = union(&grid, &grid, Vector3::new(1.0, 1.0, 0.3));
    let mut faces = faces_of(&second);
    let corner = n; // the second disk's vertex at (0, 0), moved onto the first's (1, 1).
    for face in &mut faces {
        face.iter_mut().filter(|v| **v == corner).for_each(|v| *v = n - 1);
    }
    out.push(("non-manifold vertex", PolyMesh::new(second.positions().to_vec(), &faces).unwrap()));

    // A sliver: a triangle of area ratio 1e-4. (The unconstrained field's
    // eigen-solve stops with a non-convergence error from about 1e-5 down.)
    let mut positions = grid.positions().to_vec();
    positions.push((positions[a] + positions[b]) / 2.0 + Vector3::new(0.0, -1e-4, 0.0));
    let mut faces = faces_of(&grid);
    faces.push(vec![b, a, n]);
    out.push(("sliver", PolyMesh::new(positions, &faces).unwrap()));
    out
}

fn real_file(name: &str) -> PolyMesh {
    let path = common::shared_mesh_dir().join("messy").join(name);
    polyddg::read_obj(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

#[test]
fn every_entry_point_works_on_each_defect_class() {
    for (name, mesh) in defect_meshes() {
        check_every_entry_point(name, &mesh);
    }
}

#[test]
fn every_entry_point_works_on_real_messy_files() {
    // plane.obj (368 components, isolated vertices) runs in release only: a
    // debug build spends a minute on it.
    let heavy = !cfg!(debug_assertions);
    for name in ["prout.obj", "torus3_in.obj", "nonoriented_edge.obj", "nonmanifold_edge.obj", "plane.obj"] {
        if name == "plane.obj" && !heavy {
            continue;
        }
        check_every_entry_point(name, &real_file(name));
    }
}

#[test]
fn the_defects_were_built_as_intended() {
    let meshes = defect_meshes();
    let get = |name: &str| meshes.iter().find(|(n, _)| *n == name).map(|(_, m)| m.diagnostics()).unwrap();
    assert_eq!(get("isolated vertices").isolated_vertices.count, 3);
    assert_eq!(get("several components").face_components, 2);
    assert_eq!(get("collapsed triangles").degenerate_faces.count, 2);
    let zero = get("vertex with only a zero-area face");
    assert_eq!((zero.degenerate_faces.count, zero.vertices_without_area.count), (1, 1));
    assert_eq!(get("cancelling normals").vertices_without_normal.count, 3);
    assert_eq!(get("flipped face").inconsistently_oriented_edges.count, 4);
    assert_eq!(get("non-manifold edge").non_manifold_edges.count, 1);
    assert_eq!(get("non-manifold vertex").non_manifold_vertices.count, 1);
    assert_eq!(get("sliver").degenerate_faces.count, 0);
    let real = real_file("nonoriented_edge.obj").diagnostics();
    assert!(real.vertices_without_normal.count >= 1, "{real}");
    let plane = real_file("plane.obj").diagnostics();
    assert_eq!((plane.isolated_vertices.count, plane.face_components), (39, 368 - 39));
}

/// The grid's vertices inside `mesh` (they come first in every generated case).
fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max) / scale
}

#[test]
fn a_defect_elsewhere_changes_nothing_on_the_clean_part() {
    let grid = bent_grid(12);
    let n = grid.vertex_count();
    let reference_h = curvature::mean_curvature(&grid, 1.0).unwrap();
    let reference_d = geodesic_distance(&grid, &[7], &GeodesicOptions::default()).unwrap();
    let rhs: Vec<f64> = grid.positions().iter().zip(dec::vertex_areas(&grid)).map(|(p, a)| p.x * a).collect();
    let reference_p = poisson::solve_poisson(&grid, &rhs, &[], 1.0, &PcgOptions::default()).unwrap().x;
    let reference_f = smoothest_direction_field(&grid, &DirectionFieldOptions { degree: 4, ..Default::default() }).unwrap();
    for (name, mesh) in
        defect_meshes().into_iter().filter(|(n, _)| ["isolated vertices", "several components", "cancelling normals"].contains(n))
    {
        let h = curvature::mean_curvature(&mesh, 1.0).unwrap();
        assert_eq!(&h[..n], &reference_h[..], "{name}: mean curvature");
        let d = geodesic_distance(&mesh, &[7], &GeodesicOptions::default()).unwrap();
        assert!(
            relative_difference(&d[..n], &reference_d) < 1e-8,
            "{name}: distance differs by {}",
            relative_difference(&d[..n], &reference_d)
        );
        let mut padded = rhs.clone();
        padded.resize(mesh.vertex_count(), 0.0);
        let p = poisson::solve_poisson(&mesh, &padded, &[], 1.0, &PcgOptions::default()).unwrap().x;
        assert!(
            relative_difference(&p[..n], &reference_p) < 1e-7,
            "{name}: Poisson differs by {}",
            relative_difference(&p[..n], &reference_p)
        );
        // The smoothest field is unique up to one rotation: the same
        // singularities, and |⟨u, u_ref⟩| = |u| |u_ref| in the M inner product.
        let f = smoothest_direction_field(&mesh, &DirectionFieldOptions { degree: 4, ..Default::default() }).unwrap();
        let faces: Vec<usize> = f.singularities.iter().map(|s| s.face).filter(|&s| s < grid.face_count()).collect();
        assert_eq!(faces, reference_f.singularities.iter().map(|s| s.face).collect::<Vec<_>>(), "{name}: singularities");
        let areas = dec::vertex_areas(&grid);
        let (mut re, mut im, mut a, mut b) = (0.0, 0.0, 0.0, 0.0);
        for (v, area) in areas.iter().enumerate() {
            let (u, r) = (f.power[v], reference_f.power[v]);
            re += area * (u.x * r.x + u.y * r.y);
            im += area * (u.y * r.x - u.x * r.y);
            a += area * u.norm_squared();
            b += area * r.norm_squared();
        }
        let alignment = (re * re + im * im).sqrt() / (a * b).sqrt();
        assert!(alignment > 1.0 - 1e-6, "{name}: fields agree to {alignment}");
    }
    // A collapsed edge changes mean curvature only within two rings of it:
    // against the cleaned mesh (the pair merged, the two collapsed faces gone).
    let meshes = defect_meshes();
    let collapsed = &meshes.iter().find(|(n, _)| *n == "collapsed triangles").unwrap().1;
    let cleaned = collapsed.cleaned(&CleanOptions { merge_vertices: Some(0.0), ..Default::default() }).unwrap();
    assert_eq!((cleaned.merged_vertices, cleaned.removed_faces), (1, 2));
    let before = curvature::mean_curvature(collapsed, 1.0).unwrap();
    let after = curvature::mean_curvature(&cleaned.mesh, 1.0).unwrap();
    let (_, sources) = dec::vertex_normals_with_sources(collapsed, &dec::face_frames(collapsed));
    let degenerate: Vec<usize> = dec::face_frames(collapsed).iter().enumerate().filter(|(_, f)| f.degenerate).map(|(f, _)| f).collect();
    let mut near = vec![false; collapsed.vertex_count()];
    for &f in &degenerate {
        for &v in collapsed.face(f) {
            for g in collapsed.topology().vertex_faces(v as usize) {
                collapsed.face(g).iter().for_each(|&w| near[w as usize] = true);
            }
        }
    }
    let mut compared = 0;
    for v in (0..collapsed.vertex_count()).filter(|&v| !near[v] && sources[v].has_area()) {
        let w = cleaned.vertex_map[v] as usize;
        assert!((before[v] - after[w]).abs() <= 1e-12 * before[v].abs().max(1.0), "vertex {v}: {} against {}", before[v], after[w]);
        compared += 1;
    }
    assert!(compared > collapsed.vertex_count() - 20, "compared {compared}");
}

#[test]
fn cleaning_repairs_what_it_is_asked_to() {
    // A seam of duplicated vertices (the grid cut along x = 0.5) merges back.
    let grid = bent_grid(8);
    let mut positions = grid.positions().to_vec();
    let mut faces = faces_of(&grid);
    let mut copy = std::collections::HashMap::new();
    for face in faces.iter_mut().filter(|f| f.iter().all(|&v| grid.positions()[v].x >= 0.5 - 1e-12)) {
        for v in face.iter_mut().filter(|v| (grid.positions()[**v].x - 0.5).abs() < 1e-12) {
            *v = *copy.entry(*v).or_insert_with(|| {
                positions.push(positions[*v] + Vector3::new(1e-9, 0.0, 0.0));
                positions.len() - 1
            });
        }
    }
    faces[3].reverse();
    positions.push(Vector3::new(9.0, 9.0, 9.0));
    let messy = PolyMesh::new(positions, &faces).unwrap();
    let d = messy.diagnostics();
    assert!(d.face_components == 2 && d.inconsistently_oriented_edges.count > 0 && d.isolated_vertices.count == 1, "{d}");
    let c = messy.cleaned(&CleanOptions { merge_vertices: Some(1e-6), ..Default::default() }).unwrap();
    let clean = c.mesh.diagnostics();
    assert!(clean.is_manifold() && clean.boundary_loops == 1, "{clean}");
    assert_eq!((c.mesh.vertex_count(), c.mesh.face_count()), (grid.vertex_count(), grid.face_count()));
    assert_eq!((c.merged_vertices, c.removed_vertices, c.flipped_faces), (9, 1, 1));
    assert_eq!(c.vertex_map[messy.vertex_count() - 1], u32::MAX);
    // The repaired mesh has the grid's curvature at every vertex.
    let h = curvature::mean_curvature(&c.mesh, 1.0).unwrap();
    let reference = curvature::mean_curvature(&grid, 1.0).unwrap();
    for (v, reference) in reference.iter().enumerate() {
        let w = c.vertex_map[v] as usize;
        assert!((h[w] - reference).abs() < 1e-6 * reference.abs().max(1.0), "vertex {v}: {} against {reference}", h[w]);
    }
    // Without merging, the seam stays; a closed mesh turned inside out is turned back.
    let kept = messy.cleaned(&CleanOptions { merge_vertices: None, ..Default::default() }).unwrap();
    assert_eq!(kept.mesh.diagnostics().face_components, 2);
    let sphere = cube_sphere(3);
    let inverted = PolyMesh::new(
        sphere.positions().to_vec(),
        &faces_of(&sphere)
            .into_iter()
            .map(|mut f| {
                f.reverse();
                f
            })
            .collect::<Vec<_>>(),
    )
    .unwrap();
    let turned = inverted.cleaned(&CleanOptions::default()).unwrap();
    assert_eq!(turned.flipped_faces, sphere.face_count());
    assert!(curvature::mean_curvature(&turned.mesh, 1.0).unwrap().iter().all(|&h| h > 0.0));
    // The real files: unreferenced vertices go, orientation agrees where it can.
    let plane = real_file("plane.obj").cleaned(&CleanOptions::default()).unwrap();
    let d = plane.mesh.diagnostics();
    assert_eq!(d.isolated_vertices.count, 0, "{d}");
    let torus = real_file("torus3_in.obj").cleaned(&CleanOptions::default()).unwrap();
    assert_eq!(torus.mesh.diagnostics().inconsistently_oriented_edges.count, 0);
}

#[test]
fn parameterizations_skip_what_has_no_value() {
    let meshes = defect_meshes();
    for name in ["isolated vertices", "vertex with only a zero-area face", "sliver"] {
        let mesh = &meshes.iter().find(|(n, _)| *n == name).unwrap().1;
        let u = Undefined::of(mesh);
        let flat2 = |uv: &[nalgebra::Vector2<f64>]| uv.iter().flat_map(|p| [p.x, p.y]).collect::<Vec<_>>();
        let tutte = parameterization::tutte(mesh).unwrap_or_else(|e| panic!("{name}: Tutte: {e}"));
        assert_nan_exactly(&format!("{name}: Tutte"), &flat2(&tutte), 2, &u.isolated);
        let arap = parameterization::arap(mesh, &Default::default()).unwrap_or_else(|e| panic!("{name}: ARAP: {e}"));
        assert_nan_exactly(&format!("{name}: ARAP"), &flat2(&arap.uv), 2, &u.isolated);
        assert_eq!(arap.skipped_faces, u.degenerate_faces.iter().filter(|&&d| d).count(), "{name}");
        let spectral = parameterization::spectral_conformal(mesh, &Default::default()).unwrap_or_else(|e| panic!("{name}: spectral: {e}"));
        assert_nan_exactly(&format!("{name}: spectral"), &flat2(&spectral.uv), 2, &u.isolated);
        let newton = parameterization::minimize_distortion(mesh, &Default::default()).unwrap_or_else(|e| panic!("{name}: Newton: {e}"));
        assert_nan_exactly(&format!("{name}: Newton"), &flat2(&newton.uv), 2, &u.isolated);
    }
    // Two disks: the error says how to go on.
    let two = &meshes.iter().find(|(n, _)| *n == "several components").unwrap().1;
    let message = parameterization::tutte(two).unwrap_err().to_string();
    assert!(message.contains("2 component(s)") && message.contains("components"), "{message}");
}
