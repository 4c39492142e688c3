//! Operators on tangent vector fields and n-direction fields (§5): tangent
//! frames, the discrete Levi-Civita connection (Eq. 16), the covariant
//! derivative (Eqs. 17–18) and its decompositions, the covariant projection
//! (Eq. 19) and the vector Laplacian (Eq. 20).
//!
//! A tangent vector at vertex v is stored as 2D coordinates u_v in the frame
//! T_v (3×2, orthonormal, ⟂ n_v); at face f in T_f (⟂ n_f).

use crate::assembly::BlockPattern;
use crate::dec::{self, check_lambda};
use crate::error::{Error, Result};
use crate::local::{self, FaceFrame, Scratch};
use crate::mesh::PolyMesh;
use crate::sparse::{Complex, ComplexCsr, Csr};
use nalgebra::{Matrix2, Matrix3, Matrix3x2, Vector2, Vector3};

/// An orthonormal tangent frame: columns t₁, t₂ with t₁ × t₂ = n.
pub type Frame = Matrix3x2<f64>;

/// The deterministic frame T of a unit normal n: t₁ is the coordinate axis least
/// aligned with n, made orthogonal to n; t₂ = n × t₁. For n = 0 it is the xy frame.
pub fn tangent_frame(n: &Vector3<f64>) -> Frame {
    if n.norm_squared() == 0.0 {
        return Frame::new(1.0, 0.0, 0.0, 1.0, 0.0, 0.0);
    }
    let axis = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        Vector3::x()
    } else if n.y.abs() <= n.z.abs() {
        Vector3::y()
    } else {
        Vector3::z()
    };
    let t1 = (axis - n * n.dot(&axis)).normalize();
    let t2 = n.cross(&t1);
    Frame::from_columns(&[t1, t2])
}

/// Q: the smallest rotation taking the unit vector `from` to the unit vector
/// `to` (§5.1, Q_f^v from n_v to n_f). Opposite vectors get the half-turn about
/// an axis orthogonal to `from`.
pub fn minimal_rotation(from: &Vector3<f64>, to: &Vector3<f64>) -> Matrix3<f64> {
    let c = from.dot(to);
    let v = from.cross(to);
    if 1.0 + c < 1e-10 {
        let k = tangent_frame(from).column(0).into_owned();
        return 2.0 * k * k.transpose() - Matrix3::identity();
    }
    let k = v.cross_matrix();
    Matrix3::identity() + k + k * k / (1.0 + c)
}

