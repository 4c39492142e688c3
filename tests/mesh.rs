//! PolyMesh validation, topology and diagnostics.

mod common;

use nalgebra::Vector3;
use polyddg::{dec, generate, MeshError, PolyMesh};

fn points(n: usize) -> Vec<f64> {
    (0..n).flat_map(|i| [i as f64, (i * i % 7) as f64, (i % 3) as f64]).collect()
}

#[test]
fn flat_array_validation_names_the_problem() {
    let p = points(4);
    assert_eq!(PolyMesh::from_flat(&p[..11], &[3], &[0, 1, 2]).unwrap_err(), MeshError::PositionsLength(11));
    assert_eq!(PolyMesh::from_flat(&p, &[], &[]).unwrap_err(), MeshError::NoFaces);
    assert_eq!(PolyMesh::from_flat(&p, &[3, 3], &[0, 1, 2]).unwrap_err(), MeshError::FaceVerticesLength { expected: 6, actual: 3 });
    assert_eq!(PolyMesh::from_flat(&p, &[2], &[0, 1]).unwrap_err(), MeshError::FaceTooSmall { face: 0, size: 2 });
    assert_eq!(
        PolyMesh::from_flat(&p, &[3, 3], &[0, 1, 2, 0, 2, 4]).unwrap_err(),
        MeshError::VertexOutOfRange { face: 1, vertex: 4, count: 4 }
    );
    assert_eq!(PolyMesh::from_flat(&p, &[4], &[0, 1, 2, 1]).unwrap_err(), MeshError::RepeatedVertex { face: 0, vertex: 1 });
    let mut bad = p.clone();
    bad[7] = f64::NAN;
    assert!(matches!(PolyMesh::from_flat(&bad, &[3], &[0, 1, 2]).unwrap_err(), MeshError::NonFiniteCoordinate { vertex: 2, .. }));
    assert_eq!(
        PolyMesh::from_flat(&p, &[3, 3], &[0, 1, 2, 0, 2, 4]).unwrap_err().to_string(),
        "face 1 refers to vertex 4, but only 4 vertices exist"
    );
}

#[test]
fn edges_are_oriented_low_to_high_with_consistent_corner_signs() {
    let mesh = generate::torus(1.0, 0.4, 7, 5, generate::TorusTiling::Hexagons);
    let topo = mesh.topology();
    let offsets = mesh.face_offsets();
    for (face, &start) in mesh.faces().zip(offsets) {
        for i in 0..face.len() {
            let c = start as usize + i;
            let [lo, hi] = topo.edges()[topo.corner_edge(c)];
            let (a, b) = (face[i], face[(i + 1) % face.len()]);
            assert!(lo < hi);
            assert_eq!((lo, hi), (a.min(b), a.max(b)));
            assert_eq!(topo.corner_sign(c), if a < b { 1.0 } else { -1.0 });
        }
    }
    // Closed manifold: every edge has two corners of opposite sign.
    for e in 0..mesh.edge_count() {
        let c = topo.edge_corners(e);
        assert_eq!(c.len(), 2);
        assert_eq!(topo.corner_sign(c[0] as usize), -topo.corner_sign(c[1] as usize));
    }
    assert!(topo.boundary_loops().is_empty());
    assert_eq!(mesh.diagnostics().genus(), Some(1));
}

#[test]
fn boundary_loops_follow_the_boundary() {
    let mesh = generate::grid_quads(4, 3);
    let loops = mesh.topology().boundary_loops();
    assert_eq!(loops.len(), 1);
    assert_eq!(loops[0].len(), 2 * (4 + 3));
    let annulus = generate::grid_hexagons(6);
    assert_eq!(annulus.topology().boundary_loops().len(), 1);
    assert_eq!(annulus.diagnostics().genus(), Some(0));
}

