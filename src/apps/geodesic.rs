//! Geodesic distance by the heat method (Crane, Weischedel, Wardetzky 2013) on
//! polygons (§7.2, Discussion): one heat step (M + t L) u = δ, the normalized
//! face gradients X_f = −G_f u / |G_f u|, and a Poisson solve L φ = Gᵗ A X with
//! φ = 0 at the sources.

use crate::dec;
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use crate::solve::{solve_symmetric, PcgOptions, PreconditionerKind};
use crate::sparse::{diagonal, mul_vec};
use nalgebra::Vector3;

/// Options of [`geodesic_distance`].
#[derive(Debug, Clone, PartialEq)]
pub struct GeodesicOptions {
    /// The heat time is t = `time_factor` · h², h the longest polygon diagonal
    /// of the mesh (the longest distance between two vertices of one face, so
    /// that heat reaches across every face; §7.2). Default 1.
    pub time_factor: f64,
    /// Stabilization weight λ. Default 1.
    pub lambda: f64,
    /// Relative residual of the solves. Default 1e-10.
    pub tolerance: f64,
}

impl Default for GeodesicOptions {
    fn default() -> Self {
        Self { time_factor: 1.0, lambda: 1.0, tolerance: 1e-10 }
    }
}

/// The longest distance between two vertices of a face, over all faces.
pub fn longest_diagonal(mesh: &PolyMesh) -> f64 {
    let x = mesh.positions();
    mesh.faces()
        .map(|face| {
            let mut longest = 0.0f64;
            for (i, &a) in face.iter().enumerate() {
                for &b in &face[i + 1..] {
                    longest = longest.max((x[a as usize] - x[b as usize]).norm());
                }
            }
            longest
        })
        .fold(0.0, f64::max)
}

/// Approximate geodesic distance from the `sources` to every vertex. Each
/// face-connected component is solved by itself (its own heat time): `+∞` on
/// components without a source, `NaN` at vertices in no face.
pub fn geodesic_distance(mesh: &PolyMesh, sources: &[usize], options: &GeodesicOptions) -> Result<Vec<f64>> {
    mesh.require_solvable("the geodesic distance", 1)?;
    let nv = mesh.vertex_count();
    if sources.is_empty() {
        return Err(Error::InvalidArgument("geodesic distance needs at least one source vertex".into()));
    }
    if let Some(&s) = sources.iter().find(|&&s| s >= nv) {
        return Err(Error::InvalidArgument(format!("source vertex {s} does not exist (the mesh has {nv} vertices)")));
    }
    if !(options.time_factor > 0.0 && options.time_factor.is_finite()) {
        return Err(Error::InvalidArgument(format!("time factor must be positive, got {}", options.time_factor)));
    }
    dec::check_lambda(options.lambda)?;
    let components = mesh.components();
    let (per_part, outside) = components.distribute(sources.iter().map(|&s| (s, ())));
    if let Some(&(s, ())) = outside.first() {
        return Err(Error::InvalidArgument(format!("source vertex {s} belongs to no face, so no distance can start there")));
    }
    components.solve_each(mesh, &per_part, f64::INFINITY, f64::NAN, |part, local| {
        connected_distance(part, &local.iter().map(|&(s, ())| s).collect::<Vec<_>>(), options)
    })
}

/// The heat method on a connected mesh without isolated vertices.
fn connected_distance(mesh: &PolyMesh, sources: &[usize], options: &GeodesicOptions) -> Result<Vec<f64>> {
    let nv = mesh.vertex_count();
    let l = dec::laplacian(mesh, options.lambda)?;
    let areas = dec::vertex_areas(mesh);
    let h = longest_diagonal(mesh);
    let t = options.time_factor * h * h;
    let pcg = PcgOptions { tolerance: options.tolerance, ..PcgOptions::default() };
    // Heat step.
    let heat = &diagonal(&areas) + &(&l * t);
    let mut delta = vec![0.0; nv];
    for &s in sources {
        delta[s] = 1.0;
    }
    let u = solve_symmetric(&heat, &delta, None, PreconditionerKind::IncompleteCholesky, &pcg)?.x;
    // Normalized gradient field and its integrated divergence b = Gᵗ A X.
    let g = dec::gradient(mesh);
    let grad = mul_vec(&g, &u);
    let frames = dec::face_frames(mesh);
    let mut weighted = vec![0.0; grad.len()];
    for (f, frame) in frames.iter().enumerate() {
        let v = Vector3::new(grad[3 * f], grad[3 * f + 1], grad[3 * f + 2]);
        let norm = v.norm();
        if norm > 0.0 {
            let x = -v / norm * frame.area;
            weighted[3 * f..3 * f + 3].copy_from_slice(x.as_slice());
        }
    }
    let b = mul_vec(&g.transpose_view().to_csr(), &weighted);
    // Poisson with φ = 0 at the sources.
    let mut fixed = vec![None; nv];
    for &s in sources {
        fixed[s] = Some(0.0);
    }
    // The Poisson step is where multigrid pays off (the heat step is well conditioned).
    Ok(super::poisson::solve_with_fixed(&l, &b, &fixed, PreconditionerKind::Amg, &pcg)?.x)
}
