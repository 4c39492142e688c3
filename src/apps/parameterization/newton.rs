//! Projected Newton on Eq. 22 with any isotropic Ψ (Smith et al. 2019) and
//! the flip-avoiding line search of Smith & Schaefer 2015.
//!
//! Per face, with K_f = T_fᵗ G_f and F_f = K_f U_f, the gradient of
//! a_f Ψ(F_f) is a_f K_fᵗ ∂Ψ/∂F and its projected Hessian is
//! a_f Σ_k max(λ_k, 0) w_k w_kᵗ with w_k = K_fᵗ Q_k for the analytic
//! eigenpairs (λ_k, Q_k) of ∂²Ψ/∂F²; the stabilization λ ‖P_f D_f U_f‖² adds
//! 2 S_f ⊗ I₂ with S_f = L_f − a_f K_fᵗK_f. The Newton system, with one
//! vertex pinned (translations) and one coordinate of a second (rotations),
//! is solved by sparse Cholesky up to
//! [`DIRECT_NEWTON_UNKNOWNS`] unknowns (the Hessian's pattern never changes,
//! so the ordering and symbolic analysis are done once and every step only
//! refactors), and beyond by multigrid-preconditioned CG, inexactly
//! (relative tolerance ‖∇E‖/‖∇E₀‖ ≤ 0.1). After a full step the exact
//! Hessian is tried first, falling back to the projected one where it is not
//! positive definite or its step does not descend.
//!
//! Line search: both det F_f(t) and the polygon's vector area A_f(t) in 2D
//! are quadratic in the step t (the paper's remark in §7.2), so the largest
//! step keeping every face positive is the smallest positive root over the
//! faces; we start at 0.9 of it (or 1) and backtrack to Armijo's condition.

use super::{unit_area, unit_tutte, DistortionEnergy, FaceJacobians, Parameterization, SignedSvd};
use crate::assembly::BlockPattern;
use crate::error::SolveError;
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use crate::solve::{pcg_with, Amg, AmgOptions, LinearSolver, PcgControl, PcgOptions, PcgSolution, SparseCholesky};
use crate::sparse::Csr;
use nalgebra::Vector2;

/// After the exact Hessian fails, it is tried again once the gradient has
/// shrunk by this factor: far from the solution it fails step after step, and
/// each failure costs an assembly and (most of) a factorization.
const EXACT_RETRY_SHRINK: f64 = 0.1;

/// Newton systems with at most this many unknowns (2V) are solved by sparse
/// Cholesky; larger ones by multigrid CG, whose setup and memory scale better.
pub const DIRECT_NEWTON_UNKNOWNS: usize = 80_000;

/// Solves H x = rhs with the `fixed` unknowns held at 0 by Cholesky,
/// refactoring `factor` when H has its pattern and analysing H otherwise.
fn direct_solve(factor: &mut Option<SparseCholesky>, h: &Csr, fixed: &[bool], rhs: &[f64]) -> std::result::Result<PcgSolution, SolveError> {
    let a = crate::sparse::with_identity_rows(h, fixed);
    let factor = match factor {
        Some(f) => {
            match f.refactor(&a) {
                Ok(()) => {}
                Err(SolveError::DimensionMismatch(_)) => *f = SparseCholesky::new(&a)?,
                Err(e) => return Err(e),
            }
            f
        }
        None => factor.insert(SparseCholesky::new(&a)?),
    };
    let b: Vec<f64> = rhs.iter().zip(fixed).map(|(&r, &f)| if f { 0.0 } else { r }).collect();
    Ok(PcgSolution { x: factor.solve(&b)?, iterations: 0, residual: 0.0 })
}

