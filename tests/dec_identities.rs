//! Structural identities of the global operators (§4): d1 d0 = 0,
//! L = d0ᵗ star1 d0, symmetry, zero row sums, positive semi-definiteness,
//! cotan equality on triangles, linear precision on planar polygon meshes.

mod common;

use common::{max_abs, Rng};
use nalgebra::{DMatrix, Vector3};
use polyddg::{dec, generate, sparse, PolyMesh};

fn dense(a: &polyddg::Csr) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(a.rows(), a.cols());
    for (v, (i, j)) in a.iter() {
        m[(i as usize, j as usize)] += *v;
    }
    m
}

/// A bumpy, non-planar, non-convex mixed mesh: the zigzag grid lifted by a height field and jittered.
fn bumpy_zigzag() -> PolyMesh {
    let mut mesh = generate::grid_zigzag(6, 5, 0.3);
    let mut rng = Rng::new(77);
    let moved = mesh
        .positions()
        .iter()
        .map(|p| Vector3::new(p.x + rng.range(-0.01, 0.01), p.y, 0.3 * (3.0 * p.x).sin() * p.y + rng.range(-0.02, 0.02)))
        .collect();
    mesh.set_positions(moved).unwrap();
    mesh
}

fn test_meshes() -> Vec<(&'static str, PolyMesh)> {
    vec![
        ("zigzag", bumpy_zigzag()),
        ("hex sphere", generate::hexagon_sphere(1)),
        ("quad sphere", generate::cube_sphere(3)),
        ("sheared torus", generate::torus(1.0, 0.4, 9, 6, generate::TorusTiling::ShearedQuads)),
        ("spot", polyddg::read_obj(&std::fs::read_to_string(common::shared_mesh_dir().join("spot_control_mesh.obj")).unwrap()).unwrap()),
    ]
}

#[test]
fn d1_d0_vanishes() {
    for (name, mesh) in test_meshes() {
        let product = &dec::d1(&mesh) * &dec::d0(&mesh);
        assert!(product.data().iter().all(|v| *v == 0.0), "{name}: d1 d0 ≠ 0");
    }
}

#[test]
fn d0_differences_low_to_high_and_the_corner_signs_restrict_it_to_each_face() {
    // (d0 φ)_e = φ_hi − φ_lo on edges stored from the lower vertex id to the
    // higher, and corner c's sign turns its edge's value into D_f φ = φ_{i+1}
    // − φ_i along the face. The Laplacian and d1 d0 = 0 hold for −d0 too;
    // these do not.
    for (name, mesh) in test_meshes() {
        let phi: Vec<f64> = (0..mesh.vertex_count()).map(|v| (v * v % 17) as f64 + 0.5 * v as f64).collect();
        let d0_phi = sparse::mul_vec(&dec::d0(&mesh), &phi);
        let topology = mesh.topology();
        for (e, &[lo, hi]) in topology.edges().iter().enumerate() {
            assert!(lo < hi, "{name}: edge {e} runs from {lo} to {hi}");
            assert_eq!(d0_phi[e], phi[hi as usize] - phi[lo as usize], "{name}: edge {e}");
        }
        let offsets = mesh.face_offsets();
        for (f, face) in mesh.faces().enumerate() {
            for i in 0..face.len() {
                let c = offsets[f] as usize + i;
                let along = phi[face[(i + 1) % face.len()] as usize] - phi[face[i] as usize];
                assert_eq!(topology.corner_sign(c) * d0_phi[topology.corner_edge(c)], along, "{name}: face {f}, corner {i}");
            }
        }
    }
}

#[test]
fn star2_is_zero_on_degenerate_faces() {
    // A quad flattened onto a segment (area 1e-14) beside a unit square:
    // 1/a_f would be huge; star2 documents 0 there.
    let p = |x: f64, y: f64| Vector3::new(x, y, 0.0);
    let positions = vec![p(0.0, 0.0), p(1.0, 0.0), p(1.0, 1.0), p(0.0, 1.0), p(2.0, 0.0), p(3.0, 0.0), p(2.5, 1e-14)];
    let mesh = PolyMesh::new(positions, &[vec![0, 1, 2, 3], vec![1, 4, 5, 6]]).unwrap();
    assert!(dec::face_frames(&mesh)[1].degenerate);
    assert_eq!(sparse::diagonal_of(&dec::star2(&mesh)), vec![1.0, 0.0]);
}