/// The 2×2 rotation by angle θ.
pub fn rotation2(theta: f64) -> Matrix2<f64> {
    let (s, c) = theta.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// Angle of a 2×2 rotation.
pub fn rotation_angle(r: &Matrix2<f64>) -> f64 {
    r[(1, 0)].atan2(r[(0, 0)])
}

/// Rⁿ for a 2×2 rotation R: the connection of n-direction fields (§5.4).
/// The rotation of R's first column, as [`rotation_angle`] reads it, raised
/// to the n-th power by repeated squaring of its unit complex number (no
/// atan2 and sin_cos for each corner of the n-direction Laplacian), in the
/// exact form [[c, −s], [s, c]].
pub fn rotation_power(r: &Matrix2<f64>, n: i32) -> Matrix2<f64> {
    let column = nalgebra::Complex::new(r[(0, 0)], r[(1, 0)]);
    let length = crate::numeric::length_2d(column.re, column.im);
    if !(length > 0.0 && length.is_finite()) {
        return rotation2(rotation_angle(r) * n as f64);
    }
    let power = (column / length).powi(n);
    Matrix2::new(power.re, -power.im, power.im, power.re)
}

/// Normals and tangent frames of vertices and faces (§5).
#[derive(Debug, Clone)]
pub struct TangentFrames {
    /// Vertex normals n_v (normalized sums of vector areas).
    pub vertex_normals: Vec<Vector3<f64>>,
    /// Vertex frames T_v.
    pub vertex_frames: Vec<Frame>,
    /// Face frames (c_f, a_f, n_f).
    pub faces: Vec<FaceFrame>,
    /// Face tangent frames T_f.
    pub face_frames: Vec<Frame>,
}

impl TangentFrames {
    /// Q_f^v, the minimal rotation n_v → n_f (§5.1) of vertex v of face f;
    /// the identity on a degenerate face, which has no normal. Computed on
    /// demand: stored per corner it would be 72 bytes, 290 MB at 1M quads.
    pub fn vertex_to_face(&self, v: usize, f: usize) -> Matrix3<f64> {
        let face = &self.faces[f];
        if face.degenerate {
            Matrix3::identity()
        } else {
            minimal_rotation(&self.vertex_normals[v], &face.normal)
        }
    }

    /// Builds the normals (with the fallbacks of [`dec::NormalSource`]) and
    /// frames. A vertex in no face gets `NaN` normal and frame; it is in no
    /// operator's stencil. Never fails today; the `Result` is kept for
    /// meshes a future check may refuse.
    pub fn new(mesh: &PolyMesh) -> Result<Self> {
        let faces = dec::face_frames(mesh);
        let vertex_normals = dec::vertex_normals_from_frames(mesh, &faces);
        let vertex_frames = vertex_normals.iter().map(tangent_frame).collect();
        let face_frames = faces.iter().map(|f| tangent_frame(&f.normal)).collect();
        Ok(Self { vertex_normals, vertex_frames, faces, face_frames })
    }

    /// 2D coordinates T_vᵗ u of world-space vectors, one per vertex (the
    /// normal component is dropped).
    pub fn to_vertex_coordinates(&self, world: &[Vector3<f64>]) -> Vec<Vector2<f64>> {
        world.iter().zip(&self.vertex_frames).map(|(u, t)| t.transpose() * u).collect()
    }

    /// World-space vectors T_v u_v from 2D vertex coordinates.
    pub fn to_world(&self, coordinates: &[Vector2<f64>]) -> Vec<Vector3<f64>> {
        coordinates.iter().zip(&self.vertex_frames).map(|(u, t)| t * u).collect()
    }
}

/// The discrete Levi-Civita connection of a mesh (§5.1): the frames (through
/// `Deref`) and the vertex-to-face rotations.
#[derive(Debug, Clone)]
pub struct Connection {
    /// Normals and frames.
    pub frames: TangentFrames,
    /// Per corner: R_f^v = T_fᵗ Q_f^v T_v (Eq. 16).
    pub rotations: Vec<Matrix2<f64>>,
}

impl Connection {
    /// Builds frames and R_f^v for every corner.
    pub fn levi_civita(mesh: &PolyMesh) -> Result<Self> {
        Self::from_frames(mesh, TangentFrames::new(mesh)?)
    }

    /// [`Connection::levi_civita`] on frames already built for `mesh` (by
    /// [`TangentFrames::new`]), which it keeps: a caller that needed only
    /// the frames first pays for them once. Fails when their counts are not
    /// the mesh's.
    pub fn from_frames(mesh: &PolyMesh, frames: TangentFrames) -> Result<Self> {
        if frames.vertex_frames.len() != mesh.vertex_count() || frames.face_frames.len() != mesh.face_count() {
            return Err(Error::InvalidArgument(format!(
                "frames for {} vertices and {} faces given for a mesh of {} and {}",
                frames.vertex_frames.len(),
                frames.face_frames.len(),
                mesh.vertex_count(),
                mesh.face_count()
            )));
        }
        let TangentFrames { vertex_frames, faces, face_frames, .. } = &frames;
        let mut rotations = Vec::with_capacity(mesh.corner_count());
        for (f, face) in mesh.faces().enumerate() {
            for &v in face {
                let v = v as usize;
                // Degenerate faces have no normal: transport them as if flat at the vertex.
                let tf = if faces[f].degenerate { vertex_frames[v] } else { face_frames[f] };
                rotations.push(tf.transpose() * frames.vertex_to_face(v, f) * vertex_frames[v]);
            }
        }
        Ok(Self { frames, rotations })
    }
}

impl std::ops::Deref for Connection {
    type Target = TangentFrames;
    fn deref(&self) -> &TangentFrames {
        &self.frames
    }
}

/// G_f^∇ u_f = Σ_{v∈f} (T_fᵗ g_f^v)(R_f^v u_v)ᵗ (Eq. 17; = T_fᵗ G_f u_f^∇, Eq. 18):
/// a 2×2 matrix per face, row = derivative direction, column = vector
/// component, both in T_f. `NaN` on degenerate faces, which have no
/// gradient (§4.4).
pub fn covariant_derivative(mesh: &PolyMesh, connection: &Connection, u: &[Vector2<f64>]) -> Result<Vec<Matrix2<f64>>> {
    if u.len() != mesh.vertex_count() {
        return Err(Error::InvalidArgument(format!("expected one tangent vector per vertex ({}), got {}", mesh.vertex_count(), u.len())));
    }
    let (mut x, mut g) = (Vec::new(), Vec::new());
    let offsets = mesh.face_offsets();
    Ok((0..mesh.face_count())
        .map(|f| {
            if connection.faces[f].degenerate {
                return Matrix2::repeat(f64::NAN);
            }
            mesh.face_positions_into(f, &mut x);
            local::gradient_vectors(&x, &connection.faces[f], &mut g);
            let tf = connection.face_frames[f];
            let mut m = Matrix2::zeros();
            for (i, &v) in mesh.face(f).iter().enumerate() {
                let transported = connection.rotations[offsets[f] as usize + i] * u[v as usize];
                m += (tf.transpose() * g[i]) * transported.transpose();
            }
            m
        })
        .collect())
}

/// The world-space 3×3 tensor T_f M T_fᵗ of a face tensor M (row = derivative direction).
pub fn face_tensor_to_world(connection: &Connection, f: usize, m: &Matrix2<f64>) -> Matrix3<f64> {
    let t = connection.face_frames[f];
    t * m * t.transpose()
}

/// Divergence of a vertex vector field on a face: tr(G_f^∇ u) (§5.2).
pub fn divergence(covariant: &Matrix2<f64>) -> f64 {
    covariant.trace()
}

/// Curl (vorticity) on a face: ∂₁u₂ − ∂₂u₁ of G_f^∇ u, twice its skew part (§5.2).
pub fn curl(covariant: &Matrix2<f64>) -> f64 {
    covariant[(0, 1)] - covariant[(1, 0)]
}

/// Killing operator: the symmetric part ½(G + Gᵗ) of G_f^∇ u (§5.2).
pub fn killing(covariant: &Matrix2<f64>) -> Matrix2<f64> {
    (covariant + covariant.transpose()) * 0.5
}

/// Directional derivative of the field along the face-tangent vector s: sᵗ (G_f^∇ u) (§5.2).
pub fn directional_derivative(covariant: &Matrix2<f64>, s: &Vector2<f64>) -> Vector2<f64> {
    covariant.transpose() * s
}

/// Face offsets and block pattern of 2×2-block (2V×2V) vertex operators: the
/// corners of face f are the unknowns 2v, 2v + 1 of its vertices.
pub(crate) fn vector_block_pattern(mesh: &PolyMesh) -> (Vec<u32>, BlockPattern) {
    let doubled_offsets: Vec<u32> = mesh.face_offsets().iter().map(|&o| 2 * o).collect();
    let pattern = mesh.vertex_block_pattern().doubled(mesh.face_offsets(), mesh.face_vertices());
    (doubled_offsets, pattern)
}

/// The vector Laplacian (Eq. 20) of n-direction fields (`degree` = n; 1 for
/// vector fields): 2V×2V, symmetric positive semi-definite, assembled from
/// L_f^∇ whose 2×2 block (j, k) is (L_f)_jk (R_j)ᵗ R_k with R = (R_f^v)ⁿ,
/// since a_f ‖G_f^∇ u‖²_F + λ ‖P_f^∇ u‖²_F = Σ_jk (L_f)_jk (R_j u_j)·(R_k u_k).
/// The real form ([`crate::sparse::real_form`]) of
/// [`vector_laplacian_complex`].
pub fn vector_laplacian(mesh: &PolyMesh, connection: &Connection, lambda: f64, degree: i32) -> Result<Csr> {
    Ok(crate::sparse::real_form(&vector_laplacian_complex(mesh, connection, lambda, degree)?))
}

/// The shift s with which L^∇ + s M preconditions the solves of the vector
/// Laplacian (Eq. 20) in complex form `laplacian`, M = diag(`areas`):
/// s = 10⁻⁶ max_v L_vv / a_v. It regularizes the kernel (parallel fields on
/// flat or toroidal meshes) without changing smooth modes. Vertices with
/// (almost) no area, whose faces are all degenerate, are left out of the
/// maximum.
pub(crate) fn kernel_shift(laplacian: &ComplexCsr, areas: &[f64]) -> f64 {
    let diagonal = crate::sparse::diagonal_of(laplacian);
    let mean_area = areas.iter().sum::<f64>() / areas.len().max(1) as f64;
    1e-6 * diagonal.iter().zip(areas).filter(|(_, &a)| a > 1e-8 * mean_area).map(|(d, a)| d / a).fold(0.0, f64::max)
}

/// The vector Laplacian of Eq. 20 in complex form, V×V Hermitian positive
/// semi-definite: each 2×2 block (L_f)_jk (R_j)ᵗ R_k is a scaled rotation
/// αI + βJ (a product of rotations), stored as α + iβ
/// ([`crate::sparse::complex_form`]). Exactly Hermitian: the face blocks
/// L_f are symmetric entry for entry, and (R_k)ᵗ R_j is the transpose of
/// (R_j)ᵗ R_k. Assembled on the vertex pattern, a quarter of the entries
/// and indices of the real form; the smoothest-field solver works on it.
pub fn vector_laplacian_complex(mesh: &PolyMesh, connection: &Connection, lambda: f64, degree: i32) -> Result<ComplexCsr> {
    check_lambda(lambda)?;
    mesh.require_assemblable("the vector Laplacian", 2)?;
    let offsets = mesh.face_offsets();
    let (mut x, mut scalar, mut rotations) = (Vec::new(), Vec::new(), Vec::new());
    let mut scratch = Scratch::default();
    Ok(mesh.vertex_block_pattern().assemble_entries(offsets, |f, block: &mut [Complex]| {
        mesh.face_positions_into(f, &mut x);
        let n = x.len();
        scalar.clear();
        scalar.resize(n * n, 0.0);
        local::laplacian_block(&x, lambda, &mut scratch, &mut scalar);
        rotations.clear();
        rotations.extend((0..n).map(|i| rotation_power(&connection.rotations[offsets[f] as usize + i], degree)));
        for j in 0..n {
            for k in 0..n {
                let b = rotations[j].transpose() * rotations[k] * scalar[j * n + k];
                block[j * n + k] = Complex::new(b[(0, 0)], b[(1, 0)]);
            }
        }
    }))
}

/// The covariant projection P_f^∇ u_f = P_f D_f u_f^∇ (Eq. 19) of one face, n_f × 2.
pub fn covariant_projection(mesh: &PolyMesh, connection: &Connection, f: usize, u: &[Vector2<f64>]) -> Result<nalgebra::DMatrix<f64>> {
    if f >= mesh.face_count() || u.len() != mesh.vertex_count() {
        return Err(Error::InvalidArgument(format!(
            "face {f} of {} and {} vectors for {} vertices",
            mesh.face_count(),
            u.len(),
            mesh.vertex_count()
        )));
    }
    let face = local::Face::new(mesh.face_positions(f))?;
    let base = mesh.face_offsets()[f] as usize;
    let transported =
        nalgebra::DMatrix::from_fn(face.degree(), 2, |i, k| (connection.rotations[base + i] * u[mesh.face(f)[i] as usize])[k]);
    Ok(face.projection() * face.difference() * transported)
}

/// Which first-order quantity of G_f^∇ u a vector energy penalizes (§5.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VectorEnergy {
    /// ‖G_f^∇ u‖²_F: the vector Dirichlet energy of Eq. 20 (same as [`vector_laplacian`]).
    Dirichlet,
    /// ‖½(G + Gᵗ)‖²_F: the Killing energy (Solomon et al. 2011); zero on isometric (rigid) motions.
    Killing,
    /// (div u)² + (curl u)²: the Hodge-Laplace energy.
    HodgeLaplace,
}