/// Options of [`minimize_distortion`].
#[derive(Debug, Clone, PartialEq)]
pub struct NewtonOptions {
    /// Ψ of Eq. 22. Default symmetric Dirichlet.
    pub energy: DistortionEnergy,
    /// λ of Eq. 22. Default 1.
    pub lambda: f64,
    /// Stop when the energy gradient's L∞ norm (mesh at unit area) is below this. Default 1e-4.
    pub gradient_tolerance: f64,
    /// Newton iterations at most. Default 100.
    pub max_iterations: usize,
    /// Start from these parameter coordinates (mesh units) instead of the
    /// Tutte embedding; faces must not be flipped for barrier energies.
    pub initial: Option<Vec<Vector2<f64>>>,
    /// The Newton systems' solver; `Auto` factors up to [`DIRECT_NEWTON_UNKNOWNS`] unknowns.
    pub solver: LinearSolver,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        Self {
            energy: DistortionEnergy::SymmetricDirichlet,
            lambda: 1.0,
            gradient_tolerance: 1e-4,
            max_iterations: 100,
            initial: None,
            solver: LinearSolver::Auto,
        }
    }
}

/// Eq. 22 on the unit-area mesh: per-face data and the 2V×2V Hessian pattern.
struct Problem<'a> {
    mesh: &'a PolyMesh,
    energy: DistortionEnergy,
    jacobians: FaceJacobians,
    /// S_f = L_f − a_f K_fᵗK_f, row-major n_f × n_f per face.
    stabilization: Vec<Vec<f64>>,
    offsets: Vec<u32>,
    pattern: BlockPattern,
}

impl<'a> Problem<'a> {
    fn new(mesh: &'a PolyMesh, energy: DistortionEnergy, lambda: f64) -> Result<Self> {
        crate::dec::check_lambda(lambda)?;
        let jacobians = FaceJacobians::new(mesh)?;
        mesh.require_assemblable("the Newton Hessian", 2)?;
        let mut stabilization = Vec::with_capacity(mesh.face_count());
        let (mut x, mut scratch) = (Vec::new(), crate::local::Scratch::default());
        for (f, face) in mesh.faces().enumerate() {
            // λ (P_f D_f)ᵗ (P_f D_f) = L_f − a_f K_fᵗ K_f, row-major.
            mesh.face_positions_into(f, &mut x);
            let n = face.len();
            let mut s = vec![0.0; n * n];
            crate::local::laplacian_block(&x, lambda, &mut scratch, &mut s);
            let k = &jacobians.tangent_gradients[f];
            let a = jacobians.areas[f];
            for i in 0..n {
                for j in 0..n {
                    s[i * n + j] -= a * (k[(0, i)] * k[(0, j)] + k[(1, i)] * k[(1, j)]);
                }
            }
            stabilization.push(s);
        }
        // Unknowns 2v, 2v + 1 per vertex; each face's block is 2n_f × 2n_f.
        let (offsets, pattern) = crate::vector::vector_block_pattern(mesh);
        Ok(Self { mesh, energy, jacobians, stabilization, offsets, pattern })
    }

    fn face_uv(&self, face: &[u32], uv: &[Vector2<f64>], out: &mut Vec<Vector2<f64>>) {
        out.clear();
        out.extend(face.iter().map(|&v| uv[v as usize]));
    }

    /// λ‖P_f D_f U_f‖² = tr(U_fᵗ S_f U_f).
    fn stabilization_energy(&self, f: usize, u: &[Vector2<f64>]) -> f64 {
        let (s, n) = (&self.stabilization[f], u.len());
        let mut e = 0.0;
        for i in 0..n {
            for j in 0..n {
                e += s[i * n + j] * u[i].dot(&u[j]);
            }
        }
        e
    }

    /// E(U), +∞ when a barrier energy meets a face with det F_f ≤ 0.
    fn energy(&self, uv: &[Vector2<f64>]) -> f64 {
        let mut local = Vec::new();
        let mut total = 0.0;
        for (f, face) in self.mesh.faces().enumerate() {
            self.face_uv(face, uv, &mut local);
            total += self.stabilization_energy(f, &local);
            if !self.jacobians.degenerate[f] {
                let j = self.jacobians.jacobian(face, f, uv);
                total += self.jacobians.areas[f] * self.energy.energy(&j);
            }
        }
        total
    }