#[test]
fn laplacian_is_d0t_star1_d0_and_divergence_of_gradient() {
    for (name, mesh) in test_meshes() {
        for lambda in [0.5, 1.0, 2.0] {
            let l = dense(&dec::laplacian(&mesh, lambda).unwrap());
            let d0 = dense(&dec::d0(&mesh));
            let s1 = dense(&dec::star1(&mesh, lambda).unwrap());
            let div = dense(&dec::divergence(&mesh, lambda).unwrap());
            let scale = max_abs(&l);
            assert!(max_abs(&(d0.transpose() * &s1 * &d0 - &l)) < 1e-12 * scale, "{name}: L ≠ d0ᵗ star1 d0");
            assert!(max_abs(&(div * &d0 - &l)) < 1e-12 * scale, "{name}: L ≠ div d0");
        }
    }
}

#[test]
fn laplacian_is_symmetric_psd_with_zero_row_sums() {
    for (name, mesh) in test_meshes() {
        let l = dec::laplacian(&mesh, 1.0).unwrap();
        assert_eq!(sparse::asymmetry(&l), 0.0, "{name}: L not exactly symmetric");
        let d = dense(&l);
        let scale = max_abs(&d);
        let ones = vec![1.0; mesh.vertex_count()];
        assert!(sparse::mul_vec(&l, &ones).iter().all(|v| v.abs() < 1e-12 * scale), "{name}: rows do not sum to 0");
        let eig = d.symmetric_eigenvalues();
        let min = eig.iter().fold(f64::MAX, |a, &b| a.min(b));
        assert!(min > -1e-12 * scale, "{name}: L has eigenvalue {min}");
        // Connected: exactly one zero eigenvalue.
        assert_eq!(eig.iter().filter(|&&e| e < 1e-9 * scale).count(), 1, "{name}");
    }
}

#[test]
fn star1_is_symmetric_positive_definite() {
    for (name, mesh) in test_meshes() {
        let s1 = dense(&dec::star1(&mesh, 1.0).unwrap());
        assert!(max_abs(&(&s1 - s1.transpose())) < 1e-14 * max_abs(&s1));
        let min = s1.symmetric_eigenvalues().iter().fold(f64::MAX, |a, &b| a.min(b));
        assert!(min > 0.0, "{name}: star1 not positive definite ({min})");
    }
}

/// The classic cotan Laplacian: L_ij = −½ (cot α_ij + cot β_ij), L_ii = −Σ_j L_ij.
fn cotan_laplacian(mesh: &PolyMesh) -> DMatrix<f64> {
    let n = mesh.vertex_count();
    let x = mesh.positions();
    let mut l = DMatrix::zeros(n, n);
    for face in mesh.faces() {
        for k in 0..3 {
            let (i, j, o) = (face[k] as usize, face[(k + 1) % 3] as usize, face[(k + 2) % 3] as usize);
            let (a, b) = (x[i] - x[o], x[j] - x[o]);
            let cot = a.dot(&b) / a.cross(&b).norm();
            l[(i, j)] -= 0.5 * cot;
            l[(j, i)] -= 0.5 * cot;
            l[(i, i)] += 0.5 * cot;
            l[(j, j)] += 0.5 * cot;
        }
    }
    l
}

#[test]
fn laplacian_equals_cotan_on_triangles_for_any_lambda() {
    let mut rng = Rng::new(5);
    // A jittered, lifted triangle grid (many obtuse triangles) ...
    let mut jittered = generate::grid_triangles(7, 6);
    let moved = jittered
        .positions()
        .iter()
        .map(|p| Vector3::new(p.x + rng.range(-0.06, 0.06), p.y + rng.range(-0.06, 0.06), rng.range(-0.1, 0.1)))
        .collect();
    jittered.set_positions(moved).unwrap();
    // ... a sphere, and single triangles from very obtuse to nearly degenerate (area/edge² down to 1e-7).
    let mut meshes = vec![jittered, generate::icosphere(2)];
    for flatness in [1.0, 1e-2, 1e-4, 1e-7] {
        for apex in [0.5, 0.97, 3.0] {
            let p = vec![Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0), Vector3::new(apex, flatness, 0.3 * flatness)];
            meshes.push(PolyMesh::new(p, &[vec![0, 1, 2]]).unwrap());
        }
    }
    for mesh in &meshes {
        let cotan = cotan_laplacian(mesh);
        let scale = max_abs(&cotan);
        for lambda in [0.0, 1.0, 5.0] {
            let l = dense(&dec::laplacian(mesh, lambda).unwrap());
            assert!(max_abs(&(l - &cotan)) < 1e-9 * scale, "polygon Laplacian ≠ cotan (λ = {lambda}, scale {scale})");
        }
    }
}

