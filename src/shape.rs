//! The shape operator and curvatures (§6.2, Eq. 23) and the adjoint,
//! vertex-based operators (§6.3, Eqs. 24–26).

use crate::error::{Error, Result};
use crate::local;
use crate::mesh::PolyMesh;
use crate::vector::{Connection, Frame, TangentFrames};
use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

/// Curvatures from a symmetric 2×2 shape operator in a tangent frame T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Curvatures {
    /// H = tr(S) / 2.
    pub mean: f64,
    /// K = det(S).
    pub gaussian: f64,
    /// Principal curvatures κ₁ ≥ κ₂.
    pub principal: [f64; 2],
    /// Unit world-space principal directions d₁ (of κ₁), d₂ (of κ₂).
    pub directions: [Vector3<f64>; 2],
}

/// Eigen-decomposition of the symmetric 2×2 `s` expressed in frame `t`.
pub fn curvatures(s: &Matrix2<f64>, t: &Frame) -> Curvatures {
    let (a, b, c) = (s[(0, 0)], 0.5 * (s[(0, 1)] + s[(1, 0)]), s[(1, 1)]);
    let mean = 0.5 * (a + c);
    let radius = (0.25 * (a - c).powi(2) + b * b).sqrt();
    let (k1, k2) = (mean + radius, mean - radius);
    // Direction of κ₁: angle θ with tan 2θ = 2b / (a − c).
    let theta = 0.5 * (2.0 * b).atan2(a - c);
    let d1 = Vector2::new(theta.cos(), theta.sin());
    let d2 = Vector2::new(-theta.sin(), theta.cos());
    Curvatures { mean, gaussian: a * c - b * b, principal: [k1, k2], directions: [t * d1, t * d2] }
}

/// S_f = ½ T_fᵗ (G_f N_f + N_fᵗ G_fᵗ) T_f per face (Eq. 23), with N_f the
/// vertex normals of the face stacked row-wise. Positive on a sphere with
/// outward normals. `NaN` on degenerate faces, which have no gradient (§4.4).
pub fn shape_operator(mesh: &PolyMesh, frames: &TangentFrames) -> Vec<Matrix2<f64>> {
    map_normal_gradients(mesh, frames, |gn, t| (t.transpose() * (gn + gn.transpose()) * t) * 0.5)
}

/// `per_face(G_f N_f, T_f)` for every face, G_f N_f = Σ_i g_f^{v_i} n_{v_i}ᵗ (3×3).
fn map_normal_gradients<T>(mesh: &PolyMesh, frames: &TangentFrames, per_face: impl Fn(Matrix3<f64>, &Frame) -> T) -> Vec<T> {
    let (mut x, mut g) = (Vec::new(), Vec::new());
    (0..mesh.face_count())
        .map(|f| {
            if frames.faces[f].degenerate {
                return per_face(Matrix3::repeat(f64::NAN), &frames.face_frames[f]);
            }
            mesh.face_positions_into(f, &mut x);
            local::gradient_vectors(&x, &frames.faces[f], &mut g);
            let gn: Matrix3<f64> = mesh.face(f).iter().zip(&g).map(|(&v, gi)| gi * frames.vertex_normals[v as usize].transpose()).sum();
            per_face(gn, &frames.face_frames[f])
        })
        .collect()
}

/// The skew part ½‖G_f N_f − (G_f N_f)ᵗ‖_F restricted to the tangent plane, per
/// face: the asymmetry that Eq. 23 removes (Fig. 8 right; tends to 0).
/// `NaN` on degenerate faces.
pub fn shape_operator_asymmetry(mesh: &PolyMesh, frames: &TangentFrames) -> Vec<f64> {
    map_normal_gradients(mesh, frames, |gn, t| ((t.transpose() * (gn - gn.transpose()) * t) * 0.5).norm())
}

/// Face curvatures from [`shape_operator`]: mean = tr/2, Gaussian = det,
/// principal values and directions; all `NaN` on degenerate faces.
pub fn face_curvatures(mesh: &PolyMesh, connection: &TangentFrames) -> Vec<Curvatures> {
    shape_operator(mesh, connection).iter().zip(&connection.face_frames).map(|(s, t)| curvatures(s, t)).collect()
}

