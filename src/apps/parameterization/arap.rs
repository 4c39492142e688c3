//! As-Rigid-As-Possible parameterization (Liu et al. 2008) with the polygon
//! deformation gradient: Eq. 22 with Ψ(F) = ‖F − R‖², R the closest rotation.
//! The local step takes R_f from F_f; the global step solves
//! Σ_f (a_f G_fᵗG_f + λ D_fᵗP_fᵗP_f D_f) U = Σ_f a_f G_fᵗ T_f R_f,
//! whose matrix is the polygon Laplacian (Eq. 14), fixed: up to
//! [`DIRECT_ARAP_VERTICES`] it is factored once by sparse Cholesky (one vertex
//! pinned) and every iteration costs two substitutions; beyond, one multigrid
//! hierarchy serves every iteration (warm-started CG).

use super::{closest_rotation, unit_area, unit_tutte, FaceJacobians, Parameterization};
use crate::dec;
use crate::error::Result;
use crate::mesh::PolyMesh;
use crate::solve::{AmgOptions, LinearSolver, PcgOptions, PreconditionerKind, PreparedSolve, PreparedSolver, SparseCholesky};

/// Options of [`arap`].
#[derive(Debug, Clone, PartialEq)]
pub struct ArapOptions {
    /// λ of Eq. 22. Default 1.
    pub lambda: f64,
    /// Stop when the energy gradient's L∞ norm (mesh at unit area) is below this. Default 1e-4.
    pub gradient_tolerance: f64,
    /// Local/global iterations at most. Default 200.
    pub max_iterations: usize,
    /// The global step's solver; `Auto` factors up to [`DIRECT_ARAP_VERTICES`].
    pub solver: LinearSolver,
}

impl Default for ArapOptions {
    fn default() -> Self {
        Self { lambda: 1.0, gradient_tolerance: 1e-4, max_iterations: 200, solver: LinearSolver::Auto }
    }
}

/// Meshes with at most this many vertices factor the global step's Laplacian
/// once (sparse Cholesky); larger ones solve it by multigrid CG.
pub const DIRECT_ARAP_VERTICES: usize = 60_000;

/// ARAP parameterization (local/global), started from the Tutte embedding.
pub fn arap(mesh: &PolyMesh, options: &ArapOptions) -> Result<Parameterization> {
    mesh.require_solvable("ARAP", 1)?;
    if let Some(parts) = super::disk_without_isolated(mesh)? {
        let result = arap(super::disk_mesh(&parts, mesh), options)?;
        return Ok(Parameterization { uv: super::scatter_uv(&parts, result.uv.clone()), ..result });
    }
    let (unit, scale) = unit_area(mesh)?;
    let ops = FaceJacobians::new(&unit)?;
    let mut solver = PreparedSolver::new(dec::laplacian(&unit, options.lambda)?, PreconditionerKind::Amg, &AmgOptions::default())?;
    let n = unit.vertex_count();
    let mut uv = unit_tutte(&unit)?;
    let mut energies = Vec::new();
    let mut gradient_norm: f64;
    let (mut iterations, mut linear_iterations) = (0, 0);
    let mut warm: [Option<Vec<f64>>; 2] = [None, None];
    // Vertex 0 pinned: definite, and with b ⊥ 1 its solutions solve the singular system too.
    let mut vertex_zero = vec![false; n];
    vertex_zero[0] = true;
    let factor = if options.solver.factors(n, DIRECT_ARAP_VERTICES) {
        Some(SparseCholesky::new(&crate::sparse::with_identity_rows(solver.matrix(), &vertex_zero))?)
    } else {
        None
    };
    loop {
        // Local step: closest rotations; energy and right-hand side Σ a_f G_fᵗ T_f R_f.
        let mut rhs = vec![[0.0; 2]; n];
        let mut energy = 0.0;
        // Σ_f a_f ‖F_f‖², subtracted from Uᵗ L U below to leave λ‖P D U‖².
        let mut in_plane = 0.0;
        for (f, face) in unit.faces().enumerate() {
            if ops.degenerate[f] {
                continue;
            }
            let j = ops.jacobian(face, f, &uv);
            let r = closest_rotation(&j);
            energy += ops.areas[f] * (j - r).norm_squared();
            in_plane += ops.areas[f] * j.norm_squared();
            let g = &ops.tangent_gradients[f];
            for (i, &v) in face.iter().enumerate() {
                for c in 0..2 {
                    rhs[v as usize][c] += ops.areas[f] * (g[(0, i)] * r[(0, c)] + g[(1, i)] * r[(1, c)]);
                }
            }
        }
        // Gradient of the energy at fixed rotations, 2 (L U − b), and Uᵗ L U
        // (in-plane part plus the stabilization), from one product per coordinate.
        let l = solver.matrix();
        gradient_norm = 0.0;
        let mut quadratic = 0.0;
        for c in 0..2 {
            let u: Vec<f64> = uv.iter().map(|p| p[c]).collect();
            let lu = crate::sparse::mul_vec(l, &u);
            gradient_norm = lu.iter().zip(&rhs).fold(gradient_norm, |m, (a, b)| m.max(2.0 * (a - b[c]).abs()));
            quadratic += u.iter().zip(&lu).map(|(a, b)| a * b).sum::<f64>();
        }
        energy += quadratic - in_plane;
        energies.push(energy);
        if gradient_norm < options.gradient_tolerance || iterations >= options.max_iterations {
            break;
        }
        // Global step.
        for c in 0..2 {
            let mut b: Vec<f64> = rhs.iter().map(|r| r[c]).collect();
            let mean = b.iter().sum::<f64>() / n as f64;
            b.iter_mut().for_each(|x| *x -= mean);
            // The global step need not be exact: CG from the previous U only
            // lowers the quadratic, so the energy still decreases. Solving to
            // |r| ≤ ¼ of the gradient tolerance (at most 1e-6 relative) keeps
            // the final |∇E|∞ reachable: 36% less time at 58k vertices, same
            // iterations and gradient.
            let x = match &factor {
                Some(factor) => {
                    // Exact; then the previous solution's mean (the singular system's free constant).
                    b[0] = 0.0;
                    let mut x = factor.solve(&b)?;
                    let before = uv.iter().map(|p| p[c]).sum::<f64>() / n as f64;
                    let shift = before - x.iter().sum::<f64>() / n as f64;
                    x.iter_mut().for_each(|v| *v += shift);
                    x
                }
                None => {
                    let norm = b.iter().map(|x| x * x).sum::<f64>().sqrt().max(f64::MIN_POSITIVE);
                    let tolerance = (0.25 * options.gradient_tolerance / norm).clamp(1e-12, 1e-6);
                    let pcg = PcgOptions { tolerance, constant_nullspace: true, ..PcgOptions::default() };
                    let request = PreparedSolve { initial_guess: warm[c].as_deref(), ..Default::default() };
                    let solution = solver.solve_with(&b, &pcg, request)?;
                    linear_iterations += solution.iterations;
                    solution.x
                }
            };
            uv.iter_mut().zip(&x).for_each(|(u, x)| u[c] = *x);
            warm[c] = Some(x);
        }
        iterations += 1;
    }
    Ok(Parameterization::scaled_back(uv, scale, iterations, energies, gradient_norm, linear_iterations, ops.degenerate_count()))
}
