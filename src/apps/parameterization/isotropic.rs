//! Isotropic distortion energies Ψ(F) of a 2×2 deformation gradient (§6.1,
//! Eq. 22), their gradients, and their Hessians with the analytic
//! eigensystems of Smith, de Goes & Kim 2019 (*Analytic Eigensystems for
//! Isotropic Distortion Energies*), so the projection to positive
//! semi-definite is a clamp of four eigenvalues, never a numeric 4×4
//! eigen-decomposition.
//!
//! With the signed SVD F = U Σ Vᵗ (U, V rotations, σ₁ ≥ |σ₂|, σ₂ < 0 for
//! reflections), the Hessian ∂²Ψ/∂F² has the eigenvectors
//! - twist T = U [0 −1; 1 0] Vᵗ / √2, eigenvalue (Ψ₁ + Ψ₂) / (σ₁ + σ₂);
//! - flip L = U [0 1; 1 0] Vᵗ / √2, eigenvalue (Ψ₁ − Ψ₂) / (σ₁ − σ₂);
//! - two scalings U diag(e) Vᵗ, e the eigenvectors of the 2×2 Hessian
//!   ∂²Ψ/∂σ², with its eigenvalues,
//!
//! where Ψᵢ = ∂Ψ/∂σᵢ. Each energy below gives the twist and flip values in
//! closed forms that stay finite when σ₁ = σ₂.

use nalgebra::{Matrix2, Matrix4, SymmetricEigen, Vector2, Vector4};

/// The signed singular value decomposition F = U diag(σ) Vᵗ of a 2×2 matrix
/// with U, V rotations, σ₁ ≥ |σ₂|, and σ₂ of the sign of det F.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignedSvd {
    /// U (a rotation).
    pub u: Matrix2<f64>,
    /// σ₁ ≥ |σ₂|.
    pub sigma: Vector2<f64>,
    /// V (a rotation).
    pub v: Matrix2<f64>,
}

fn rotation(angle: f64) -> Matrix2<f64> {
    let (s, c) = angle.sin_cos();
    Matrix2::new(c, -s, s, c)
}

impl SignedSvd {
    /// Closed form: F = [a b; c d] splits into a similarity with (E, H) =
    /// ((a+d)/2, (c−b)/2) and an anti-similarity with (F, G) = ((a−d)/2,
    /// (c+b)/2); σ = |(E, H)| ± |(F, G)| and the angles are the half sum and
    /// half difference of their arguments.
    pub fn new(m: &Matrix2<f64>) -> Self {
        let (a, b, c, d) = (m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
        let (e, h) = ((a + d) / 2.0, (c - b) / 2.0);
        let (f, g) = ((a - d) / 2.0, (c + b) / 2.0);
        let (q, r) = (e.hypot(h), f.hypot(g));
        let (a1, a2) = (g.atan2(f), h.atan2(e));
        let (theta, phi) = ((a2 - a1) / 2.0, (a2 + a1) / 2.0);
        Self { u: rotation(phi), sigma: Vector2::new(q + r, q - r), v: rotation(-theta) }
    }

    /// U diag(x) Vᵗ.
    pub fn compose(&self, x: &Vector2<f64>) -> Matrix2<f64> {
        self.u * Matrix2::from_diagonal(x) * self.v.transpose()
    }
}

/// An isotropic distortion energy Ψ(σ₁, σ₂) of Eq. 22.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DistortionEnergy {
    /// Symmetric Dirichlet (Smith & Schaefer 2015): ‖F‖² + ‖F⁻¹‖², 4 at a
    /// rotation, infinite on degenerate faces.
    #[default]
    SymmetricDirichlet,
    /// As-Rigid-As-Possible: ‖F − R‖² = (σ₁ − 1)² + (σ₂ − 1)² (signed σ₂, so
    /// reflections cost).
    Arap,
    /// MIPS conformal energy (Hormann & Greiner 2000): σ₁/σ₂ + σ₂/σ₁ =
    /// ‖F‖² / det F, 2 for a similarity, infinite on degenerate faces. Scale
    /// invariant, so [`super::minimize_distortion`] holds two vertices.
    Conformal,
}

impl DistortionEnergy {
    /// Whether the energy is infinite on degenerate faces (the line search must keep det F > 0).
    pub fn is_barrier(self) -> bool {
        !matches!(self, Self::Arap)
    }

    /// Ψ(σ). Barrier energies are +∞ for σ₂ ≤ 0.
    pub fn value(self, s: &Vector2<f64>) -> f64 {
        let (a, b) = (s[0], s[1]);
        if self.is_barrier() && b <= 0.0 {
            return f64::INFINITY;
        }
        match self {
            Self::SymmetricDirichlet => a * a + b * b + 1.0 / (a * a) + 1.0 / (b * b),
            Self::Arap => (a - 1.0).powi(2) + (b - 1.0).powi(2),
            Self::Conformal => a / b + b / a,
        }
    }