#[test]
fn boundary_chains_where_orientations_disagree_keep_every_boundary_vertex() {
    // A square split into two triangles of opposite orientation: the four
    // boundary half-edges do not chain into one loop, yet each of the four
    // corners lies on a boundary edge and must be listed.
    let positions: Vec<Vector3<f64>> =
        [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]].iter().map(|a| Vector3::new(a[0], a[1], a[2])).collect();
    let mesh = PolyMesh::new(positions, &[vec![0, 1, 2], vec![0, 2, 3].into_iter().rev().collect()]).unwrap();
    let loops = mesh.topology().boundary_loops();
    let mut listed: Vec<u32> = loops.iter().flatten().copied().collect();
    listed.sort_unstable();
    listed.dedup();
    assert_eq!(listed, [0, 1, 2, 3]);
    // Each consecutive pair in a chain is a boundary edge.
    for chain in loops {
        for w in chain.windows(2) {
            let e = mesh.topology().edges().iter().position(|e| *e == [w[0].min(w[1]), w[0].max(w[1])]).unwrap();
            assert!(mesh.topology().is_boundary_edge(e));
        }
    }
    assert_eq!(mesh.topology().boundary_vertices(4), [true; 4]);
}

/// Three quads sharing one edge (a book of three pages): the spine has three
/// faces and is no boundary edge, so the boundary chains run along the
/// pages' nine free edges and never step along the spine.
#[test]
fn an_edge_of_three_faces_is_not_on_a_boundary_loop() {
    let mut positions = vec![Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0)];
    let mut faces = Vec::new();
    for k in 0..3usize {
        let angle = 2.0 * std::f64::consts::PI * k as f64 / 3.0;
        let out = Vector3::new(angle.cos(), angle.sin(), 0.0);
        positions.push(out);
        positions.push(out + Vector3::z());
        faces.push(vec![0, 2 + 2 * k, 3 + 2 * k, 1]);
    }
    let mesh = PolyMesh::new(positions, &faces).unwrap();
    let topology = mesh.topology();
    let edge_of = |a: u32, b: u32| topology.edges().iter().position(|e| *e == [a.min(b), a.max(b)]).unwrap();
    assert_eq!((0..topology.edge_count()).filter(|&e| topology.is_boundary_edge(e)).count(), 9);
    assert!(!topology.is_boundary_edge(edge_of(0, 1)));
    let mut stepped = Vec::new();
    for chain in topology.boundary_loops() {
        for w in chain.windows(2) {
            assert!(topology.is_boundary_edge(edge_of(w[0], w[1])), "the chain {chain:?} steps along {w:?}");
            stepped.push(edge_of(w[0], w[1]));
        }
    }
    stepped.sort_unstable();
    stepped.dedup();
    assert_eq!(stepped.len(), 9, "{:?}", topology.boundary_loops());
}

#[test]
fn components_union_find_keeps_links_when_the_first_root_moves() {
    // Regression: the union-find once compared against a stale root of the
    // face's first vertex and split this single strip into two components.
    // Face [4, 0, 1]: 4's root moves under 0, then 1 must join 0's set too.
    let positions: Vec<Vector3<f64>> = (0..7).map(|i| Vector3::new(i as f64, (i * i % 5) as f64, 0.0)).collect();
    let mesh = PolyMesh::new(positions, &[vec![4, 5, 6], vec![0, 2, 3], vec![4, 0, 1]]).unwrap();
    assert_eq!(mesh.topology().component_count(), 1);
    let two =
        PolyMesh::new((0..6).map(|i| Vector3::new(i as f64, (i * i) as f64, 0.0)).collect(), &[vec![0, 1, 2], vec![3, 4, 5]]).unwrap();
    assert_eq!(two.topology().component_count(), 2);
}

