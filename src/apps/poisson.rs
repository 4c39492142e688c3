//! Scalar Poisson problems L u = f with the polygon Laplacian (§7.1, Fig. 4):
//! with Dirichlet values at some vertices, or on closed meshes (solution
//! defined up to a constant, returned with zero mean).

use crate::dec;
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use crate::solve::{solve_symmetric, PcgOptions, PcgSolution, PreconditionerKind};
use crate::sparse::{csr_from_parts, Csr};

/// Solves L u = `rhs` (an integrated right-hand side, e.g. star0 times point
/// values) with u fixed to the given `(vertex, value)` pairs.
///
/// Each face-connected component is solved by itself. On a component without
/// Dirichlet vertices the solution is defined up to a constant: its
/// right-hand side is projected to zero sum (L is singular with constant
/// kernel there) and its solution returned with zero mean. Vertices in no
/// face get `NaN`, or their Dirichlet value when they have one. The returned
/// iterations are summed and the residual is the largest over components.
pub fn solve_poisson(mesh: &PolyMesh, rhs: &[f64], dirichlet: &[(usize, f64)], lambda: f64, options: &PcgOptions) -> Result<PcgSolution> {
    let n = mesh.vertex_count();
    if rhs.len() != n {
        return Err(Error::InvalidArgument(format!("right-hand side has length {}, expected one value per vertex ({n})", rhs.len())));
    }
    dec::check_lambda(lambda)?;
    for &(v, value) in dirichlet {
        if v >= n {
            return Err(Error::InvalidArgument(format!("Dirichlet vertex {v} does not exist (the mesh has {n} vertices)")));
        }
        if !value.is_finite() {
            return Err(Error::InvalidArgument(format!("Dirichlet value at vertex {v} is not finite")));
        }
    }
    let components = mesh.components();
    let (per_part, isolated_values) = components.distribute(dirichlet.iter().copied());
    let (mut iterations, mut residual) = (0, 0.0f64);
    let mut values = Vec::with_capacity(components.len());
    for (c, fixed) in components.parts().iter().zip(&per_part) {
        let part = c.mesh(mesh);
        let local_rhs: Vec<f64> = c.vertices.iter().map(|&v| rhs[v as usize]).collect();
        let solution = connected_poisson(part, &local_rhs, fixed, lambda, options)?;
        iterations += solution.iterations;
        residual = residual.max(solution.residual);
        values.push(solution.x);
    }
    let mut x = components.scatter_vertices(&values, f64::NAN);
    for (v, value) in isolated_values {
        x[v] = value;
    }
    Ok(PcgSolution { x, iterations, residual })
}

/// [`solve_poisson`] on a connected mesh without isolated vertices.
fn connected_poisson(mesh: &PolyMesh, rhs: &[f64], dirichlet: &[(usize, f64)], lambda: f64, options: &PcgOptions) -> Result<PcgSolution> {
    let n = mesh.vertex_count();
    let l = dec::laplacian(mesh, lambda)?;
    if dirichlet.is_empty() {
        let options = PcgOptions { constant_nullspace: true, ..options.clone() };
        return Ok(solve_symmetric(&l, rhs, None, PreconditionerKind::Amg, &options)?);
    }
    let mut fixed = vec![None; n];
    for &(v, value) in dirichlet {
        fixed[v] = Some(value);
    }
    solve_with_fixed(&l, rhs, &fixed, PreconditionerKind::Amg, options)
}

/// Solves A x = `rhs` with the entries of `fixed` that are `Some` held at
/// their values: the free–free system of [`reduce_dirichlet`], scattered back.
/// With nothing free, returns the fixed values (0 iterations).
pub fn solve_with_fixed(
    a: &Csr,
    rhs: &[f64],
    fixed: &[Option<f64>],
    kind: PreconditionerKind,
    options: &PcgOptions,
) -> Result<PcgSolution> {
    let (reduced, free, b) = reduce_dirichlet(a, rhs, fixed);
    let mut x: Vec<f64> = fixed.iter().map(|v| v.unwrap_or(0.0)).collect();
    if free.is_empty() {
        return Ok(PcgSolution { x, iterations: 0, residual: 0.0 });
    }
    let solution = solve_symmetric(&reduced, &b, None, kind, options)?;
    for (k, &v) in free.iter().enumerate() {
        x[v] = solution.x[k];
    }
    Ok(PcgSolution { x, ..solution })
}

/// The free–free block A_FF of A, the free vertex ids, and b_F − A_FB u_B.
pub fn reduce_dirichlet(a: &Csr, rhs: &[f64], fixed: &[Option<f64>]) -> (Csr, Vec<usize>, Vec<f64>) {
    let free: Vec<usize> = (0..fixed.len()).filter(|&v| fixed[v].is_none()).collect();
    let mut new_index = vec![u32::MAX; fixed.len()];
    for (k, &v) in free.iter().enumerate() {
        new_index[v] = k as u32;
    }
    let mut indptr = vec![0u32];
    let (mut indices, mut values, mut b) = (Vec::new(), Vec::new(), Vec::with_capacity(free.len()));
    for &v in &free {
        let mut bv = rhs[v];
        if let Some(row) = a.outer_view(v) {
            for (col, &value) in row.iter() {
                match fixed[col] {
                    Some(u) => bv -= value * u,
                    None => {
                        indices.push(new_index[col]);
                        values.push(value);
                    }
                }
            }
        }
        b.push(bv);
        indptr.push(indices.len() as u32);
    }
    (csr_from_parts((free.len(), free.len()), indptr, indices, values), free, b)
}
