//! Parameterization of disk-like polygon meshes (§6.1 Eq. 22, §7.2, Fig. 7):
//! a Tutte embedding onto the unit disk, and As-Rigid-As-Possible (Liu et
//! al. 2008) local/global iterations with the polygon deformation gradient.
//!
//! The 2D deformation gradient of face f is F_f = T_fᵗ G_f U_f (2×2), with
//! G_f from Eq. 7 on the rest shape, T_f the face's tangent frame and U_f the
//! face's parameter coordinates (n_f × 2). ARAP minimizes Eq. 22 with
//! Ψ(F) = ‖F − R‖², R the closest rotation: the local step takes R_f from
//! F_f, the global step solves
//! Σ_f (a_f G_fᵗG_f + λ D_fᵗP_fᵗP_f D_f) U = Σ_f a_f G_fᵗ T_f R_f,
//! whose matrix is the polygon Laplacian (Eq. 14), fixed, so one multigrid
//! hierarchy serves every iteration (warm-started).
//!
//! Commentary: the Tutte embedding uses uniform weights on the polygon edge
//! graph, which is bijective with convex faces for a convex boundary (Tutte
//! 1963, Floater 2003) and so is a safe start. Meshes are rescaled to unit
//! area for the optimization, as in the paper, and scaled back.

use crate::dec;
use crate::error::{Error, Result};
use crate::local::Face;
use crate::mesh::PolyMesh;
use crate::solve::{AmgOptions, PcgOptions, PreconditionerKind, PreparedSolve, PreparedSolver};
use crate::sparse::csr_from_parts;
use crate::vector::TangentFrames;
use nalgebra::{Dyn, Matrix2, OMatrix, Vector2, U2};

/// Checks that the mesh is a topological disk: connected, one boundary loop, genus 0.
pub fn require_disk(mesh: &PolyMesh) -> Result<()> {
    let loops = mesh.topology().boundary_loops().len();
    let components = mesh.topology().component_count();
    let chi = mesh.vertex_count() as i64 - mesh.edge_count() as i64 + mesh.face_count() as i64;
    if components == 1 && loops == 1 && chi == 1 {
        return Ok(());
    }
    let genus = (2 - chi - loops as i64) as f64 / 2.0;
    Err(Error::UnsupportedMesh(format!(
        "parameterization needs a disk (one component, one boundary loop, genus 0); this mesh has {components} component(s), {loops} boundary loop(s) and genus {genus}"
    )))
}

/// Signed area of a 2D polygon (shoelace).
pub fn signed_area(points: &[Vector2<f64>]) -> f64 {
    (0..points.len()).map(|i| points[i].perp(&points[(i + 1) % points.len()])).sum::<f64>() / 2.0
}

/// Faces whose parameter polygon has non-positive signed area (flipped or degenerate).
pub fn flipped_faces(mesh: &PolyMesh, uv: &[Vector2<f64>]) -> Vec<usize> {
    mesh.faces()
        .enumerate()
        .filter(|(_, face)| signed_area(&face.iter().map(|&v| uv[v as usize]).collect::<Vec<_>>()) <= 0.0)
        .map(|(f, _)| f)
        .collect()
}

