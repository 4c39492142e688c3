//! Scalar and vector Poisson interpolation (the paper's grooming example,
//! Fig. 1): values or tangent vectors given at some vertices, extended to the
//! whole mesh as the minimizers of the Dirichlet energy (Eq. 15) and of the
//! vector Dirichlet energy (Eq. 20).

use super::poisson::{solve_poisson, solve_with_fixed};
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use crate::solve::{PcgOptions, PreconditionerKind};
use crate::vector::{vector_laplacian, Connection};
use nalgebra::{Vector2, Vector3};

/// Harmonic interpolation of `(vertex, value)` pairs: L u = 0 elsewhere.
pub fn interpolate_scalars(mesh: &PolyMesh, values: &[(usize, f64)], lambda: f64) -> Result<Vec<f64>> {
    mesh.require_solvable("scalar interpolation", 1)?;
    if values.is_empty() {
        return Err(Error::InvalidArgument("interpolation needs at least one given value".into()));
    }
    Ok(solve_poisson(mesh, &vec![0.0; mesh.vertex_count()], values, lambda, &PcgOptions::default())?.x)
}

/// Vector Poisson interpolation of tangent vectors `(vertex, world vector)`
/// (projected to the tangent planes): L^∇ u = 0 elsewhere. Returns world vectors.
pub fn interpolate_vectors(mesh: &PolyMesh, vectors: &[(usize, Vector3<f64>)], lambda: f64) -> Result<Vec<Vector3<f64>>> {
    mesh.require_solvable("vector interpolation", 2)?;
    if vectors.is_empty() {
        return Err(Error::InvalidArgument("interpolation needs at least one given vector".into()));
    }
    let connection = Connection::levi_civita(mesh)?;
    let nv = mesh.vertex_count();
    let mut fixed = vec![None; 2 * nv];
    for &(v, d) in vectors {
        if v >= nv || !d.iter().all(|c| c.is_finite()) {
            return Err(Error::InvalidArgument(format!("vector at vertex {v} is out of range or not finite")));
        }
        let local = connection.vertex_frames[v].transpose() * d;
        fixed[2 * v] = Some(local.x);
        fixed[2 * v + 1] = Some(local.y);
    }
    let l = vector_laplacian(mesh, &connection, lambda, 1)?;
    let x = solve_with_fixed(&l, &vec![0.0; 2 * nv], &fixed, PreconditionerKind::IncompleteCholesky, &PcgOptions::default())?.x;
    let local: Vec<Vector2<f64>> = x.chunks_exact(2).map(|c| Vector2::new(c[0], c[1])).collect();
    Ok(connection.to_world(&local))
}
