//! Isotropic distortion energies of Eq. 22: the signed SVD, and the analytic
//! gradients and Hessian eigensystems (Smith et al. 2019) against finite
//! differences on random deformation gradients.

use nalgebra::{Matrix2, Vector4};
use polyddg::apps::parameterization::{DistortionEnergy, SignedSvd};

const ENERGIES: [DistortionEnergy; 3] = [DistortionEnergy::SymmetricDirichlet, DistortionEnergy::Arap, DistortionEnergy::Conformal];

/// Deterministic pseudo-random 2×2 matrices with positive determinant
/// (near-similarities included, where σ₁ ≈ σ₂).
fn samples() -> Vec<Matrix2<f64>> {
    let mut state = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut out = vec![Matrix2::identity(), Matrix2::new(0.0, -1.0, 1.0, 0.0) * 1.3, Matrix2::new(2.0, 0.0, 0.0, 2.0 + 1e-9)];
    while out.len() < 60 {
        let m = Matrix2::new(next() * 2.0, next() * 2.0, next() * 2.0, next() * 2.0);
        if m.determinant() > 0.05 {
            out.push(m);
        }
    }
    out
}

fn flat(m: &Matrix2<f64>) -> Vector4<f64> {
    Vector4::new(m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)])
}

fn unflat(v: &Vector4<f64>) -> Matrix2<f64> {
    Matrix2::new(v[0], v[1], v[2], v[3])
}

#[test]
fn signed_svd_reconstructs_with_rotations() {
    for m in samples().into_iter().chain([Matrix2::new(1.0, 2.0, 3.0, -4.0)]) {
        let svd = SignedSvd::new(&m);
        assert!((svd.compose(&svd.sigma) - m).norm() < 1e-12 * m.norm().max(1.0), "{m}");
        for r in [svd.u, svd.v] {
            assert!((r.transpose() * r - Matrix2::identity()).norm() < 1e-12 && (r.determinant() - 1.0).abs() < 1e-12);
        }
        assert!(svd.sigma[0] >= svd.sigma[1].abs() - 1e-14);
        assert_eq!(svd.sigma[1] < 0.0, m.determinant() < 0.0);
    }
}

#[test]
fn gradients_match_finite_differences() {
    for energy in ENERGIES {
        for m in samples() {
            let g = flat(&energy.gradient(&m));
            let h = 1e-6;
            for k in 0..4 {
                let mut e = Vector4::zeros();
                e[k] = h;
                let fd = (energy.energy(&(m + unflat(&e))) - energy.energy(&(m - unflat(&e)))) / (2.0 * h);
                let scale = g.amax().max(1.0);
                assert!((fd - g[k]).abs() < 1e-6 * scale, "{energy:?} at {m}: ∂Ψ/∂F[{k}] = {} vs {fd}", g[k]);
            }
        }
    }
}

#[test]
fn analytic_hessians_match_finite_differences_and_project_to_psd() {
    for energy in ENERGIES {
        for m in samples() {
            let analytic = energy.hessian(&m, false);
            let h = 1e-6;
            for k in 0..4 {
                let mut e = Vector4::zeros();
                e[k] = h;
                let fd = (flat(&energy.gradient(&(m + unflat(&e)))) - flat(&energy.gradient(&(m - unflat(&e))))) / (2.0 * h);
                let scale = analytic.amax().max(1.0);
                assert!((fd - analytic.column(k)).amax() < 1e-5 * scale, "{energy:?} at {m}: column {k}\n{analytic}\nvs\n{fd}");
            }
            let projected = energy.hessian(&m, true);
            let eigenvalues = projected.symmetric_eigen().eigenvalues;
            assert!(eigenvalues.min() > -1e-10 * projected.amax(), "{energy:?}: projected Hessian has eigenvalue {}", eigenvalues.min());
            // Projection only removes negative curvature: H⁺ − H is PSD.
            let difference = (projected - analytic).symmetric_eigen().eigenvalues;
            assert!(difference.min() > -1e-10 * analytic.amax().max(1.0));
        }
    }
}

#[test]
fn rest_values_and_barriers() {
    let rotation = Matrix2::new(0.6, -0.8, 0.8, 0.6);
    assert!((DistortionEnergy::SymmetricDirichlet.energy(&rotation) - 4.0).abs() < 1e-12);
    assert!(DistortionEnergy::Arap.energy(&rotation).abs() < 1e-12);
    assert!((DistortionEnergy::Conformal.energy(&(rotation * 3.0)) - 2.0).abs() < 1e-12);
    let reflection = Matrix2::new(1.0, 0.0, 0.0, -1.0);
    assert_eq!(DistortionEnergy::SymmetricDirichlet.energy(&reflection), f64::INFINITY);
    assert_eq!(DistortionEnergy::Conformal.energy(&reflection), f64::INFINITY);
    assert!((DistortionEnergy::Arap.energy(&reflection) - 4.0).abs() < 1e-12);
}