/// Tutte embedding: the boundary loop on the unit circle by arc length, each
/// interior vertex at the average of its edge neighbours.
pub fn tutte(mesh: &PolyMesh) -> Result<Vec<Vector2<f64>>> {
    require_disk(mesh)?;
    let n = mesh.vertex_count();
    let boundary = &mesh.topology().boundary_loops()[0];
    let p = mesh.positions();
    let lengths: Vec<f64> =
        (0..boundary.len()).map(|i| (p[boundary[(i + 1) % boundary.len()] as usize] - p[boundary[i] as usize]).norm()).collect();
    let total: f64 = lengths.iter().sum();
    let mut uv = vec![Vector2::zeros(); n];
    let mut fixed = vec![false; n];
    let mut s = 0.0;
    for (i, &v) in boundary.iter().enumerate() {
        let angle = std::f64::consts::TAU * s / total;
        uv[v as usize] = Vector2::new(angle.cos(), angle.sin());
        fixed[v as usize] = true;
        s += lengths[i];
    }
    // Uniform graph Laplacian of the polygon edges.
    let mut neighbours: Vec<Vec<u32>> = vec![Vec::new(); n];
    for &[a, b] in mesh.topology().edges() {
        neighbours[a as usize].push(b);
        neighbours[b as usize].push(a);
    }
    let mut indptr = vec![0u32];
    let (mut indices, mut values) = (Vec::new(), Vec::new());
    for (v, list) in neighbours.iter_mut().enumerate() {
        list.push(v as u32);
        list.sort_unstable();
        for &w in list.iter() {
            indices.push(w);
            values.push(if w as usize == v { (list.len() - 1) as f64 } else { -1.0 });
        }
        indptr.push(indices.len() as u32);
    }
    let graph = csr_from_parts((n, n), indptr, indices, values);
    let mut solver = PreparedSolver::new(graph, PreconditionerKind::Amg, &AmgOptions::default())?;
    let options = PcgOptions { tolerance: 1e-12, ..PcgOptions::default() };
    for c in 0..2 {
        let slots: Vec<Option<f64>> = (0..n).map(|v| fixed[v].then_some(uv[v][c])).collect();
        let x = solver.solve_with(&vec![0.0; n], &options, PreparedSolve { fixed: Some(&slots), cold: true, ..Default::default() })?.x;
        uv.iter_mut().zip(&x).for_each(|(u, x)| u[c] = *x);
    }
    // The boundary loop may run clockwise in the parameter plane: mirror then.
    let area: f64 = mesh.faces().map(|face| signed_area(&face.iter().map(|&v| uv[v as usize]).collect::<Vec<_>>())).sum();
    if area < 0.0 {
        uv.iter_mut().for_each(|u| u.y = -u.y);
    }
    Ok(uv)
}

/// Per-face distortion of a parameterization: singular values σ₁ ≥ σ₂ of F_f.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distortion {
    /// Quasi-conformal distortion σ₁ / σ₂ (1 for a conformal map).
    pub conformal: f64,
    /// Area distortion σ₁ σ₂ (1 for an area-preserving map).
    pub area: f64,
}

/// Everything about a mesh that ARAP iterations reuse: T_fᵗ G_f per face, the
/// areas, and the Laplacian's multigrid hierarchy.
struct Operators {
    tangent_gradients: Vec<OMatrix<f64, U2, Dyn>>,
    areas: Vec<f64>,
    solver: PreparedSolver,
}

impl Operators {
    fn new(mesh: &PolyMesh, lambda: f64) -> Result<Self> {
        let frames = TangentFrames::new(mesh)?;
        let mut tangent_gradients = Vec::with_capacity(mesh.face_count());
        let mut areas = Vec::with_capacity(mesh.face_count());
        for (f, face) in mesh.faces().enumerate() {
            let rest = Face::new(face.iter().map(|&v| mesh.positions()[v as usize]).collect())?;
            tangent_gradients.push(frames.face_frames[f].transpose() * rest.gradient());
            areas.push(rest.area());
        }
        let l = dec::laplacian(mesh, lambda)?;
        Ok(Self { tangent_gradients, areas, solver: PreparedSolver::new(l, PreconditionerKind::Amg, &AmgOptions::default())? })
    }

    /// F_f = T_fᵗ G_f U_f.
    fn jacobian(&self, face: &[u32], f: usize, uv: &[Vector2<f64>]) -> Matrix2<f64> {
        let g = &self.tangent_gradients[f];
        let mut m = Matrix2::zeros();
        for (i, &v) in face.iter().enumerate() {
            for r in 0..2 {
                m[(r, 0)] += g[(r, i)] * uv[v as usize].x;
                m[(r, 1)] += g[(r, i)] * uv[v as usize].y;
            }
        }
        m
    }
}

fn closest_rotation(m: &Matrix2<f64>) -> Matrix2<f64> {
    let angle = (m[(1, 0)] - m[(0, 1)]).atan2(m[(0, 0)] + m[(1, 1)]);
    let (s, c) = angle.sin_cos();
    Matrix2::new(c, -s, s, c)
}