#[test]
fn laplacian_is_linear_precise_on_planar_polygon_meshes() {
    // (L φ)_v = 0 at interior vertices for linear φ, on non-convex planar polygons.
    let mut rng = Rng::new(9);
    let mut meshes = vec![generate::grid_zigzag(5, 4, 0.3), generate::grid_hexagons(6)];
    let mut jittered = generate::grid_zigzag(4, 4, -0.2);
    let moved = jittered.positions().iter().map(|p| p + Vector3::new(rng.range(-0.02, 0.02), rng.range(-0.02, 0.02), 0.0)).collect();
    jittered.set_positions(moved).unwrap();
    meshes.push(jittered);
    meshes.push(polyddg::read_obj(&std::fs::read_to_string(common::shared_mesh_dir().join("tetris.obj")).unwrap()).unwrap());
    for mesh in &meshes {
        let boundary = mesh.topology().boundary_vertices(mesh.vertex_count());
        let phi: Vec<f64> = mesh.positions().iter().map(|p| 0.7 * p.x - 1.3 * p.y + 0.4 * p.z + 2.0).collect();
        for lambda in [0.5, 1.0, 2.0] {
            let lphi = sparse::mul_vec(&dec::laplacian(mesh, lambda).unwrap(), &phi);
            for v in (0..mesh.vertex_count()).filter(|&v| !boundary[v]) {
                assert!(lphi[v].abs() < 1e-11, "vertex {v}: (Lφ)_v = {}", lphi[v]);
            }
        }
    }
}

#[test]
fn gradient_matrix_has_the_sign_of_eq7() {
    // A linear function's gradient, row by row: sign errors cannot cancel here.
    let mesh = bumpy_zigzag();
    let g = dec::gradient(&mesh);
    let s = Vector3::new(0.3, -1.1, 0.6);
    let phi: Vec<f64> = mesh.positions().iter().map(|p| p.dot(&s) + 4.0).collect();
    let grad = sparse::mul_vec(&g, &phi);
    for (f, n) in dec::face_normals(&mesh).iter().enumerate() {
        let expected = s - n * n.dot(&s);
        let got = Vector3::new(grad[3 * f], grad[3 * f + 1], grad[3 * f + 2]);
        assert!((got - expected).norm() < 1e-12);
    }
}

#[test]
fn areas_normals_and_stars() {
    let sphere = generate::cube_sphere(8);
    let total: f64 = dec::vertex_areas(&sphere).iter().sum();
    let face_total: f64 = dec::face_areas(&sphere).iter().sum();
    assert!((total - face_total).abs() < 1e-12 * total);
    // Inscribed polygons: the area approaches 4π from below (1% short at n = 8).
    assert!(total < 4.0 * std::f64::consts::PI && total > 0.985 * 4.0 * std::f64::consts::PI, "area {total}");
    for (n, p) in dec::vertex_normals(&sphere).iter().zip(sphere.positions()) {
        assert!((n - p).norm() < 0.05, "vertex normal far from radial");
    }
    let star2 = dec::star2(&sphere);
    let areas = dec::face_areas(&sphere);
    assert!(sparse::diagonal_of(&star2).iter().zip(&areas).all(|(s, a)| (s * a - 1.0).abs() < 1e-14));
    assert_eq!(dec::star0(&sphere).nnz(), sphere.vertex_count());
    assert!(dec::laplacian(&sphere, -1.0).is_err());
    assert!(dec::star1(&sphere, f64::NAN).is_err());
}

