//! One large polygon: its blocks assemble in O(n²) and agree with the dense
//! reference; past the memory bound every operator says so instead of
//! freezing or trapping.

mod common;

use common::{max_abs, random_polygon_of, Rng};
use nalgebra::DMatrix;
use polyddg::local::Face;
use polyddg::sparse::mul_vec;
use polyddg::vector::{vector_laplacian, Connection};
use polyddg::{dec, PolyMesh};

/// A mesh of one random non-planar, non-convex n-gon.
fn one_polygon(n: usize, seed: u64) -> PolyMesh {
    let (x, _) = random_polygon_of(&mut Rng::new(seed), n);
    PolyMesh::new(x, &[(0..n).collect()]).unwrap()
}

#[test]
fn a_large_polygon_matches_the_dense_reference() {
    let mesh = one_polygon(300, 1);
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    let reference = Face::new(mesh.positions().to_vec()).unwrap().laplacian(1.0);
    let assembled = DMatrix::from_fn(300, 300, |i, j| l.get(i, j).copied().unwrap_or(0.0));
    assert!(max_abs(&(assembled - &reference)) < 1e-10 * max_abs(&reference));
}

#[test]
fn a_five_thousand_gon_assembles_and_annihilates_constants() {
    let n = 5000;
    let mesh = one_polygon(n, 2);
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    assert_eq!(l.nnz(), n * n);
    let scale = l.data().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(mul_vec(&l, &vec![1.0; n]).iter().all(|v| v.abs() < 1e-9 * scale));
    assert_eq!(polyddg::sparse::asymmetry(&l), 0.0);
    let connection = Connection::levi_civita(&mesh).unwrap();
    assert!(vector_laplacian(&mesh, &connection, 1.0, 1).is_ok());
}

#[test]
fn past_the_memory_bound_operators_refuse_with_the_face_named() {
    // 6000² block entries fit, (2 · 6000)² do not.
    let n = 6000;
    let mesh = one_polygon(n, 3);
    assert!((n * n) as u64 <= PolyMesh::MAX_BLOCK_ENTRIES && (4 * n * n) as u64 > PolyMesh::MAX_BLOCK_ENTRIES);
    assert!(dec::laplacian(&mesh, 1.0).is_ok());
    let connection = Connection::levi_civita(&mesh).unwrap();
    let message = vector_laplacian(&mesh, &connection, 1.0, 4).unwrap_err().to_string();
    assert!(message.contains("the vector Laplacian") && message.contains("face, 0, has 6000 vertices"), "{message}");
    let message = polyddg::vector::vector_energy(&mesh, &connection, 1.0, polyddg::vector::VectorEnergy::Killing).unwrap_err().to_string();
    assert!(message.contains("a vector energy"), "{message}");
    let big = one_polygon(12_000, 4);
    let message = dec::laplacian(&big, 1.0).unwrap_err().to_string();
    assert!(message.contains("the Laplacian") && message.contains("12000 vertices"), "{message}");
}