/// Per-vertex sums Σ_{f∋v} a_f (Q_f^v)ᵗ g_f^v ⊗ w_f / a_v, the common core of
/// Eqs. 24–26; the returned a_v is `NaN` at vertices without a face of
/// positive area (isolated, or only degenerate faces), where the adjoint
/// operators are undefined.
/// `accumulate(v, f, corner, a_f g_f^v, value_f)` is called for every corner.
fn adjoint_sum<W: Copy>(
    mesh: &PolyMesh,
    connection: &Connection,
    values: &[W],
    mut accumulate: impl FnMut(usize, usize, usize, Vector3<f64>, W),
) -> Result<Vec<f64>> {
    // a_v where some incident face has an area, NaN elsewhere (§4.4: a
    // degenerate face has no gradient), so the division leaves NaN there.
    let mut areas = crate::dec::vertex_areas(mesh);
    let mut supported = vec![false; mesh.vertex_count()];
    for (face, frame) in mesh.faces().zip(&connection.faces) {
        if !frame.degenerate {
            face.iter().for_each(|&v| supported[v as usize] = true);
        }
    }
    areas.iter_mut().zip(&supported).filter(|(_, &s)| !s).for_each(|(a, _)| *a = f64::NAN);
    let (mut x, mut g) = (Vec::new(), Vec::new());
    let offsets = mesh.face_offsets();
    for f in 0..mesh.face_count() {
        // g_f^v = 0 on a degenerate face: skipped, so that an undefined
        // (NaN) value there cannot reach its vertices.
        if connection.faces[f].degenerate {
            continue;
        }
        mesh.face_positions_into(f, &mut x);
        local::gradient_vectors(&x, &connection.faces[f], &mut g);
        for (i, &v) in mesh.face(f).iter().enumerate() {
            accumulate(v as usize, f, offsets[f] as usize + i, g[i] * connection.faces[f].area, values[f]);
        }
    }
    Ok(areas)
}

/// Vertex-based gradient of face values (Eq. 24), a world vector ⟂ n_v per vertex:
/// G̃_v φ = −(1/a_v) Σ_{f∋v} a_f (Q_f^v)ᵗ g_f^v φ(c_f).
///
/// Sign: Σ_f a_f g_f^v φ_f is the integrated ∫ ∇ψ_v φ = −∫ ψ_v ∇φ, so Eq. 24
/// as printed approximates −∇φ; we negate it so that G̃ approximates +∇φ and
/// the adjoint shape operator has the sign of Eq. 23 (positive on spheres).
pub fn adjoint_gradient(mesh: &PolyMesh, connection: &Connection, face_values: &[f64]) -> Result<Vec<Vector3<f64>>> {
    if face_values.len() != mesh.face_count() {
        return Err(Error::InvalidArgument(format!("expected one value per face ({}), got {}", mesh.face_count(), face_values.len())));
    }
    let mut out = vec![Vector3::zeros(); mesh.vertex_count()];
    // (Q_f^v)ᵗ transports the face vector back to the vertex's tangent plane.
    let areas =
        adjoint_sum(mesh, connection, face_values, |v, f, _, ag, phi| out[v] -= connection.vertex_to_face(v, f).transpose() * ag * phi)?;
    out.iter_mut().zip(&areas).for_each(|(g, a)| *g /= *a);
    Ok(out)
}

/// Adjoint covariant derivative of face vectors u_f (2D in T_f) (Eq. 25), a 2×2
/// tensor per vertex in T_v, with the sign convention of [`adjoint_gradient`]:
/// G̃_v^∇ u = −(1/a_v) Σ_f a_f ((R_f^v)ᵗ T_fᵗ g_f^v)((R_f^v)ᵗ u_f)ᵗ.
pub fn adjoint_covariant_derivative(mesh: &PolyMesh, connection: &Connection, face_vectors: &[Vector2<f64>]) -> Result<Vec<Matrix2<f64>>> {
    if face_vectors.len() != mesh.face_count() {
        return Err(Error::InvalidArgument(format!("expected one vector per face ({}), got {}", mesh.face_count(), face_vectors.len())));
    }
    let mut out = vec![Matrix2::zeros(); mesh.vertex_count()];
    let areas = adjoint_sum(mesh, connection, face_vectors, |v, f, corner, ag, u| {
        let r = connection.rotations[corner];
        let g = connection.face_frames[f].transpose() * ag;
        out[v] -= (r.transpose() * g) * (r.transpose() * u).transpose();
    })?;
    out.iter_mut().zip(&areas).for_each(|(m, a)| *m /= *a);
    Ok(out)
}

/// Adjoint shape operator per vertex (Eq. 26): S̃_v = ½ T_vᵗ (G̃_v N_v + N_vᵗ G̃_vᵗ) T_v,
/// N_v the normals of the faces around v; with the sign of [`adjoint_gradient`].
pub fn adjoint_shape_operator(mesh: &PolyMesh, connection: &Connection) -> Result<Vec<Matrix2<f64>>> {
    let mut gn = vec![Matrix3::zeros(); mesh.vertex_count()];
    let normals: Vec<Vector3<f64>> = connection.faces.iter().map(|f| f.normal).collect();
    let areas = adjoint_sum(mesh, connection, &normals, |v, f, _, ag, n| {
        gn[v] -= connection.vertex_to_face(v, f).transpose() * ag * n.transpose()
    })?;
    Ok(gn
        .iter()
        .zip(&areas)
        .zip(&connection.vertex_frames)
        .map(|((m, a), t)| {
            let m = m / *a;
            (t.transpose() * (m + m.transpose()) * t) * 0.5
        })
        .collect())
}

/// Vertex curvatures from [`adjoint_shape_operator`].
pub fn vertex_curvatures(mesh: &PolyMesh, connection: &Connection) -> Result<Vec<Curvatures>> {
    Ok(adjoint_shape_operator(mesh, connection)?.iter().zip(&connection.vertex_frames).map(|(s, t)| curvatures(s, t)).collect())
}
