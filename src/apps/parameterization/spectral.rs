//! Spectral conformal parameterization (Mullen, Tong, Alliez & Desbrun
//! 2008) with the polygon Laplacian, as in the paper's Figs. 7 and 10.
//!
//! The conformal energy is E_C(U) = E_D(U) − 𝒜(U): the Dirichlet energy
//! ½ Σ_c u_cᵗ L u_c (Eq. 14 per coordinate) minus the parameter area. The
//! area of a 2D polygon is ½ Σ_i u_i × u_{i+1}, quadratic in its corners, and
//! summed over the faces only the boundary edges survive: its gradient lives
//! on the boundary vertices. So 2 E_C = Uᵗ L_C U with L_C = L ⊗ I₂ − M_𝒜.
//! The map is the smallest non-trivial solution of L_C U = σ B U, B the
//! indicator of the boundary coordinates, with U B-orthogonal to the
//! translations (the Fiedler vector of Mullen et al.); it comes with its
//! rotation by 90°, which has the same σ.
//!
//! Commentary: B is singular, so the eigen-solver is inverse subspace
//! iteration (each step one block-multigrid-preconditioned solve per block
//! vector) rather than LOBPCG. The start block is the Tutte map z and its
//! rotation iz, already close to the answer: one or two block iterations.

use super::{unit_area, unit_tutte};
use crate::dec;
use crate::error::Result;
use crate::mesh::PolyMesh;
use crate::solve::{
    factored_inverse_subspace_iteration, inverse_subspace_iteration, AmgOptions, EigenOptions, LinearSolver, PcgOptions,
    PreconditionerKind, PreparedSolver, SparseCholesky,
};
use crate::sparse::{csr_from_parts, Csr};
use nalgebra::Vector2;

/// Options of [`spectral_conformal`].
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralOptions {
    /// λ of the Laplacian (Eq. 14). Default 0.01: the stabilization counts
    /// in the Dirichlet energy but measures no area, so on non-planar faces it
    /// pulls the map away from conformal (the accuracy report measures the
    /// mean σ₁/σ₂ at several λ); smaller λ costs more CG iterations.
    pub lambda: f64,
    /// The area term of the conformal energy. Default [`AreaTerm::DeformationGradient`].
    pub area: AreaTerm,
    /// Eigen-residual tolerance ‖L_C u − σ B u‖ ≤ tolerance ‖L_C‖∞ ‖u‖. Default 1e-8.
    pub tolerance: f64,
    /// Block iterations at most. Default 200.
    pub max_iterations: usize,
    /// How the inverse iteration solves with L_C: [`LinearSolver::Auto`]
    /// factors up to [`DIRECT_SPECTRAL_UNKNOWNS`] (2V) unknowns.
    pub solver: LinearSolver,
}

/// Conformal energy matrices with at most this many unknowns (2V) are
/// factored once by sparse Cholesky (exact solves, a handful of block
/// iterations); larger ones use multigrid CG, whose memory grows linearly.
pub const DIRECT_SPECTRAL_UNKNOWNS: usize = 160_000;

impl Default for SpectralOptions {
    fn default() -> Self {
        Self { lambda: 0.01, area: AreaTerm::default(), tolerance: 1e-8, max_iterations: 200, solver: LinearSolver::Auto }
    }
}

/// How the conformal energy E_D − 𝒜 measures the parameter area 𝒜.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AreaTerm {
    /// Σ_f a_f det F_f, the area seen by the deformation gradient: per face
    /// E_D − 𝒜 is then a_f times the anti-conformal part of F_f plus the
    /// stabilization, positive semi-definite for every λ ≥ 0, and on
    /// triangles exactly Mullen et al.'s energy.
    #[default]
    DeformationGradient,
    /// The polygons' 2D vector areas, whose sum reduces to the boundary
    /// (the paper's "gradient of the polygonal areas on boundary
    /// vertices"). Indefinite for λ < 1 on hexagons and non-convex faces.
    PolygonAreas,
}

/// A spectral conformal map.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralConformal {
    /// Parameter coordinates per vertex, scaled to the mesh's area (mesh units).
    pub uv: Vec<Vector2<f64>>,
    /// σ of the Fiedler pair (mesh at unit area).
    pub eigenvalue: f64,
    /// Block iterations of the eigen-solver.
    pub iterations: usize,
    /// CG iterations summed over every solve.
    pub linear_iterations: usize,
}