#[test]
fn vector_areas_that_cancel_to_rounding_give_the_largest_face_normal() {
    // A polygon and its reverse (a double-sided face): their vector areas
    // cancel, but each is evaluated about its own centre, summed in its own
    // order, so the sum is rounding, not zero. Normalizing that would give a
    // direction from noise; below NORMAL_CANCELLATION the largest face's
    // normal is taken instead. A pentagon beside the double-sided one is
    // larger at vertex 0, so its normal must win there.
    use polyddg::dec::NormalSource;
    let mut rng = Rng::new(5);
    let mut leftovers = 0;
    for _ in 0..200 {
        let (polygon, _) = common::random_polygon_of(&mut rng, 5);
        let n = polygon.len();
        let mut positions = polygon.clone();
        positions.extend(polygon.iter().skip(1).map(|p| p * 3.0 + Vector3::new(0.1, -0.2, 0.3)));
        let forward: Vec<usize> = (0..n).collect();
        let big: Vec<usize> = std::iter::once(0).chain(n..2 * n - 1).collect();
        let mesh = PolyMesh::new(positions, &[forward.clone(), forward.iter().rev().copied().collect(), big]).unwrap();
        let frames = dec::face_frames(&mesh);
        let (normals, sources) = dec::vertex_normals_with_sources(&mesh, &frames);
        let sum = frames[0].vector_area + frames[1].vector_area;
        leftovers += usize::from(sum.norm() > 0.0);
        for v in 1..n {
            assert_eq!(sources[v], NormalSource::LargestFace, "vertex {v}: |Σ a_f| = {:.1e}", sum.norm());
            assert!(normals[v].dot(&frames[0].normal).abs() > 1.0 - 1e-12, "vertex {v}: {:?}", normals[v]);
        }
        assert_eq!(sources[0], NormalSource::VectorAreas);
        assert!((normals[0] - frames[2].normal).norm() < 1e-12, "vertex 0 takes the pentagon's normal: {:?}", normals[0]);
    }
    eprintln!("{leftovers} of 200 reversed pentagons left a rounding residue");
    assert!(leftovers > 70, "only {leftovers} of 200 reversed pairs left a rounding residue");
}

#[test]
fn cancelling_and_degenerate_vertices_take_the_documented_normal_and_its_orientation() {
    use polyddg::dec::NormalSource;
    // A flat fold at vertex 0: one triangle of area 2 facing +z, two of area
    // 1 facing −z; their vector areas sum to exactly zero, and the largest
    // face (+z) gives the normal, not the smaller ones.
    let p = |x: f64, y: f64| Vector3::new(x, y, 0.0);
    let fold = PolyMesh::new(
        vec![p(0.0, 0.0), p(2.0, 0.0), p(0.0, 2.0), p(-1.0, 0.0), p(0.0, -2.0), p(1.0, -2.0), p(-1.0, 2.0)],
        &[vec![0, 1, 2], vec![0, 4, 3], vec![0, 3, 6]],
    )
    .unwrap();
    let frames = dec::face_frames(&fold);
    assert_eq!(frames.iter().map(|f| f.area).collect::<Vec<_>>(), vec![2.0, 1.0, 1.0]);
    assert_eq!(frames[0].vector_area + frames[1].vector_area + frames[2].vector_area, Vector3::zeros());
    let (normals, sources) = dec::vertex_normals_with_sources(&fold, &frames);
    assert_eq!((normals[0], sources[0]), (Vector3::z(), NormalSource::LargestFace));
    // A bowtie quad in the plane z = 0 whose two lobes cancel but for a
    // vector area of −5e-14 z, below DEGENERATE_AREA_RATIO · h²: every face
    // of its vertices is degenerate, so their normal is the least-squares
    // plane's, ±z, turned along that tiny vector area, −z.
    let sliver = PolyMesh::new(vec![p(0.0, 0.0), p(1.0, 1.0), p(1.0, 0.0), p(0.0, 1.0 - 1e-13)], &[vec![0, 1, 2, 3]]).unwrap();
    let frames = dec::face_frames(&sliver);
    assert!(frames[0].degenerate && frames[0].vector_area.z < 0.0);
    let (normals, sources) = dec::vertex_normals_with_sources(&sliver, &frames);
    for v in 0..4 {
        assert_eq!(sources[v], NormalSource::NeighbourPlane, "vertex {v}");
        assert!((normals[v] + Vector3::z()).norm() < 1e-12, "vertex {v}: {:?}", normals[v]);
    }
}
