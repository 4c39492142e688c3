//! Smoothest n-direction fields (Knöppel, Crane, Pinkall, Schröder 2013) with
//! the polygonal vector Laplacian of §5.3 and n-th powers of the connection
//! (§5.4), and their singularities (Fig. 5, Fig. 12).
//!
//! A field is represented per vertex by u_v ∈ ℝ² in the frame T_v: the n-th
//! power of any of its n unit directions. Globally smoothest fields are the
//! smallest eigenvector of L^∇ u = σ M u; with constraints, constrained
//! vertices take the given direction exactly and the rest minimizes uᵗ L^∇ u.

use super::poisson::solve_with_fixed;
use crate::dec;
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use crate::solve::{smallest_eigenpairs, solve_symmetric, EigenOptions, PcgOptions, PreconditionerKind};
use crate::sparse::diagonal;
use crate::vector::{minimal_rotation, rotation_angle, vector_laplacian, Connection};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::{PI, TAU};

/// Options of [`smoothest_direction_field`].
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionFieldOptions {
    /// n: 1 for vector fields, 2 for line fields, 4 for cross fields, 6 … (1 to 12).
    pub degree: u32,
    /// Stabilization weight λ of the vector Laplacian (Eq. 20). Default 1.
    pub lambda: f64,
    /// Directions (world space; projected to the tangent plane) at vertices.
    pub constraints: Vec<(usize, Vector3<f64>)>,
    /// `None`: constraints are met exactly. `Some(w)`: soft alignment, minimizing
    /// uᵗ L^∇ u + w Σ_c a_c |u_c − ĉ|².
    pub alignment_weight: Option<f64>,
    /// Relative residual of the linear solves. Default 1e-9.
    pub tolerance: f64,
}

impl Default for DirectionFieldOptions {
    fn default() -> Self {
        Self { degree: 1, lambda: 1.0, constraints: Vec::new(), alignment_weight: None, tolerance: 1e-9 }
    }
}

/// A face around which the field turns: index = winding / degree (in turns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singularity {
    /// Face id.
    pub face: usize,
    /// Integer winding of the n-th power representation around the face.
    pub winding: i32,
    /// The index winding / n (a multiple of 1/n).
    pub index: f64,
}

/// A computed n-direction field.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionField {
    /// n.
    pub degree: u32,
    /// One unit world-space representative direction per vertex (at constrained
    /// vertices, the given direction projected and normalized).
    pub directions: Vec<Vector3<f64>>,
    /// The n-th power representation u_v in T_v (the solved unknowns).
    pub power: Vec<Vector2<f64>>,
    /// Faces with non-zero index.
    pub singularities: Vec<Singularity>,
}

fn unit_tangent(connection: &Connection, v: usize, d: &Vector3<f64>) -> Result<Vector2<f64>> {
    let local = connection.vertex_frames[v].transpose() * d;
    if !d.iter().all(|c| c.is_finite()) || local.norm() <= 1e-12 * d.norm().max(f64::MIN_POSITIVE) || local.norm() == 0.0 {
        return Err(Error::InvalidArgument(format!("the constraint direction at vertex {v} is not finite or is normal to the surface")));
    }
    Ok(local.normalize())
}

/// The n-th power representation of a unit direction u (angle × n), as solved for.
pub fn power_of(u: &Vector2<f64>, n: u32) -> Vector2<f64> {
    let angle = u.y.atan2(u.x) * n as f64;
    Vector2::new(angle.cos(), angle.sin())
}