#[test]
fn non_manifold_soups_load_and_diagnostics_report_them() {
    let p: Vec<Vector3<f64>> = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [5.0, 5.0, 5.0],
        [2.0, 0.0, 0.0],
        [3.0, 0.0, 0.0],
        [4.0, 0.0, 0.0],
    ]
    .iter()
    .map(|a| Vector3::new(a[0], a[1], a[2]))
    .collect();
    // Three faces on edge (0,1); face 3 is flipped against face 0 on edge (0,2); a collinear (zero-area) face; vertex 5 unused.
    let faces = vec![vec![0, 1, 2], vec![1, 0, 3], vec![0, 1, 4], vec![0, 2, 4], vec![6, 7, 8]];
    let mesh = PolyMesh::new(p, &faces).unwrap();
    let d = mesh.diagnostics();
    assert_eq!(d.non_manifold_edges.count, 1);
    assert_eq!(d.inconsistently_oriented_edges.count, 1);
    assert_eq!(d.isolated_vertices.examples, vec![5]);
    assert_eq!(d.degenerate_faces.examples, vec![4]);
    assert!(!d.is_manifold());
    assert_eq!(d.problems().len(), 6, "{:?}", d.problems());
    assert_eq!((d.vertices_without_normal.examples.clone(), d.vertices_without_area.examples.clone()), (vec![6, 7, 8], vec![6, 7, 8]));
    // Operators still run on the soup; values are NaN exactly where undefined:
    // the unused vertex 5 and the vertices of the collinear face only.
    assert!(dec::laplacian(&mesh, 1.0).is_ok());
    let h = polyddg::apps::curvature::mean_curvature(&mesh, 1.0).unwrap();
    let undefined: Vec<usize> = (0..h.len()).filter(|&v| h[v].is_nan()).collect();
    assert_eq!(undefined, vec![5, 6, 7, 8]);
    assert!(h.iter().filter(|x| !x.is_nan()).all(|x| x.is_finite()));
}

#[test]
fn bowtie_vertex_is_non_manifold() {
    let p: Vec<Vector3<f64>> = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [-1.0, -1.0, 0.0]]
        .iter()
        .map(|a| Vector3::new(a[0], a[1], a[2]))
        .collect();
    let mesh = PolyMesh::new(p, &[vec![0, 1, 2], vec![0, 3, 4]]).unwrap();
    assert_eq!(mesh.diagnostics().non_manifold_vertices.examples, vec![0]);
}

#[test]
fn a_giant_polygon_is_refused_by_the_assembly_instead_of_exhausting_memory() {
    // One 12000-gon: its dense block alone would hold 1.44e8 entries.
    let n = 12_000;
    let positions: Vec<f64> = (0..n)
        .flat_map(|i| {
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            [t.cos(), t.sin(), 0.0]
        })
        .collect();
    let mesh = PolyMesh::from_flat(&positions, &[n as u32], &(0..n as u32).collect::<Vec<_>>()).unwrap();
    let err = dec::laplacian(&mesh, 1.0).unwrap_err().to_string();
    assert!(err.contains("largest face, 0, has 12000 vertices"), "{err}");
    assert!(dec::star1(&mesh, 1.0).is_err());
    // Per-face quantities still work.
    assert!((dec::face_areas(&mesh)[0] - std::f64::consts::PI).abs() < 1e-6);
}

#[test]
fn a_safe_scale_divides_by_a_power_of_two_and_multiplies_back_exactly() {
    let base = generate::cube_sphere(3);
    for scale in [1e-310, 1e-300, 1e-61, 1e61, 1e200, 1.7e308] {
        let mut mesh = base.clone();
        mesh.set_positions(base.positions().iter().map(|p| p * scale).collect()).unwrap();
        let (safe, factor) = mesh.at_safe_scale().unwrap();
        assert!(factor.is_finite() && factor > 0.0 && factor.log2().fract() == 0.0, "scale {scale:e}: factor {factor:e}");
        let largest = safe.positions().iter().map(|p| p.amax()).fold(0.0, f64::max);
        assert!((0.5..=2.0).contains(&largest), "scale {scale:e}: largest coordinate {largest}");
        for (p, q) in mesh.positions().iter().zip(safe.positions()) {
            assert_eq!(*p, q * factor, "scale {scale:e}");
        }
    }
    let (same, factor) = base.at_safe_scale().unwrap();
    assert!(matches!(same, std::borrow::Cow::Borrowed(_)) && factor == 1.0);
}