    /// ∇E (2V, interleaved) and the Hessian, per face projected to positive
    /// semi-definite when `projected`.
    fn gradient_and_hessian(&self, uv: &[Vector2<f64>], projected: bool) -> (Vec<f64>, crate::sparse::Csr) {
        let mut gradient = vec![0.0; 2 * uv.len()];
        let mut w: Vec<[f64; 8]> = Vec::new();
        let project = |l: f64| if projected { l.max(0.0) } else { l };
        let hessian = self.pattern.assemble(&self.offsets, |f, block| {
            let face = self.mesh.face(f);
            let n = face.len();
            let (k, a, s) = (&self.jacobians.tangent_gradients[f], self.jacobians.areas[f], &self.stabilization[f]);
            // A degenerate rest face (K_f = 0) contributes its stabilization
            // only: Ψ at F = 0 is infinite for barrier energies.
            let (p, pairs) = if self.jacobians.degenerate[f] {
                (nalgebra::Matrix2::zeros(), [(0.0, nalgebra::Matrix2::zeros()); 4])
            } else {
                let svd = SignedSvd::new(&self.jacobians.jacobian(face, f, uv));
                (svd.compose(&self.energy.sigma_gradient(&svd.sigma)), self.energy.hessian_eigensystem(&svd))
            };
            // w_k = K_fᵗ Q_k (n_f × 2), stored per corner for the four k.
            w.clear();
            for i in 0..n {
                let mut row = [0.0; 8];
                for (kk, (_, q)) in pairs.iter().enumerate() {
                    for c in 0..2 {
                        row[2 * kk + c] = k[(0, i)] * q[(0, c)] + k[(1, i)] * q[(1, c)];
                    }
                }
                w.push(row);
            }
            let m = 2 * n;
            for i in 0..n {
                for c in 0..2 {
                    let g = a * (k[(0, i)] * p[(0, c)] + k[(1, i)] * p[(1, c)])
                        + 2.0 * (0..n).map(|j| s[i * n + j] * uv[face[j] as usize][c]).sum::<f64>();
                    gradient[2 * face[i] as usize + c] += g;
                    for j in 0..n {
                        for d in 0..2 {
                            let mut h: f64 = pairs
                                .iter()
                                .enumerate()
                                .map(|(kk, (lambda, _))| project(*lambda) * w[i][2 * kk + c] * w[j][2 * kk + d])
                                .sum();
                            h *= a;
                            if c == d {
                                h += 2.0 * s[i * n + j];
                            }
                            block[(2 * i + c) * m + 2 * j + d] = h;
                        }
                    }
                }
            }
        });
        (gradient, hessian)
    }

    /// The largest t ≤ 1 keeping det F_f(U + t d) and the 2D vector area of
    /// every face positive, times 0.9 when it binds (Smith & Schaefer 2015).
    fn max_step(&self, uv: &[Vector2<f64>], d: &[Vector2<f64>]) -> f64 {
        let mut t_max = f64::INFINITY;
        for (f, face) in self.mesh.faces().enumerate() {
            // A degenerate rest face has neither a deformation gradient nor
            // an orientation to keep.
            if self.jacobians.degenerate[f] {
                continue;
            }
            let (j, dj) = (self.jacobians.jacobian(face, f, uv), self.jacobians.jacobian(face, f, d));
            // det(J + t dJ) = det J + t (J₀₀dJ₁₁ + dJ₀₀J₁₁ − J₀₁dJ₁₀ − dJ₀₁J₁₀) + t² det dJ.
            let linear = j[(0, 0)] * dj[(1, 1)] + dj[(0, 0)] * j[(1, 1)] - j[(0, 1)] * dj[(1, 0)] - dj[(0, 1)] * j[(1, 0)];
            t_max = t_max.min(first_positive_root(j.determinant(), linear, dj.determinant()));
            // 2 A(U + t d) = Σ (u_i + t d_i) × (u_{i+1} + t d_{i+1}).
            let (mut c0, mut c1, mut c2) = (0.0, 0.0, 0.0);
            for (i, &v) in face.iter().enumerate() {
                let w = face[(i + 1) % face.len()] as usize;
                let (u0, u1, d0, d1) = (uv[v as usize], uv[w], d[v as usize], d[w]);
                c0 += u0.perp(&u1);
                c1 += u0.perp(&d1) + d0.perp(&u1);
                c2 += d0.perp(&d1);
            }
            t_max = t_max.min(first_positive_root(c0, c1, c2));
        }
        if t_max > 1.0 {
            1.0
        } else {
            0.9 * t_max
        }
    }
}