    /// (Ψ₁, Ψ₂) = ∂Ψ/∂σ.
    pub fn sigma_gradient(self, s: &Vector2<f64>) -> Vector2<f64> {
        let (a, b) = (s[0], s[1]);
        match self {
            Self::SymmetricDirichlet => Vector2::new(2.0 * a - 2.0 / a.powi(3), 2.0 * b - 2.0 / b.powi(3)),
            Self::Arap => Vector2::new(2.0 * (a - 1.0), 2.0 * (b - 1.0)),
            Self::Conformal => Vector2::new(1.0 / b - b / (a * a), 1.0 / a - a / (b * b)),
        }
    }

    /// ∂²Ψ/∂σ².
    pub fn sigma_hessian(self, s: &Vector2<f64>) -> Matrix2<f64> {
        let (a, b) = (s[0], s[1]);
        match self {
            Self::SymmetricDirichlet => Matrix2::new(2.0 + 6.0 / a.powi(4), 0.0, 0.0, 2.0 + 6.0 / b.powi(4)),
            Self::Arap => Matrix2::identity() * 2.0,
            Self::Conformal => {
                let off = -1.0 / (a * a) - 1.0 / (b * b);
                Matrix2::new(2.0 * b / a.powi(3), off, off, 2.0 * a / b.powi(3))
            }
        }
    }

    /// Twist eigenvalue (Ψ₁ + Ψ₂) / (σ₁ + σ₂), in closed form.
    pub fn twist(self, s: &Vector2<f64>) -> f64 {
        let (a, b) = (s[0], s[1]);
        match self {
            Self::SymmetricDirichlet => 2.0 - 2.0 * (a * a - a * b + b * b) / (a * b).powi(3),
            Self::Arap => 2.0 - 4.0 / (a + b),
            Self::Conformal => -((a - b) / (a * b)).powi(2),
        }
    }

    /// Flip eigenvalue (Ψ₁ − Ψ₂) / (σ₁ − σ₂), in closed form.
    pub fn flip(self, s: &Vector2<f64>) -> f64 {
        let (a, b) = (s[0], s[1]);
        match self {
            Self::SymmetricDirichlet => 2.0 + 2.0 * (a * a + a * b + b * b) / (a * b).powi(3),
            Self::Arap => 2.0,
            Self::Conformal => ((a + b) / (a * b)).powi(2),
        }
    }

    /// Ψ(F).
    pub fn energy(self, f: &Matrix2<f64>) -> f64 {
        self.value(&SignedSvd::new(f).sigma)
    }

    /// ∂Ψ/∂F = U diag(Ψ₁, Ψ₂) Vᵗ.
    pub fn gradient(self, f: &Matrix2<f64>) -> Matrix2<f64> {
        let svd = SignedSvd::new(f);
        svd.compose(&self.sigma_gradient(&svd.sigma))
    }

    /// The eigenpairs (λ_k, Q_k) of ∂²Ψ/∂F², Q_k of unit Frobenius norm.
    pub fn hessian_eigensystem(self, svd: &SignedSvd) -> [(f64, Matrix2<f64>); 4] {
        let s = &svd.sigma;
        let scaling = SymmetricEigen::new(self.sigma_hessian(s));
        let r = std::f64::consts::FRAC_1_SQRT_2;
        let twist = svd.u * Matrix2::new(0.0, -r, r, 0.0) * svd.v.transpose();
        let flip = svd.u * Matrix2::new(0.0, r, r, 0.0) * svd.v.transpose();
        let e0: Vector2<f64> = scaling.eigenvectors.column(0).into();
        let e1: Vector2<f64> = scaling.eigenvectors.column(1).into();
        [
            (scaling.eigenvalues[0], svd.compose(&e0)),
            (scaling.eigenvalues[1], svd.compose(&e1)),
            (self.twist(s), twist),
            (self.flip(s), flip),
        ]
    }

    /// ∂²Ψ/∂F² as a 4×4 matrix on vec F = (F₀₀, F₀₁, F₁₀, F₁₁), with the
    /// eigenvalues clamped at zero when `project` (positive semi-definite).
    pub fn hessian(self, f: &Matrix2<f64>, project: bool) -> Matrix4<f64> {
        let mut h = Matrix4::zeros();
        for (lambda, q) in self.hessian_eigensystem(&SignedSvd::new(f)) {
            let lambda = if project { lambda.max(0.0) } else { lambda };
            let v = Vector4::new(q[(0, 0)], q[(0, 1)], q[(1, 0)], q[(1, 1)]);
            h += v * v.transpose() * lambda;
        }
        h
    }
}