#[test]
fn diagnostics_and_cleaning_hold_at_every_coordinate_scale() {
    use polyddg::mesh::CleanOptions;
    let base = generate::cube_sphere(4);
    let reference = base.diagnostics();
    for scale in [1e-300, 1e-160, 1e160, 1e300] {
        let mut mesh = base.clone();
        mesh.set_positions(base.positions().iter().map(|p| p * scale).collect()).unwrap();
        let d = mesh.diagnostics();
        assert_eq!(d.degenerate_faces.count, 0, "scale {scale:e}");
        assert_eq!(d.problems(), reference.problems(), "scale {scale:e}");
        let cleaned = mesh.cleaned(&CleanOptions::default()).unwrap();
        assert_eq!((cleaned.removed_faces, cleaned.flipped_faces), (0, 0), "scale {scale:e}");
        assert_eq!(cleaned.mesh.positions(), mesh.positions(), "scale {scale:e}");
        // Two triangles whose shared edge is doubled, 1e-3 apart (in units of the scale):
        // merged within 2e-3, kept apart within 5e-4.
        let positions: Vec<Vector3<f64>> =
            [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.001, 0.0, 0.0], [0.0, 1.001, 0.0], [1.0, 1.0, 0.0]]
                .iter()
                .map(|a| Vector3::new(a[0], a[1], a[2]) * scale)
                .collect();
        let seam = PolyMesh::new(positions, &[vec![0, 1, 2], vec![3, 5, 4]]).unwrap();
        let merged = |tolerance: f64| {
            seam.cleaned(&CleanOptions { merge_vertices: Some(tolerance * scale), ..Default::default() }).unwrap().merged_vertices
        };
        assert_eq!((merged(2e-3), merged(5e-4)), (2, 0), "scale {scale:e}");
    }
}

/// The largest |a/s^k − b| over the entries, relative to the largest |b|;
/// infinite where a value is not finite.
fn scaled_difference(a: &[f64], b: &[f64], k: i32, scale: f64) -> f64 {
    let unit = scale.powi(k);
    let largest = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    a.iter().zip(b).map(|(x, y)| if x.is_finite() { (x / unit - y).abs() / largest } else { f64::INFINITY }).fold(0.0, f64::max)
}

#[test]
fn rust_operators_curvatures_editing_and_contours_hold_from_1e_minus_75_to_1e75() {
    // The range the crate documentation promises for the computations that
    // run at the mesh's own scale; beyond 1e±77 they fail (areas overflow,
    // gradients lose their digits), which this test would show as infinite
    // or O(1) differences.
    use nalgebra::Matrix3;
    use polyddg::apps::{contours::contours, curvature::mean_curvature, editing};
    use polyddg::{shape, vector::Connection};
    let base = polyddg::read_obj(&std::fs::read_to_string("meshes/spot_control_mesh.obj").unwrap()).unwrap();
    let outputs = |mesh: &PolyMesh| {
        let connection = Connection::levi_civita(mesh).unwrap();
        let gaussian: Vec<f64> = shape::vertex_curvatures(mesh, &connection).unwrap().iter().map(|k| k.gaussian).collect();
        let pose: Vec<Vector3<f64>> = mesh.positions().iter().map(|p| p * 1.5).collect();
        let edited = editing::poisson_editing(
            mesh,
            &vec![Matrix3::identity() * 1.2; mesh.face_count()],
            &[(0, pose[0]), (5, pose[5])],
            &editing::EditingOptions::default(),
        )
        .unwrap();
        let lines = contours(mesh, &(mesh.positions()[0] * 5.0), 0.0).unwrap();
        let contour_points = lines.suggestive.iter().chain(&lines.silhouette).flatten().flat_map(|p| [p.x, p.y, p.z]).collect();
        [
            (dec::laplacian(mesh, 1.0).unwrap().data().to_vec(), 0),
            (dec::gradient(mesh).data().to_vec(), -1),
            (dec::vertex_areas(mesh), 2),
            (mean_curvature(mesh, 1.0).unwrap(), -1),
            (gaussian, -2),
            (edited.iter().flat_map(|p| [p.x, p.y, p.z]).collect(), 1),
            (contour_points, 1),
        ]
    };
    let reference = outputs(&base);
    let mut worst = 0.0f64;
    for scale in [1e-75, 1e75] {
        let mut mesh = base.clone();
        mesh.set_positions(base.positions().iter().map(|p| p * scale).collect()).unwrap();
        for (name, ((values, k), (unit, _))) in
            ["L", "G", "vertex areas", "H", "K", "edited", "contours"].iter().zip(outputs(&mesh).iter().zip(&reference))
        {
            let difference = if values.len() == unit.len() { scaled_difference(values, unit, *k, scale) } else { f64::INFINITY };
            eprintln!("scale {scale:e}: {name} within {difference:.1e} of the unit scale");
            worst = worst.max(difference);
        }
    }
    assert!(worst < 6e-14, "an output drifts by {worst:.1e} from its unit-scale value");
}

