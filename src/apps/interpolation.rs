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

/// Harmonic interpolation of `(vertex, value)` pairs: L u = 0 elsewhere, per
/// face-connected component. `NaN` on components without a given value
/// (nothing to interpolate there) and at vertices in no face (except where
/// a value is given).
pub fn interpolate_scalars(mesh: &PolyMesh, values: &[(usize, f64)], lambda: f64) -> Result<Vec<f64>> {
    mesh.require_solvable("scalar interpolation", 1)?;
    if values.is_empty() {
        return Err(Error::InvalidArgument("interpolation needs at least one given value".into()));
    }
    let mut u = solve_poisson(mesh, &vec![0.0; mesh.vertex_count()], values, lambda, &PcgOptions::default())?.x;
    blank_components_without_data(mesh, values.iter().map(|&(v, _)| v), |v| u[v] = f64::NAN);
    Ok(u)
}

/// Calls `blank(v)` for every vertex of a component that holds none of `given`.
fn blank_components_without_data(mesh: &PolyMesh, given: impl Iterator<Item = usize>, mut blank: impl FnMut(usize)) {
    let components = mesh.components();
    let (per_part, _) = components.distribute(given.map(|v| (v, ())));
    for (c, _) in components.parts().iter().zip(&per_part).filter(|(_, given)| given.is_empty()) {
        c.vertices.iter().for_each(|&v| blank(v as usize));
    }
}

/// Vector Poisson interpolation of tangent vectors `(vertex, world vector)`
/// (projected to the tangent planes): L^∇ u = 0 elsewhere, per face-connected
/// component. Returns world vectors; `NaN` on components without a given
/// vector and at vertices in no face.
pub fn interpolate_vectors(mesh: &PolyMesh, vectors: &[(usize, Vector3<f64>)], lambda: f64) -> Result<Vec<Vector3<f64>>> {
    mesh.require_solvable("vector interpolation", 2)?;
    if vectors.is_empty() {
        return Err(Error::InvalidArgument("interpolation needs at least one given vector".into()));
    }
    let nv = mesh.vertex_count();
    if let Some(&(v, _)) = vectors.iter().find(|(v, d)| *v >= nv || !d.iter().all(|c| c.is_finite())) {
        return Err(Error::InvalidArgument(format!("vector at vertex {v} is out of range or not finite")));
    }
    let components = mesh.components();
    let (per_part, outside) = components.distribute(vectors.iter().copied());
    if let Some(&(v, _)) = outside.first() {
        return Err(Error::InvalidArgument(format!("vector at vertex {v}: it belongs to no face, so it has no tangent plane")));
    }
    let nan = Vector3::repeat(f64::NAN);
    components.solve_each(mesh, &per_part, nan, nan, |part, given| connected_vectors(part, given, lambda))
}

/// [`interpolate_vectors`] on a connected mesh without isolated vertices.
fn connected_vectors(mesh: &PolyMesh, vectors: &[(usize, Vector3<f64>)], lambda: f64) -> Result<Vec<Vector3<f64>>> {
    let connection = Connection::levi_civita(mesh)?;
    let nv = mesh.vertex_count();
    let mut fixed = vec![None; 2 * nv];
    for &(v, d) in vectors {
        let local = connection.vertex_frames[v].transpose() * d;
        fixed[2 * v] = Some(local.x);
        fixed[2 * v + 1] = Some(local.y);
    }
    let l = vector_laplacian(mesh, &connection, lambda, 1)?;
    let x = solve_with_fixed(&l, &vec![0.0; 2 * nv], &fixed, PreconditionerKind::IncompleteCholesky, &PcgOptions::default())?.x;
    let local: Vec<Vector2<f64>> = x.chunks_exact(2).map(|c| Vector2::new(c[0], c[1])).collect();
    Ok(connection.to_world(&local))
}
