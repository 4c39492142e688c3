//! Every lemma of §3–§4 as a property test over 1000+ random simple polygons
//! (3 to 12 vertices, non-planar, mostly non-convex, scales 10⁻³..10³).

mod common;

use common::{max_abs, random_polygon, random_polygon_of, rank, Rng};
use nalgebra::{DMatrix, DVector, Vector3};
use polyddg::local::{self, Face, Scratch};

const CASES: usize = 1200;
const TOL: f64 = 1e-10;

fn for_random_faces(seed: u64, mut check: impl FnMut(&Face, f64, &mut Rng)) {
    let mut rng = Rng::new(seed);
    for _ in 0..CASES {
        let (x, scale) = random_polygon(&mut rng);
        let face = Face::new(x).unwrap();
        assert!(!face.is_degenerate());
        check(&face, scale, &mut rng);
    }
}

fn dense3(m: nalgebra::Matrix3<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(3, 3, |i, j| m[(i, j)])
}

#[test]
fn averaging_and_difference_are_adjoint_skew() {
    // Aᵗ D + Dᵗ A = 0 (§2).
    for_random_faces(1, |f, _, _| {
        let (a, d) = (f.average(), f.difference());
        assert!(max_abs(&(a.transpose() * &d + d.transpose() * &a)) < 1e-15);
    });
}

#[test]
fn integrated_normal_is_the_vector_area() {
    // E_fᵗ B_f = [a_f] (Eq. 5, Alexa & Wardetzky Lemma 1).
    for_random_faces(2, |f, scale, _| {
        let lhs = f.edge_vectors().transpose() * f.edge_midpoints();
        let rhs = dense3(local::cross_matrix(&f.vector_area()));
        assert!(max_abs(&(lhs - rhs)) < TOL * scale * scale * 30.0, "EᵗB ≠ [a]");
    });
}

#[test]
fn lemma1_gradient_is_linear_precise() {
    // G_f (X_f s + 1 r) = (I − n nᵗ) s (Eq. 9).
    for_random_faces(3, |f, scale, rng| {
        let s = rng.vector(1.0);
        let r = rng.range(-10.0, 10.0) * scale;
        let phi = f.positions() * DVector::from_column_slice(s.as_slice()) + DVector::from_element(f.degree(), r);
        let g = f.gradient() * phi;
        let expected = f.tangent_projector() * s;
        assert!((Vector3::new(g[0], g[1], g[2]) - expected).norm() < TOL, "Lemma 1 fails");
    });
}

#[test]
fn eq8_gradient_vectors_are_the_columns_of_eq7() {
    let mut scratch = Vec::new();
    for_random_faces(4, |f, scale, _| {
        let g = f.gradient();
        let x = f.vertices().to_vec();
        local::gradient_vectors(&x, f.frame(), &mut scratch);
        for i in 0..f.degree() {
            let gi = f.gradient_vector(i);
            assert!((Vector3::new(g[(0, i)], g[(1, i)], g[(2, i)]) - gi).norm() * scale < TOL);
            assert!((scratch[i] - gi).norm() * scale < TOL);
            assert!(gi.dot(&f.normal()).abs() * scale < TOL, "g_f^v must be tangent");
        }
    });
}

#[test]
fn lemma2_gradient_is_sharp_of_difference() {
    // G_f = U_f D_f.
    for_random_faces(5, |f, scale, _| {
        assert!(max_abs(&(f.gradient() - f.sharp() * f.difference())) * scale < TOL);
    });
}

#[test]
fn lemma4_sharp_of_flat_is_tangent_projection() {
    // U_f V_f = I − n nᵗ.
    for_random_faces(6, |f, _, _| {
        assert!(max_abs(&(f.sharp() * f.flat() - dense3(f.tangent_projector()))) < TOL);
    });
}

#[test]
fn lemma5_projection_kills_flat() {
    // P_f V_f = 0.
    for_random_faces(7, |f, scale, _| {
        assert!(max_abs(&(f.projection() * f.flat())) < TOL * scale);
    });
}

#[test]
fn lemma6_projection_is_idempotent() {
    for_random_faces(8, |f, _, _| {
        let p = f.projection();
        assert!(max_abs(&(&p * &p - &p)) < TOL);
    });
}

