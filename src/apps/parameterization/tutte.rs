//! Tutte embedding onto the unit disk (the start of every flattening).
//!
//! Commentary: uniform weights on the polygon edge graph give a bijective
//! embedding with convex faces for a convex boundary (Tutte 1963, Floater
//! 2003), so it is a safe start for the non-linear energies.

use super::signed_area;
use crate::error::Result;
use crate::mesh::PolyMesh;
use crate::solve::{AmgOptions, PcgOptions, PreconditionerKind, PreparedSolve, PreparedSolver};
use crate::sparse::csr_from_parts;
use nalgebra::Vector2;

/// Tutte embedding: the boundary loop on the unit circle by arc length, each
/// interior vertex at the average of its edge neighbours.
pub fn tutte(mesh: &PolyMesh) -> Result<Vec<Vector2<f64>>> {
    if let Some(parts) = super::disk_without_isolated(mesh)? {
        return Ok(super::scatter_uv(&parts, tutte(super::disk_mesh(&parts, mesh))?));
    }
    let n = mesh.vertex_count();
    let boundary = &mesh.topology().boundary_loops()[0];
    // Arc lengths at unit scale: the squares of lengths near 1e±300 leave double range.
    let (safe, _) = mesh.at_safe_scale()?;
    let p = safe.positions();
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
    // The interior block of the uniform graph Laplacian, boundary rows kept
    // as identity, and the boundary's values moved to the right-hand side:
    // definite, so the multigrid sees the Dirichlet problem itself.
    let mut indptr = vec![0u32];
    let (mut indices, mut values) = (Vec::new(), Vec::new());
    let mut rhs = vec![[0.0; 2]; n];
    for (v, list) in neighbours.iter_mut().enumerate() {
        if fixed[v] {
            indices.push(v as u32);
            values.push(1.0);
            rhs[v] = [uv[v].x, uv[v].y];
            indptr.push(indices.len() as u32);
            continue;
        }
        let degree = list.len() as f64;
        list.push(v as u32);
        list.sort_unstable();
        for &w in list.iter() {
            if w as usize == v {
                indices.push(w);
                values.push(degree);
            } else if fixed[w as usize] {
                rhs[v][0] += uv[w as usize].x;
                rhs[v][1] += uv[w as usize].y;
            } else {
                indices.push(w);
                values.push(-1.0);
            }
        }
        indptr.push(indices.len() as u32);
    }
    let system = csr_from_parts((n, n), indptr, indices, values);
    let mut solver = PreparedSolver::new(system, PreconditionerKind::Amg, &AmgOptions::default())?;
    let options = PcgOptions { tolerance: 1e-12, ..PcgOptions::default() };
    for c in 0..2 {
        let b: Vec<f64> = rhs.iter().map(|r| r[c]).collect();
        let x = solver.solve_with(&b, &options, PreparedSolve { cold: true, ..Default::default() })?.x;
        uv.iter_mut().zip(&x).for_each(|(u, x)| u[c] = *x);
    }
    // The boundary loop may run clockwise in the parameter plane: mirror then.
    let area: f64 = mesh.faces().map(|face| signed_area(&face.iter().map(|&v| uv[v as usize]).collect::<Vec<_>>())).sum();
    if area < 0.0 {
        uv.iter_mut().for_each(|u| u.y = -u.y);
    }
    Ok(uv)
}