/// Computes the smoothest n-direction field, optionally through constraints.
pub fn smoothest_direction_field(mesh: &PolyMesh, options: &DirectionFieldOptions) -> Result<DirectionField> {
    let n = options.degree;
    if !(1..=12).contains(&n) {
        return Err(Error::InvalidArgument(format!("degree must be between 1 and 12, got {n}")));
    }
    let connection = Connection::levi_civita(mesh)?;
    let nv = mesh.vertex_count();
    let mut constrained: Vec<Option<Vector2<f64>>> = vec![None; nv];
    for &(v, d) in &options.constraints {
        if v >= nv {
            return Err(Error::InvalidArgument(format!("constraint vertex {v} does not exist (the mesh has {nv} vertices)")));
        }
        constrained[v] = Some(unit_tangent(&connection, v, &d)?);
    }
    let l = vector_laplacian(mesh, &connection, options.lambda, n as i32)?;
    let areas = dec::vertex_areas(mesh);
    let mass: Vec<f64> = areas.iter().flat_map(|&a| [a, a]).collect();
    let pcg = PcgOptions { tolerance: options.tolerance, ..PcgOptions::default() };
    let solution: Vec<f64> = if options.constraints.is_empty() {
        if mesh.topology().component_count() != 1 {
            return Err(Error::UnsupportedMesh(format!(
                "the globally smoothest field needs a connected mesh, but this one has {} components; add a constraint in each",
                mesh.topology().component_count()
            )));
        }
        // Residual 1e-5 relative: the field's energy is then within ~1e-10 of the
        // minimum, and clustered spectra (symmetric meshes) converge slowly below it.
        let eig = smallest_eigenpairs(&l, &mass, 1, &[], &EigenOptions { tolerance: 1e-5, ..EigenOptions::default() })?;
        eig.vectors.into_iter().next().unwrap_or_default()
    } else if let Some(weight) = options.alignment_weight {
        if !(weight > 0.0 && weight.is_finite()) {
            return Err(Error::InvalidArgument(format!("alignment weight must be positive, got {weight}")));
        }
        let mut penalty = vec![0.0; 2 * nv];
        let mut rhs = vec![0.0; 2 * nv];
        for (v, c) in constrained.iter().enumerate() {
            if let Some(c) = c {
                let target = power_of(c, n);
                for k in 0..2 {
                    penalty[2 * v + k] = weight * areas[v];
                    rhs[2 * v + k] = weight * areas[v] * target[k];
                }
            }
        }
        let a = &l + &diagonal(&penalty);
        solve_symmetric(&a, &rhs, None, PreconditionerKind::IncompleteCholesky, &pcg)?.x
    } else {
        let mut fixed = vec![None; 2 * nv];
        for (v, c) in constrained.iter().enumerate() {
            if let Some(c) = c {
                let target = power_of(c, n);
                fixed[2 * v] = Some(target.x);
                fixed[2 * v + 1] = Some(target.y);
            }
        }
        solve_with_fixed(&l, &vec![0.0; 2 * nv], &fixed, PreconditionerKind::IncompleteCholesky, &pcg)?.x
    };
    let power: Vec<Vector2<f64>> = solution.chunks_exact(2).map(|c| Vector2::new(c[0], c[1])).collect();
    let directions = power
        .iter()
        .enumerate()
        .map(|(v, u)| {
            let local = match constrained[v] {
                Some(c) => c,
                None => {
                    let theta = if u.norm_squared() > 0.0 { u.y.atan2(u.x) / n as f64 } else { 0.0 };
                    Vector2::new(theta.cos(), theta.sin())
                }
            };
            connection.vertex_frames[v] * local
        })
        .collect();
    let singularities = singularities(mesh, &connection, &power, n)?;
    Ok(DirectionField { degree: n, directions, power, singularities })
}

fn wrap(angle: f64) -> f64 {
    let a = (angle + PI).rem_euclid(TAU) - PI;
    if a <= -PI {
        a + TAU
    } else {
        a
    }
}

/// Angle of the vertex-to-vertex transport T_wᵗ Q(n_v → n_w) T_v.
fn edge_transport_angle(connection: &Connection, v: usize, w: usize) -> f64 {
    let q = minimal_rotation(&connection.vertex_normals[v], &connection.vertex_normals[w]);
    rotation_angle(&(connection.vertex_frames[w].transpose() * q * connection.vertex_frames[v]))
}

/// Faces where the field (n-th power representation `power`) winds. The
/// winding counts the turning of u along the face's edges under the
/// vertex-to-vertex transport by minimal rotations of the normals, plus n
/// times that transport's holonomy Ω_f around the face (the signed area of
/// the face's spherical normal polygon), so that the indices sum to χ.
pub fn singularities(mesh: &PolyMesh, connection: &Connection, power: &[Vector2<f64>], degree: u32) -> Result<Vec<Singularity>> {
    if power.len() != mesh.vertex_count() || degree == 0 {
        return Err(Error::InvalidArgument(format!(
            "expected one vector per vertex ({}) and a degree ≥ 1, got {} and {degree}",
            mesh.vertex_count(),
            power.len()
        )));
    }
    let n = degree as f64;
    let angle: Vec<f64> = power.iter().map(|u| u.y.atan2(u.x)).collect();
    let mut out = Vec::new();
    for (f, face) in mesh.faces().enumerate() {
        let (mut turning, mut holonomy) = (0.0, 0.0);
        for i in 0..face.len() {
            let (v, w) = (face[i] as usize, face[(i + 1) % face.len()] as usize);
            let rho = edge_transport_angle(connection, v, w);
            turning += wrap(angle[w] - angle[v] - n * rho);
            holonomy += rho;
        }
        let winding = ((turning + n * wrap(holonomy)) / TAU).round() as i32;
        if winding != 0 {
            out.push(Singularity { face: f, winding, index: winding as f64 / n });
        }
    }
    Ok(out)
}