#[test]
fn lemmas7_8_image_and_kernel_by_ranks() {
    // Im P = Ker U: U P = 0 and rank P = n − 2 = dim Ker U.
    // Ker P = Im V: P V = 0 and rank V = 2 = n − rank P.
    for_random_faces(9, |f, scale, _| {
        let n = f.degree();
        let (p, u, v) = (f.projection(), f.sharp(), f.flat());
        assert!(max_abs(&(&u * &p)) * scale < TOL);
        assert_eq!(rank(&u, 1e-9), 2);
        assert_eq!(rank(&v, 1e-9), 2);
        assert_eq!(rank(&p, 1e-9), n - 2);
        assert!(max_abs(&(&p * &v)) < TOL * scale);
    });
}

#[test]
fn lemma9_inner_product_is_spd_scale_invariant_and_constant_precise() {
    for_random_faces(10, |f, _, rng| {
        let lambda = rng.range(0.1, 3.0);
        let m = f.inner_product_1form(lambda);
        assert!(max_abs(&(&m - m.transpose())) < TOL);
        let eig = m.clone().symmetric_eigenvalues();
        let (lo, hi) = eig.iter().fold((f64::MAX, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
        assert!(lo > 1e-9 * hi, "M_f must be positive definite, eigenvalues in [{lo}, {hi}]");
        // Constant precision: (V s)ᵗ M (V s) = a_f |s|² for tangent s.
        let s = f.tangent_projector() * rng.vector(1.0);
        let vs = f.flat() * DVector::from_column_slice(s.as_slice());
        let energy = (vs.transpose() * &m * &vs)[0];
        assert!((energy - f.area() * s.norm_squared()).abs() < TOL * f.area() * s.norm_squared().max(1e-300) * 10.0);
        // Scale invariance: M(αX) = M(X).
        let alpha = rng.range(0.01, 100.0);
        let scaled = Face::new(f.vertices().iter().map(|p| p * alpha).collect()).unwrap();
        assert!(max_abs(&(scaled.inner_product_1form(lambda) - &m)) < TOL * hi.max(1.0));
    });
}

#[test]
fn heights_are_the_offsets_from_the_plane_through_the_centre() {
    // h_f = (X_f − 1 c_fᵗ) n_f: zero mean (c_f is the vertex mean), unchanged
    // by a translation, and each vertex minus its height lies in that plane.
    // Lemma 10 below cannot see an error by a constant (D_f removes it).
    for_random_faces(17, |f, scale, rng| {
        let h = f.heights();
        assert!(h.sum().abs() < TOL * scale * f.degree() as f64, "heights sum to {:.1e}", h.sum());
        for (p, &hi) in f.vertices().iter().zip(h.iter()) {
            let in_plane = p - f.normal() * hi - f.center();
            assert!(in_plane.dot(&f.normal()).abs() < TOL * scale);
        }
        let shift = Vector3::new(rng.range(-50.0, 50.0), rng.range(-50.0, 50.0), rng.range(-50.0, 50.0));
        let moved = Face::new(f.vertices().iter().map(|p| p + shift).collect()).unwrap();
        assert!((moved.heights() - &h).amax() < TOL * 100.0 * scale.max(1.0));
    });
}

#[test]
fn lemma10_heights_lie_in_the_image_of_the_projection() {
    // P_f D_f h_f = D_f h_f.
    for_random_faces(11, |f, scale, _| {
        let dh = f.difference() * f.heights();
        assert!((f.projection() * &dh - &dh).amax() < TOL * scale);
    });
}

#[test]
fn eq15_dirichlet_energy_is_the_laplacian_quadratic_form() {
    for_random_faces(12, |f, _, rng| {
        let lambda = rng.range(0.1, 3.0);
        let phi = DVector::from_fn(f.degree(), |_, _| rng.range(-1.0, 1.0));
        let l = f.laplacian(lambda);
        let quadratic = (phi.transpose() * &l * &phi)[0];
        let energy = f.dirichlet_energy(&phi, lambda);
        assert!((quadratic - energy).abs() < TOL * energy.max(1.0));
        // Symmetric, positive semi-definite, constants in the kernel.
        assert!(max_abs(&(&l - l.transpose())) < TOL * max_abs(&l));
        assert!((&l * DVector::from_element(f.degree(), 1.0)).amax() < TOL * max_abs(&l));
        let eig = l.symmetric_eigenvalues();
        assert!(eig.iter().all(|&e| e > -TOL * max_abs(&l)));
    });
}

#[test]
fn generalized_stabilization_reduces_to_lambda_identity() {
    // §4.6: P_fᵗ Z_f P_f with Z_f = λ I is Eq. 13; any SPD Z keeps M_f SPD.
    for_random_faces(13, |f, _, rng| {
        let n = f.degree();
        let lambda = rng.range(0.1, 3.0);
        let z = DMatrix::identity(n, n) * lambda;
        assert!(max_abs(&(f.inner_product_1form_stabilized(&z) - f.inner_product_1form(lambda))) < TOL);
        let b = DMatrix::from_fn(n, n, |_, _| rng.range(-1.0, 1.0));
        let spd = &b * b.transpose() + DMatrix::identity(n, n) * 0.1;
        let m = f.inner_product_1form_stabilized(&spd);
        let lo = m.symmetric_eigenvalues().iter().fold(f64::MAX, |a, &e| a.min(e));
        assert!(lo > 0.0);
    });
}

#[test]
fn fast_kernels_match_the_reference_matrices() {
    let mut scratch = Scratch::default();
    for_random_faces(14, |f, _, rng| {
        let n = f.degree();
        let lambda = rng.range(0.0, 3.0);
        let x = f.vertices().to_vec();
        let mut block = vec![0.0; n * n];
        local::laplacian_block(&x, lambda, &mut scratch, &mut block);
        let reference = f.laplacian(lambda);
        let fast = DMatrix::from_row_slice(n, n, &block);
        assert!(max_abs(&(fast - &reference)) < TOL * max_abs(&reference).max(1.0));
        local::inner_product_block(&x, lambda, &mut scratch, &mut block);
        let reference = f.inner_product_1form(lambda);
        assert!(max_abs(&(DMatrix::from_row_slice(n, n, &block) - &reference)) < TOL * max_abs(&reference).max(1.0));
    });
    // Large polygons take the heap path of the kernels.
    let mut rng = Rng::new(15);
    for n in [9, 13, 40, 150] {
        let (x, _) = random_polygon_of(&mut rng, n);
        let f = Face::new(x.clone()).unwrap();
        let lambda = rng.range(0.0, 3.0);
        let mut block = vec![0.0; n * n];
        local::laplacian_block(&x, lambda, &mut scratch, &mut block);
        let reference = f.laplacian(lambda);
        assert!(max_abs(&(DMatrix::from_row_slice(n, n, &block) - &reference)) < TOL * max_abs(&reference).max(1.0), "n = {n}");
        local::inner_product_block(&x, lambda, &mut scratch, &mut block);
        let reference = f.inner_product_1form(lambda);
        assert!(max_abs(&(DMatrix::from_row_slice(n, n, &block) - &reference)) < TOL * max_abs(&reference).max(1.0), "n = {n}");
    }
}

#[test]
fn degenerate_faces_follow_section_4_4() {
    // A collinear quad has zero area: G = U = 0 and P = I.
    let x = vec![Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0), Vector3::new(2.0, 0.0, 0.0), Vector3::new(3.0, 0.0, 0.0)];
    let f = Face::new(x.clone()).unwrap();
    assert!(f.is_degenerate());
    assert_eq!(max_abs(&f.gradient()), 0.0);
    assert_eq!(max_abs(&f.sharp()), 0.0);
    assert_eq!(f.projection(), DMatrix::identity(4, 4));
    let mut block = vec![0.0; 16];
    local::laplacian_block(&x, 2.0, &mut Scratch::default(), &mut block);
    let expected = f.difference().transpose() * f.difference() * 2.0;
    assert_eq!(DMatrix::from_row_slice(4, 4, &block), expected);
    assert!(Face::new(x[..2].to_vec()).is_err());
}