#[test]
fn display_triangles_tile_non_convex_polygons_exactly() {
    // Star-shaped polygons (random radii: mostly non-convex) tilted into 3D and started at a random corner: every
    // triangle keeps the polygon's orientation and the triangles' areas sum
    // to the polygon's, so none lies outside it or overlaps another. An ear
    // cut at a reflex corner would be reversed; one that holds another corner
    // would overlap.
    use polyddg::mesh::display_triangles;
    let mut rng = common::Rng::new(21);
    let mut uniform = || rng.uniform();
    let mut reflex_polygons = 0;
    for trial in 0..300 {
        let n = 5 + trial % 20;
        // Increasing angles less than π apart about the origin, which sees
        // every edge: the polygon is simple.
        let angles: Vec<f64> = (0..n).map(|i| (i as f64 + 0.8 * uniform()) / n as f64 * std::f64::consts::TAU).collect();
        let tilt = nalgebra::Rotation3::from_euler_angles(uniform() * 3.0, uniform() * 3.0, uniform() * 3.0);
        let flat: Vec<Vector3<f64>> = angles.iter().map(|a| Vector3::new(a.cos(), a.sin(), 0.0) * (0.3 + 0.7 * uniform())).collect();
        let start = trial % n;
        let positions: Vec<Vector3<f64>> = (0..n).map(|i| tilt * flat[(start + i) % n]).collect();
        let normal = tilt * Vector3::z();
        let signed = |a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>| (b - a).cross(&(c - a)).dot(&normal) / 2.0;
        let polygon_area: f64 = (1..n - 1).map(|i| signed(&positions[0], &positions[i], &positions[i + 1])).sum();
        reflex_polygons += usize::from((0..n).any(|i| signed(&positions[(i + n - 1) % n], &positions[i], &positions[(i + 1) % n]) < 0.0));
        let mesh = PolyMesh::new(positions.clone(), &[(0..n).collect::<Vec<usize>>()]).unwrap();
        let triangles = display_triangles(&mesh);
        assert_eq!(triangles.faces.len(), n - 2, "trial {trial}");
        let mut total = 0.0;
        for t in triangles.indices.chunks(3) {
            let area = signed(&positions[t[0] as usize], &positions[t[1] as usize], &positions[t[2] as usize]);
            assert!(area > 0.0, "trial {trial}: triangle {t:?} is reversed (area {area:e})");
            total += area;
        }
        assert!((total - polygon_area).abs() < 1e-12 * polygon_area, "trial {trial}: triangles cover {total}, the polygon {polygon_area}");
    }
    assert!(reflex_polygons > 200, "only {reflex_polygons} of 300 polygons have a reflex corner");
}

#[test]
fn non_planarity_is_the_largest_height_over_the_mean_edge_length() {
    // Three separate saddle quads, corners at heights 0, h, 0, h: the plane
    // through the centre is z = h/2 (the vector area is exactly along z), so
    // every corner is h/2 off it and every edge has length √(1 + h²).
    let heights = [0.01, 0.001, 0.0];
    let mut positions = Vec::new();
    let mut faces = Vec::new();
    for (k, &h) in heights.iter().enumerate() {
        let x = 2.0 * k as f64;
        positions.extend([
            Vector3::new(x, 0.0, 0.0),
            Vector3::new(x + 1.0, 0.0, h),
            Vector3::new(x + 1.0, 1.0, 0.0),
            Vector3::new(x, 1.0, h),
        ]);
        faces.push((4 * k..4 * k + 4).collect::<Vec<_>>());
    }
    let d = PolyMesh::new(positions, &faces).unwrap().diagnostics();
    let relative = |h: f64| 0.5 * h / (1.0 + h * h).sqrt();
    assert!((d.max_non_planarity - relative(0.01)).abs() < 1e-15, "max non-planarity {}", d.max_non_planarity);
    // Beyond 10⁻³ of the mean edge length: the first (5.0e-3), not the second (5.0e-4).
    assert_eq!((d.non_planar_faces.count, d.non_planar_faces.examples.clone()), (1, vec![0]));
}