fn singular_values(m: &Matrix2<f64>) -> (f64, f64) {
    // σ₁,₂ = (√((a+d)² + (c−b)²) ± √((a−d)² + (b+c)²)) / 2 for m = [a b; c d].
    let (a, b, c, d) = (m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
    let p = (a + d).hypot(c - b);
    let q = (a - d).hypot(b + c);
    ((p + q) / 2.0, ((p - q) / 2.0).abs())
}

/// Per-face distortion of `uv` on `mesh`.
pub fn distortion(mesh: &PolyMesh, uv: &[Vector2<f64>]) -> Result<Vec<Distortion>> {
    if uv.len() != mesh.vertex_count() {
        return Err(Error::InvalidArgument(format!("{} parameter points for {} vertices", uv.len(), mesh.vertex_count())));
    }
    let ops = Operators::new(mesh, 1.0)?;
    Ok(mesh
        .faces()
        .enumerate()
        .map(|(f, face)| {
            let (s1, s2) = singular_values(&ops.jacobian(face, f, uv));
            Distortion { conformal: if s2 > 0.0 { s1 / s2 } else { f64::INFINITY }, area: s1 * s2 }
        })
        .collect())
}

/// Options of [`arap`].
#[derive(Debug, Clone, PartialEq)]
pub struct ArapOptions {
    /// λ of Eq. 22. Default 1.
    pub lambda: f64,
    /// Stop when the energy gradient's L∞ norm (mesh at unit area) is below this. Default 1e-4.
    pub gradient_tolerance: f64,
    /// Local/global iterations at most. Default 200.
    pub max_iterations: usize,
}

impl Default for ArapOptions {
    fn default() -> Self {
        Self { lambda: 1.0, gradient_tolerance: 1e-4, max_iterations: 200 }
    }
}

/// A parameterization and how it was reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameterization {
    /// Parameter coordinates per vertex (in the mesh's units).
    pub uv: Vec<Vector2<f64>>,
    /// Iterations done.
    pub iterations: usize,
    /// ARAP energy per iteration (mesh at unit area), starting with the initial one.
    pub energies: Vec<f64>,
    /// The final energy gradient's L∞ norm (mesh at unit area).
    pub gradient_norm: f64,
}

/// ARAP parameterization (local/global), started from the Tutte embedding.
pub fn arap(mesh: &PolyMesh, options: &ArapOptions) -> Result<Parameterization> {
    require_disk(mesh)?;
    // Unit area, as in the paper's experiments.
    let area: f64 = dec::face_frames(mesh).iter().map(|f| f.area).sum();
    if !(area > 0.0) {
        return Err(Error::UnsupportedMesh("the mesh has zero area".into()));
    }
    let scale = 1.0 / area.sqrt();
    let faces: Vec<Vec<usize>> = mesh.faces().map(|f| f.iter().map(|&v| v as usize).collect()).collect();
    let unit = PolyMesh::new(mesh.positions().iter().map(|p| p * scale).collect(), &faces)?;
    let mut ops = Operators::new(&unit, options.lambda)?;
    let n = unit.vertex_count();
    // Tutte's disk has area π; start at the mesh's (unit) area.
    let mut uv: Vec<Vector2<f64>> = tutte(&unit)?.into_iter().map(|u| u / std::f64::consts::PI.sqrt()).collect();
    let mut energies = Vec::new();
    let mut gradient_norm: f64;
    let pcg = PcgOptions { tolerance: 1e-12, constant_nullspace: true, ..PcgOptions::default() };
    let mut iterations = 0;
    let mut warm: [Option<Vec<f64>>; 2] = [None, None];
    loop {
        // Local step: closest rotations; energy and right-hand side Σ a_f G_fᵗ T_f R_f.
        let mut rhs = vec![[0.0; 2]; n];
        let mut energy = 0.0;
        // Σ_f a_f ‖F_f‖², subtracted from Uᵗ L U below to leave λ‖P D U‖².
        let mut in_plane = 0.0;
        for (f, face) in unit.faces().enumerate() {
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
        let l = ops.solver.matrix();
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
            let request = PreparedSolve { initial_guess: warm[c].as_deref(), ..Default::default() };
            let x = ops.solver.solve_with(&b, &pcg, request)?.x;
            uv.iter_mut().zip(&x).for_each(|(u, x)| u[c] = *x);
            warm[c] = Some(x);
        }
        iterations += 1;
    }
    Ok(Parameterization { uv: uv.into_iter().map(|u| u / scale).collect(), iterations, energies, gradient_norm })
}