/// L_C = L ⊗ I₂ − M_𝒜 (2V × 2V, unknowns 2v, 2v + 1), with uᵗ M_𝒜 u twice the
/// parameter area.
pub fn conformal_energy_matrix(mesh: &PolyMesh, lambda: f64, area: AreaTerm) -> Result<Csr> {
    let l = dec::laplacian(mesh, lambda)?;
    let n = mesh.vertex_count();
    let mut entries: Vec<(u32, u32, f64)> = Vec::with_capacity(2 * l.nnz() + 8 * mesh.face_offsets().len());
    for (i, row) in l.outer_iterator().enumerate() {
        for (j, &v) in row.iter() {
            entries.push((2 * i as u32, 2 * j as u32, v));
            entries.push((2 * i as u32 + 1, 2 * j as u32 + 1, v));
        }
    }
    if area == AreaTerm::DeformationGradient {
        // 2 a_f det F_f = 2 a_f (k₁·u)(k₂·v) − (k₁·v)(k₂·u), rows k₁, k₂ of K_f.
        let jacobians = super::FaceJacobians::new(mesh)?;
        for (f, face) in mesh.faces().enumerate() {
            let (k, a) = (&jacobians.tangent_gradients[f], jacobians.areas[f]);
            for (ci, &i) in face.iter().enumerate() {
                for (cj, &j) in face.iter().enumerate() {
                    let m = a * (k[(0, ci)] * k[(1, cj)] - k[(1, ci)] * k[(0, cj)]);
                    entries.push((2 * i, 2 * j + 1, -m));
                    entries.push((2 * j + 1, 2 * i, -m));
                }
            }
        }
    } else {
        // 2𝒜 = Σ_faces Σ_i (u_i v_j − u_j v_i), j = i + 1; −M_𝒜 in L_C.
        for face in mesh.faces() {
            for (k, &i) in face.iter().enumerate() {
                let j = face[(k + 1) % face.len()];
                for (r, c, v) in [(2 * i, 2 * j + 1, -0.5), (2 * j + 1, 2 * i, -0.5), (2 * j, 2 * i + 1, 0.5), (2 * i + 1, 2 * j, 0.5)] {
                    entries.push((r, c, v));
                }
            }
        }
    }
    entries.sort_unstable_by_key(|&(r, c, _)| (r, c));
    let mut indptr = vec![0u32; 2 * n + 1];
    let (mut indices, mut values): (Vec<u32>, Vec<f64>) = (Vec::new(), Vec::new());
    let mut k = 0;
    while k < entries.len() {
        let (r, c, mut v) = entries[k];
        k += 1;
        while k < entries.len() && entries[k].0 == r && entries[k].1 == c {
            v += entries[k].2;
            k += 1;
        }
        // Interior edges' area terms cancel exactly (±½): drop them.
        if v != 0.0 || r == c {
            indices.push(c);
            values.push(v);
            indptr[r as usize + 1] = indices.len() as u32;
        }
    }
    for r in 1..indptr.len() {
        indptr[r] = indptr[r].max(indptr[r - 1]);
    }
    Ok(csr_from_parts((2 * n, 2 * n), indptr, indices, values))
}

/// Spectral conformal parameterization of a disk-like mesh (Mullen et al.
/// 2008) with the polygon Laplacian; the map is scaled to the mesh's area.
pub fn spectral_conformal(mesh: &PolyMesh, options: &SpectralOptions) -> Result<SpectralConformal> {
    mesh.require_solvable("the spectral conformal map", 2)?;
    if let Some(parts) = super::disk_without_isolated(mesh)? {
        let result = spectral_conformal(super::disk_mesh(&parts, mesh), options)?;
        return Ok(SpectralConformal { uv: super::scatter_uv(&parts, result.uv.clone()), ..result });
    }
    let (unit, scale) = unit_area(mesh)?;
    let n = unit.vertex_count();
    let lc = conformal_energy_matrix(&unit, options.lambda, options.area)?;
    let mut b = vec![0.0; 2 * n];
    let boundary = &unit.topology().boundary_loops()[0];
    for &v in boundary {
        b[2 * v as usize] = 1.0;
        b[2 * v as usize + 1] = 1.0;
    }
    let translations: Vec<Vec<f64>> = (0..2).map(|c| (0..2 * n).map(|i| if i % 2 == c { 1.0 } else { 0.0 }).collect()).collect();
    // Start: the Tutte map z = u + iv and its rotation iz. (Adding z², iz²,
    // the next conformal pair, gave the same map in as many block iterations
    // at twice the CG work.)
    let z = unit_tutte(&unit)?;
    let start: Vec<Vec<f64>> =
        [|p: &Vector2<f64>| [p.x, p.y], |p: &Vector2<f64>| [-p.y, p.x]].iter().map(|map| z.iter().flat_map(map).collect()).collect();
    // L_C is singular (translations, and on planar meshes the similarities,
    // are exactly conformal) while B is positive on all of these, so the
    // solves use L_C + s B with s tiny: same eigenvectors, σ shifted by s.
    // (A shift near σ₁ makes the solves no cheaper and the iteration slower.)
    let shift = 1e-8 * crate::sparse::diagonal_of(&lc).iter().fold(0.0f64, |m, d| m.max(*d));
    let shifted = &lc + &(&crate::sparse::diagonal(&b) * shift);
    let eigen = EigenOptions { tolerance: options.tolerance, max_iterations: options.max_iterations, ..EigenOptions::default() };
    let found = if options.solver.factors(2 * n, DIRECT_SPECTRAL_UNKNOWNS) {
        let factor = SparseCholesky::new(&shifted)?;
        factored_inverse_subspace_iteration(&shifted, &factor, &b, start, 1, &translations, &eigen)?
    } else {
        let mut solver = PreparedSolver::new(shifted, PreconditionerKind::Amg, &AmgOptions::vector())?;
        // Inverse iteration needs only the dominant directions of each solve:
        // 1e-6 gives the same map as 1e-10 with half the CG iterations.
        let pcg = PcgOptions { tolerance: 1e-6, ..PcgOptions::default() };
        inverse_subspace_iteration(&mut solver, &b, start, 1, &translations, None, &pcg, &eigen)?
    };
    let x = &found.pairs.vectors[0];
    let mut uv: Vec<Vector2<f64>> = x.chunks_exact(2).map(|c| Vector2::new(c[0], c[1])).collect();
    // Unit area (the eigenvector's scale is arbitrary), positively oriented.
    let area: f64 = unit.faces().map(|face| super::signed_area(&face.iter().map(|&v| uv[v as usize]).collect::<Vec<_>>())).sum();
    if area < 0.0 {
        uv.iter_mut().for_each(|u| u.y = -u.y);
    }
    let s = 1.0 / area.abs().sqrt();
    Ok(SpectralConformal {
        uv: uv.into_iter().map(|u| u * s / scale).collect(),
        eigenvalue: found.pairs.values[0] - shift,
        iterations: found.pairs.iterations,
        linear_iterations: found.linear_iterations,
    })
}