/// The 2V×2V matrix of a_f E(G_f^∇ u) + λ ‖P_f^∇ u‖²_F summed over faces,
/// with E one of the quadratic forms of [`VectorEnergy`] (§5.4).
pub fn vector_energy(mesh: &PolyMesh, connection: &Connection, lambda: f64, energy: VectorEnergy) -> Result<Csr> {
    check_lambda(lambda)?;
    mesh.require_assemblable("a vector energy", 2)?;
    mesh.require_dense_faces("a vector energy")?;
    let (doubled_offsets, pattern) = vector_block_pattern(mesh);
    let offsets = mesh.face_offsets();
    let (mut x, mut g, mut scalar, mut stabilization) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut scratch = Scratch::default();
    Ok(pattern.assemble(&doubled_offsets, |f, block| {
        mesh.face_positions_into(f, &mut x);
        let n = x.len();
        let frame = FaceFrame::new(&x);
        local::gradient_vectors(&x, &frame, &mut g);
        // Stabilization part: L_f − a_f GᵗG is λ (P_f D_f)ᵗ(P_f D_f).
        scalar.clear();
        scalar.resize(n * n, 0.0);
        local::laplacian_block(&x, lambda, &mut scratch, &mut scalar);
        stabilization.clear();
        stabilization.extend((0..n * n).map(|jk| scalar[jk] - frame.area * g[jk / n].dot(&g[jk % n])));
        let frame_t = connection.face_frames[f];
        let rotations = &connection.rotations[offsets[f] as usize..offsets[f + 1] as usize];
        // Column c of B (4 × 2n): G^∇ u = Σ_j g̃_j (R_j u_j)ᵗ, entries (a, b) = g̃_j[a] (R_j u_j)[b].
        let mut b = vec![[0.0f64; 4]; 2 * n];
        for j in 0..n {
            let gt = frame_t.transpose() * g[j];
            let r = rotations[j];
            for c in 0..2 {
                // u_j = e_c ⇒ R_j u_j = column c of R_j.
                let ru = r.column(c);
                let m = [gt[0] * ru[0], gt[0] * ru[1], gt[1] * ru[0], gt[1] * ru[1]];
                b[2 * j + c] = match energy {
                    VectorEnergy::Dirichlet => m,
                    // ‖sym‖²_F = m00² + m11² + 2 ((m01 + m10)/2)² : orthonormal coordinates of sym.
                    VectorEnergy::Killing => [m[0], m[3], (m[1] + m[2]) / 2f64.sqrt(), 0.0],
                    VectorEnergy::HodgeLaplace => [m[0] + m[3], m[1] - m[2], 0.0, 0.0],
                };
            }
        }
        for p in 0..2 * n {
            for q in 0..2 * n {
                let first: f64 = (0..4).map(|k| b[p][k] * b[q][k]).sum::<f64>() * frame.area;
                let (j, k) = (p / 2, q / 2);
                let stab = (rotations[j].transpose() * rotations[k])[(p % 2, q % 2)] * stabilization[j * n + k];
                block[p * 2 * n + q] = first + stab;
            }
        }
    }))
}