/// The smallest t > 0 with c0 + c1 t + c2 t² = 0 (c0 > 0), or +∞.
fn first_positive_root(c0: f64, c1: f64, c2: f64) -> f64 {
    if c0 <= 0.0 {
        return 0.0;
    }
    let scale = c0.abs().max(c1.abs()).max(c2.abs());
    if c2.abs() <= 1e-14 * scale {
        return if c1 < 0.0 { -c0 / c1 } else { f64::INFINITY };
    }
    let disc = c1 * c1 - 4.0 * c0 * c2;
    if disc < 0.0 {
        return f64::INFINITY;
    }
    // Stable roots: q = −(c1 + sign(c1)√disc)/2, roots q/c2 and c0/q.
    let q = -0.5 * (c1 + c1.signum() * disc.sqrt());
    [q / c2, if q != 0.0 { c0 / q } else { f64::INFINITY }].into_iter().filter(|&t| t > 0.0).fold(f64::INFINITY, f64::min)
}

/// Minimizes Eq. 22 with Ψ = `options.energy` by projected Newton from the
/// Tutte embedding (or `options.initial`), on the mesh at unit area.
pub fn minimize_distortion(mesh: &PolyMesh, options: &NewtonOptions) -> Result<Parameterization> {
    mesh.require_solvable("distortion minimization", 2)?;
    if let Some(parts) = super::disk_without_isolated(mesh)? {
        let disk = super::disk_mesh(&parts, mesh);
        let initial = match &options.initial {
            Some(initial) if initial.len() != mesh.vertex_count() => {
                return Err(Error::InvalidArgument(format!(
                    "{} initial parameter points for {} vertices",
                    initial.len(),
                    mesh.vertex_count()
                )))
            }
            Some(initial) => Some(parts.parts()[0].vertices.iter().map(|&v| initial[v as usize]).collect()),
            None => None,
        };
        let result = minimize_distortion(disk, &NewtonOptions { initial, ..options.clone() })?;
        return Ok(Parameterization { uv: super::scatter_uv(&parts, result.uv.clone()), ..result });
    }
    let (unit, scale) = unit_area(mesh)?;
    let problem = Problem::new(&unit, options.energy, options.lambda)?;
    let n = unit.vertex_count();
    let mut uv = match &options.initial {
        Some(initial) if initial.len() != n => {
            return Err(Error::InvalidArgument(format!("{} initial parameter points for {n} vertices", initial.len())))
        }
        Some(initial) => initial.iter().map(|u| u * scale).collect(),
        None => unit_tutte(&unit)?,
    };
    let mut e = problem.energy(&uv);
    if !e.is_finite() {
        return Err(Error::InvalidArgument("the initial parameterization has flipped or degenerate faces".into()));
    }
    let mut energies = vec![e];
    // The energy is invariant under rigid motions of the plane. Vertex 0 is
    // held (translations), and so is the direction from it to the farthest
    // vertex (rotations): uv is turned about vertex 0 until that direction is
    // +x, the far vertex's y is held, and the turn is undone at the end.
    // Without the second pin the Hessian is singular along the rotation, and
    // the exact Hessian, whose curvature there is g·(u − u₀), goes indefinite
    // near every solution: Newton then falls back to the projected Hessian
    // and converges only linearly.
    let far = (0..n).max_by(|&a, &b| (uv[a] - uv[0]).norm().total_cmp(&(uv[b] - uv[0]).norm())).unwrap_or(0);
    let (origin, reach) = (uv[0], uv[far] - uv[0]);
    let turn = nalgebra::Rotation2::new(reach.y.atan2(reach.x));
    uv.iter_mut().for_each(|u| *u = origin + turn.inverse() * (*u - origin));
    let mut fixed = vec![false; 2 * n];
    fixed[0] = true;
    fixed[1] = true;
    if far != 0 {
        fixed[2 * far + 1] = true;
    }
    if options.energy == DistortionEnergy::Conformal {
        // MIPS is scale invariant but the stabilization is not, so the energy
        // would shrink the map forever: hold the far vertex entirely, as LSCM
        // does (scale and rotation fixed).
        fixed[2 * far] = true;
    }
    let (mut iterations, mut linear_iterations) = (0, 0);
    let amg = AmgOptions::vector();
    let mut first_norm: Option<f64> = None;
    // Per-face projection makes every step a descent step, but where it
    // clamps at the minimum (compressed faces' twist modes) convergence is only
    // linear. So after a full step we try the exact Hessian, and fall back to
    // the projected one when CG meets negative curvature or the step does not
    // descend (Longva et al. 2023 discuss this trade).
    let mut exact = false;
    // Gradient norm below which the exact Hessian is tried again ([`EXACT_RETRY_SHRINK`]).
    let mut exact_retry_below = f64::INFINITY;
    let direct = options.solver.factors(2 * n, DIRECT_NEWTON_UNKNOWNS);
    let mut factor: Option<SparseCholesky> = None;
    let gradient_norm = loop {
        let (gradient, projected) = problem.gradient_and_hessian(&uv, true);
        let norm = gradient.iter().fold(0.0f64, |m, g| m.max(g.abs()));
        let first_norm = *first_norm.get_or_insert_with(|| gradient.iter().map(|g| g * g).sum::<f64>().sqrt().max(f64::MIN_POSITIVE));
        if norm < options.gradient_tolerance || iterations >= options.max_iterations {
            break norm;
        }
        // Inexact Newton: relative CG tolerance ‖∇E‖/‖∇E₀‖, at most 0.1, so
        // early steps are cheap and the last ones converge superlinearly.
        let relative = (gradient.iter().map(|g| g * g).sum::<f64>().sqrt() / first_norm).clamp(1e-10, 0.1);
        let pcg = PcgOptions { tolerance: relative, ..PcgOptions::default() };
        // H d = −g with vertex 0 held (the energy is translation invariant),
        // preconditioned by multigrid on the projected Hessian in both cases.
        let rhs: Vec<f64> = gradient.iter().map(|g| -g).collect();
        let preconditioner = if direct { None } else { Some(Amg::new(&projected, &amg)?) };
        let mut solve = |h: &Csr| match &preconditioner {
            None => direct_solve(&mut factor, h, &fixed, &rhs),
            Some(p) => pcg_with(h, &rhs, None, p, &pcg, PcgControl { fixed: Some(&fixed), ..PcgControl::default() }),
        };
        let descends = |x: &[f64]| gradient.iter().zip(x).map(|(g, x)| g * x).sum::<f64>() < 0.0;
        exact &= norm <= exact_retry_below;
        let mut attempt = if exact { solve(&problem.gradient_and_hessian(&uv, false).1) } else { solve(&projected) };
        if exact && !attempt.as_ref().is_ok_and(|s| descends(&s.x)) {
            exact = false;
            exact_retry_below = EXACT_RETRY_SHRINK * norm;
            attempt = solve(&projected);
        }
        let solution = attempt?;
        linear_iterations += solution.iterations;
        let d: Vec<Vector2<f64>> = solution.x.chunks_exact(2).map(|c| Vector2::new(c[0], c[1])).collect();
        let slope: f64 = gradient.iter().zip(&solution.x).map(|(g, x)| g * x).sum();
        // Backtracking from the flip-free step to Armijo's condition.
        let mut t = if options.energy.is_barrier() { problem.max_step(&uv, &d) } else { 1.0 };
        let mut accepted = None;
        for _ in 0..60 {
            let trial: Vec<Vector2<f64>> = uv.iter().zip(&d).map(|(u, d)| u + d * t).collect();
            let trial_energy = problem.energy(&trial);
            if trial_energy <= e + 1e-4 * t * slope.min(0.0) {
                accepted = Some((trial, trial_energy));
                break;
            }
            t *= 0.5;
        }
        iterations += 1;
        match accepted {
            Some((trial, trial_energy)) => {
                uv = trial;
                e = trial_energy;
                energies.push(e);
                exact = t == 1.0;
            }
            // The exact Hessian's step failed: retry projected.
            None if exact => {
                exact = false;
                exact_retry_below = EXACT_RETRY_SHRINK * norm;
            }
            // No decrease along the Newton direction at machine precision: converged as far as it goes.
            None => break norm,
        }
    };
    uv.iter_mut().for_each(|u| *u = origin + turn * (*u - origin));
    Ok(Parameterization::scaled_back(
        uv,
        scale,
        iterations,
        energies,
        gradient_norm,
        linear_iterations,
        problem.jacobians.degenerate_count(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_positive_root_is_the_smallest_positive_one() {
        // (1 − 2t)(1 − t/2) = 1 − 2.5t + t²: roots 0.5 and 2.
        assert!((first_positive_root(1.0, -2.5, 1.0) - 0.5).abs() < 1e-15);
        // (1 + t)(1 − t/4): roots −1 and 4.
        assert!((first_positive_root(1.0, 0.75, -0.25) - 4.0).abs() < 1e-14);
        // Linear, 1 − 4t; and no real root, 1 + t².
        assert!((first_positive_root(1.0, -4.0, 0.0) - 0.25).abs() < 1e-15);
        assert_eq!(first_positive_root(1.0, 0.0, 1.0), f64::INFINITY);
        assert_eq!(first_positive_root(1.0, 2.0, 0.0), f64::INFINITY);
        // Not positive at t = 0: no step at all.
        assert_eq!(first_positive_root(0.0, -1.0, 1.0), 0.0);
    }

    /// The first t in (0, 2] where face f's Jacobian determinant or its
    /// polygon's signed area in the plane stops being positive, found by
    /// evaluating both along uv + t d (sampled, then bisected).
    fn first_flip(problem: &Problem<'_>, uv: &[Vector2<f64>], d: &[Vector2<f64>]) -> f64 {
        let positive = |t: f64| -> bool {
            let trial: Vec<Vector2<f64>> = uv.iter().zip(d).map(|(u, d)| u + d * t).collect();
            super::super::flipped_faces(problem.mesh, &trial).is_empty()
                && problem.mesh.faces().enumerate().all(|(f, face)| problem.jacobians.jacobian(face, f, &trial).determinant() > 0.0)
        };
        let steps = 4000;
        let Some(k) = (1..=steps).find(|&k| !positive(2.0 * k as f64 / steps as f64)) else { return f64::INFINITY };
        let (mut lo, mut hi) = (2.0 * (k - 1) as f64 / steps as f64, 2.0 * k as f64 / steps as f64);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if positive(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        hi
    }

    #[test]
    fn the_step_stops_short_of_the_first_flip_of_any_face() {
        // Zigzag quads (half of them non-convex) and hexagons, mapped by a
        // shear with rotation (every Jacobian entry non-zero) and moved along
        // pseudo-random directions: the step is 0.9 of the first t at which a
        // face's Jacobian or its polygon flips, or the full step when no face
        // flips before t = 1.
        let mut seed = 7u64;
        let mut random = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let (mut limited, mut full) = (0, 0);
        for mesh in [crate::generate::grid_zigzag(3, 3, 0.35), crate::generate::grid_hexagons(3)] {
            let problem = Problem::new(&mesh, DistortionEnergy::SymmetricDirichlet, 1.0).unwrap();
            let uv: Vec<Vector2<f64>> =
                mesh.positions().iter().map(|p| Vector2::new(1.2 * p.x + 0.5 * p.y, -0.4 * p.x + 0.9 * p.y)).collect();
            assert!(first_flip(&problem, &uv, &vec![Vector2::zeros(); uv.len()]).is_infinite(), "the start flips nothing");
            for trial in 0..40 {
                let size = 0.1 + 0.15 * (trial % 8) as f64;
                let d: Vec<Vector2<f64>> = uv.iter().map(|_| Vector2::new(random(), random()) * size).collect();
                let flip = first_flip(&problem, &uv, &d);
                let step = problem.max_step(&uv, &d);
                if flip > 1.0 {
                    full += 1;
                    assert_eq!(step, 1.0, "trial {trial}: no flip before t = 1, yet the step is {step}");
                } else {
                    limited += 1;
                    assert!((step - 0.9 * flip).abs() < 1e-9, "trial {trial}: step {step}, 0.9 of the first flip {}", 0.9 * flip);
                }
            }
        }
        // Measured: 61 limited, 19 full.
        assert!(limited > 30 && full > 9, "{limited} limited steps, {full} full ones");
    }
}
