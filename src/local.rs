//! The operators of one polygonal face f (§2–§4, Table 1, Eqs. 6–15).
//!
//! [`Face`] spells every matrix of the paper out as a dense `nalgebra` matrix,
//! one method per symbol, each computed literally from its equation: this is
//! the reference a reader checks against the paper. The global assembly in
//! [`crate::dec`] uses the allocation-free kernels at the bottom of this file
//! ([`laplacian_block`], [`inner_product_block`]), which are tested against
//! [`Face`].
//!
//! Conventions: vertices v_1..v_n counter-clockwise seen from outside; local
//! 1-form entry i lives on edge (v_i, v_{i+1}), indices mod n.

use crate::error::{Error, Result};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

/// Faces with a_f ≤ `DEGENERATE_AREA_RATIO` · (mean edge length)² are treated as
/// degenerate (§4.4): zero gradient and sharp, P_f = I.
pub const DEGENERATE_AREA_RATIO: f64 = 1e-12;

/// `[p]`: the skew-symmetric matrix with `[p] q = p × q` (§2).
pub fn cross_matrix(p: &Vector3<f64>) -> Matrix3<f64> {
    p.cross_matrix()
}

/// The scalar frame of a face: c_f, a_f (vector), a_f, n_f and the §4.4 test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceFrame {
    /// c_f = X_fᵗ 1 / n_f (Table 1).
    pub center: Vector3<f64>,
    /// a_f = ½ Σ x_i × x_{i+1} (Eq. 6), evaluated about c_f for round-off.
    pub vector_area: Vector3<f64>,
    /// a_f = |a_f|.
    pub area: f64,
    /// n_f = a_f / a_f (zero for a face of exactly zero area).
    pub normal: Vector3<f64>,
    /// Mean length of the face's edges.
    pub mean_edge_length: f64,
    /// True when a_f ≤ [`DEGENERATE_AREA_RATIO`] · mean_edge_length² (§4.4).
    pub degenerate: bool,
}

impl FaceFrame {
    /// Computes the frame of the polygon with vertices `x` (at least 3).
    pub fn new(x: &[Vector3<f64>]) -> Self {
        let n = x.len();
        let center = x.iter().sum::<Vector3<f64>>() / n as f64;
        let mut vector_area = Vector3::zeros();
        let mut perimeter = 0.0;
        for i in 0..n {
            let (p, q) = (x[i] - center, x[next(i, n)] - center);
            vector_area += p.cross(&q);
            perimeter += (q - p).norm();
        }
        vector_area *= 0.5;
        let area = vector_area.norm();
        let mean_edge_length = perimeter / n as f64;
        let normal = if area > 0.0 { vector_area / area } else { Vector3::zeros() };
        let degenerate = !(area > DEGENERATE_AREA_RATIO * mean_edge_length * mean_edge_length);
        Self { center, vector_area, area, normal, mean_edge_length, degenerate }
    }
}

/// One polygonal face and its operators, as dense matrices (reference implementation).
#[derive(Debug, Clone)]
pub struct Face {
    x: Vec<Vector3<f64>>,
    frame: FaceFrame,
}

impl Face {
    /// A face with vertex positions `x` in counter-clockwise order (at least 3, finite).
    pub fn new(x: Vec<Vector3<f64>>) -> Result<Self> {
        if x.len() < 3 {
            return Err(Error::InvalidArgument(format!("a face needs at least 3 vertices, got {}", x.len())));
        }
        if x.iter().any(|p| !p.iter().all(|c| c.is_finite())) {
            return Err(Error::InvalidArgument("face positions must be finite".into()));
        }
        let frame = FaceFrame::new(&x);
        Ok(Self { x, frame })
    }

    /// n_f, the number of vertices.
    pub fn degree(&self) -> usize {
        self.x.len()
    }

    /// The vertex positions x_{v_1} … x_{v_n}.
    pub fn vertices(&self) -> &[Vector3<f64>] {
        &self.x
    }

    /// The scalar frame (c_f, a_f, n_f, degeneracy).
    pub fn frame(&self) -> &FaceFrame {
        &self.frame
    }

    /// X_f = [x_1 … x_n]ᵗ, n_f × 3 (Table 1).
    pub fn positions(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.degree(), 3, |i, k| self.x[i][k])
    }

    /// D_f: D^{i,i+1} = 1, D^{i,i} = −1 (Table 1); the restriction of d0 (§4.1).
    pub fn difference(&self) -> DMatrix<f64> {
        let n = self.degree();
        DMatrix::from_fn(n, n, |i, j| {
            if j == (i + 1) % n {
                1.0
            } else if i == j {
                -1.0
            } else {
                0.0
            }
        })
    }

    /// A_f: A^{i,i+1} = A^{i,i} = ½ (Table 1).
    pub fn average(&self) -> DMatrix<f64> {
        let n = self.degree();
        DMatrix::from_fn(n, n, |i, j| if j == (i + 1) % n || i == j { 0.5 } else { 0.0 })
    }

    /// E_f = D_f X_f, the edge vectors (Table 1).
    pub fn edge_vectors(&self) -> DMatrix<f64> {
        self.difference() * self.positions()
    }

    /// B_f = A_f X_f, the edge midpoints (Table 1).
    pub fn edge_midpoints(&self) -> DMatrix<f64> {
        self.average() * self.positions()
    }

    /// c_f = X_fᵗ 1_f / n_f (Table 1).
    pub fn center(&self) -> Vector3<f64> {
        self.frame.center
    }

    /// a_f = ½ Σ x_i × x_{i+1} (Eq. 6).
    pub fn vector_area(&self) -> Vector3<f64> {
        self.frame.vector_area
    }

    /// a_f = |a_f| (Table 1).
    pub fn area(&self) -> f64 {
        self.frame.area
    }

    /// n_f = a_f / a_f (Table 1).
    pub fn normal(&self) -> Vector3<f64> {
        self.frame.normal
    }

    /// h_f = (X_f − 1 c_fᵗ) n_f, vertex heights over the face plane (§4.6).
    pub fn heights(&self) -> DVector<f64> {
        DVector::from_iterator(self.degree(), self.x.iter().map(|p| (p - self.frame.center).dot(&self.frame.normal)))
    }

    /// True when the §4.4 near-degenerate rule applies.
    pub fn is_degenerate(&self) -> bool {
        self.frame.degenerate
    }

    /// I − n_f n_fᵗ, the projection to the face's tangent plane.
    pub fn tangent_projector(&self) -> Matrix3<f64> {
        Matrix3::identity() - self.frame.normal * self.frame.normal.transpose()
    }

    fn to_dense3(m: &Matrix3<f64>) -> DMatrix<f64> {
        DMatrix::from_fn(3, 3, |i, j| m[(i, j)])
    }

    /// G_f = −(1/a_f) \[n_f\] E_fᵗ A_f, 3 × n_f (Eq. 7); zero for degenerate faces (§4.4).
    pub fn gradient(&self) -> DMatrix<f64> {
        if self.frame.degenerate {
            return DMatrix::zeros(3, self.degree());
        }
        let n = Self::to_dense3(&cross_matrix(&self.frame.normal));
        -(n * self.edge_vectors().transpose() * self.average()) / self.frame.area
    }

    /// g_f^v = (1/2a_f) n_f × (x_{i−1} − x_{i+1}), column i of G_f (Eq. 8).
    pub fn gradient_vector(&self, i: usize) -> Vector3<f64> {
        if self.frame.degenerate {
            return Vector3::zeros();
        }
        let n = self.degree();
        let (prev, next) = (self.x[(i + n - 1) % n], self.x[(i + 1) % n]);
        self.frame.normal.cross(&(prev - next)) / (2.0 * self.frame.area)
    }

    /// V_f = E_f (I − n_f n_fᵗ), the discrete flat, n_f × 3 (Eq. 10).
    pub fn flat(&self) -> DMatrix<f64> {
        self.edge_vectors() * Self::to_dense3(&self.tangent_projector())
    }

    /// U_f = (1/a_f) \[n_f\] (B_fᵗ − c_f 1ᵗ), the discrete sharp, 3 × n_f (Eq. 11);
    /// zero for degenerate faces (§4.4).
    pub fn sharp(&self) -> DMatrix<f64> {
        let n = self.degree();
        if self.frame.degenerate {
            return DMatrix::zeros(3, n);
        }
        let (b, c) = (self.edge_midpoints(), self.frame.center);
        let centered = DMatrix::from_fn(3, n, |k, i| b[(i, k)] - c[k]);
        Self::to_dense3(&cross_matrix(&self.frame.normal)) * centered / self.frame.area
    }

    /// P_f = I − V_f U_f, the 1-form projection (Eq. 12); I for degenerate faces.
    pub fn projection(&self) -> DMatrix<f64> {
        let n = self.degree();
        DMatrix::identity(n, n) - self.flat() * self.sharp()
    }

    /// (a_f / n_f) I, the inner product of 0-forms (§4.4).
    pub fn inner_product_0form(&self) -> DMatrix<f64> {
        let n = self.degree();
        DMatrix::identity(n, n) * (self.frame.area / n as f64)
    }

    /// M_f = a_f U_fᵗ U_f + λ P_fᵗ P_f, the inner product of 1-forms (Eq. 13).
    pub fn inner_product_1form(&self, lambda: f64) -> DMatrix<f64> {
        let n = self.degree();
        self.inner_product_1form_stabilized(&(DMatrix::identity(n, n) * lambda))
    }

    /// M_f = a_f U_fᵗ U_f + P_fᵗ Z_f P_f, the generalized stabilization of §4.6
    /// (Z_f symmetric, positive on Ker U_f).
    pub fn inner_product_1form_stabilized(&self, z: &DMatrix<f64>) -> DMatrix<f64> {
        let (u, p) = (self.sharp(), self.projection());
        u.transpose() * &u * self.frame.area + p.transpose() * z * p
    }

    /// 1 / a_f, the inner product of 2-forms (§4.4).
    pub fn inner_product_2form(&self) -> f64 {
        1.0 / self.frame.area
    }

    /// D_fᵗ M_f, the divergence of local 1-forms (§4.5).
    pub fn divergence(&self, lambda: f64) -> DMatrix<f64> {
        self.difference().transpose() * self.inner_product_1form(lambda)
    }

    /// L_f = D_fᵗ M_f D_f, the face Laplacian (Eq. 14).
    pub fn laplacian(&self, lambda: f64) -> DMatrix<f64> {
        let d = self.difference();
        d.transpose() * self.inner_product_1form(lambda) * d
    }

    /// E_D(φ_f) = a_f |G_f φ_f|² + λ |P_f D_f φ_f|² (Eq. 15).
    pub fn dirichlet_energy(&self, phi: &DVector<f64>, lambda: f64) -> f64 {
        let g = self.gradient() * phi;
        let pd = self.projection() * self.difference() * phi;
        self.frame.area * g.norm_squared() + lambda * pd.norm_squared()
    }
}

/// i + 1 mod n, for i < n.
#[inline]
fn next(i: usize, n: usize) -> usize {
    if i + 1 == n {
        0
    } else {
        i + 1
    }
}

/// i − 1 mod n, for i < n.
#[inline]
fn previous(i: usize, n: usize) -> usize {
    if i == 0 {
        n - 1
    } else {
        i - 1
    }
}

/// Reusable buffers for the allocation-free face kernels.
#[derive(Debug, Default, Clone)]
pub struct Scratch {
    columns: Vec<Vector3<f64>>,
}

/// Gradient vectors g_f^v of every corner (Eq. 8) into `out`; zeros for
/// degenerate faces (§4.4).
pub fn gradient_vectors(x: &[Vector3<f64>], frame: &FaceFrame, out: &mut Vec<Vector3<f64>>) {
    out.clear();
    out.resize(x.len(), Vector3::zeros());
    gradient_vectors_into(x, frame, out);
}

/// [`gradient_vectors`] into a slice of length n_f.
fn gradient_vectors_into(x: &[Vector3<f64>], frame: &FaceFrame, out: &mut [Vector3<f64>]) {
    let n = x.len();
    if frame.degenerate {
        out.fill(Vector3::zeros());
        return;
    }
    let scale = 0.5 / frame.area;
    for (i, g) in out.iter_mut().enumerate() {
        *g = frame.normal.cross(&(x[previous(i, n)] - x[next(i, n)])) * scale;
    }
}

/// Columns u_i = (1/a_f) n_f × (m_i − c_f) of the sharp U_f (Eq. 11), m_i the
/// edge midpoints; zeros for degenerate faces.
pub fn sharp_columns(x: &[Vector3<f64>], frame: &FaceFrame, out: &mut Vec<Vector3<f64>>) {
    out.clear();
    out.resize(x.len(), Vector3::zeros());
    sharp_columns_into(x, frame, out);
}

/// [`sharp_columns`] into a slice of length n_f.
fn sharp_columns_into(x: &[Vector3<f64>], frame: &FaceFrame, out: &mut [Vector3<f64>]) {
    let n = x.len();
    if frame.degenerate {
        out.fill(Vector3::zeros());
        return;
    }
    let scale = 1.0 / frame.area;
    for (i, u) in out.iter_mut().enumerate() {
        *u = frame.normal.cross(&((x[i] + x[next(i, n)]) * 0.5 - frame.center)) * scale;
    }
}

/// Writes a_f CᵗC + λ WᵗW into the row-major n×n block `out`, where C holds the
/// tangent `columns` and W = `base` − E_f C with E_f the edge vectors. For
/// C = G_f, base = D_f this is L_f (Eqs. 14–15, since V_f G_f = E_f G_f); for
/// C = U_f, base = I it is M_f (Eq. 13).
///
/// W is a low-rank update of the base (E_f C has rank ≤ 3), so
/// WᵗW = BᵗB − Cᵗ Y − Yᵗ C + Cᵗ S C with Y = E_fᵗ B (3 × n) and S = E_fᵗ E_f
/// (3 × 3): O(n²) work per face instead of the O(n³) of forming W and
/// multiplying, which froze assembly on one large polygon.
/// `work` holds 2n vectors of scratch.
fn stabilized_gram(
    x: &[Vector3<f64>],
    area: f64,
    lambda: f64,
    columns: &[Vector3<f64>],
    base_is_difference: bool,
    work: &mut [Vector3<f64>],
    out: &mut [f64],
) {
    let n = x.len();
    if n <= DIRECT_DEGREE {
        direct_stabilized_gram(x, area, lambda, columns, base_is_difference, out);
        return;
    }
    let edge = |i: usize| x[next(i, n)] - x[i];
    let mut s = Matrix3::zeros();
    for i in 0..n {
        let e = edge(i);
        s += e * e.transpose();
    }
    // Column k of Y = E_fᵗ B: Σ_i e_i B_ik, that is e_k for B = I, and
    // e_{k−1} − e_k for B = D_f (row i of D_f is −1 at i and +1 at i + 1).
    let y = |k: usize| if base_is_difference { edge(previous(k, n)) - edge(k) } else { edge(k) };
    // (BᵗB)_jk: I, or the cyclic path Laplacian DᵗD (2 on the diagonal, −1 between neighbours).
    let base_gram = |j: usize, k: usize| -> f64 {
        match (base_is_difference, j == k) {
            (false, true) => 1.0,
            (false, false) => 0.0,
            (true, true) => 2.0,
            (true, false) => -(f64::from(u8::from(k == next(j, n))) + f64::from(u8::from(j == next(k, n)))),
        }
    };
    let (sc, ys) = work[..2 * n].split_at_mut(n);
    for k in 0..n {
        sc[k] = s * columns[k];
        ys[k] = y(k);
    }
    // The upper triangle, mirrored tile by tile so that the mirrored writes
    // stay in cache on large blocks.
    const TILE: usize = 32;
    for jb in (0..n).step_by(TILE) {
        for kb in (jb..n).step_by(TILE) {
            for j in jb..(jb + TILE).min(n) {
                for k in kb.max(j)..(kb + TILE).min(n) {
                    let w = base_gram(j, k) - columns[j].dot(&ys[k]) - ys[j].dot(&columns[k]) + columns[j].dot(&sc[k]);
                    let value = area * columns[j].dot(&columns[k]) + lambda * w;
                    out[j * n + k] = value;
                    out[k * n + j] = value;
                }
            }
        }
    }
}

/// Faces up to this degree (triangles and quads, most of every mesh) form
/// W = B − E_f C and multiply directly: at n ≤ 4 its n³ work costs less than
/// the fixed part of the rank-3 update.
const DIRECT_DEGREE: usize = 4;

/// [`stabilized_gram`] by forming W = B − E_f C (n ≤ [`DIRECT_DEGREE`]).
fn direct_stabilized_gram(x: &[Vector3<f64>], area: f64, lambda: f64, columns: &[Vector3<f64>], base_is_difference: bool, out: &mut [f64]) {
    let n = x.len();
    let mut w = [[0.0; DIRECT_DEGREE]; DIRECT_DEGREE];
    for (i, row) in w.iter_mut().enumerate().take(n) {
        let e = x[next(i, n)] - x[i];
        for (r, c) in row.iter_mut().zip(columns) {
            *r = -e.dot(c);
        }
        if base_is_difference {
            row[i] -= 1.0;
            row[next(i, n)] += 1.0;
        } else {
            row[i] += 1.0;
        }
    }
    for j in 0..n {
        for k in j..n {
            let s: f64 = w[..n].iter().map(|row| row[j] * row[k]).sum();
            let value = area * columns[j].dot(&columns[k]) + lambda * s;
            out[j * n + k] = value;
            out[k * n + j] = value;
        }
    }
}

/// L_f = a_f G_fᵗ G_f + λ (P_f D_f)ᵗ (P_f D_f) = D_fᵗ M_f D_f (Eqs. 14–15) into the
/// row-major n×n block `out`, without allocating once `scratch` has grown.
pub fn laplacian_block(x: &[Vector3<f64>], lambda: f64, scratch: &mut Scratch, out: &mut [f64]) -> FaceFrame {
    face_block(x, lambda, scratch, out, gradient_vectors_into, true)
}

/// M_f = a_f U_fᵗ U_f + λ P_fᵗ P_f (Eq. 13) into the row-major n×n block `out`.
pub fn inner_product_block(x: &[Vector3<f64>], lambda: f64, scratch: &mut Scratch, out: &mut [f64]) -> FaceFrame {
    face_block(x, lambda, scratch, out, sharp_columns_into, false)
}

/// Faces up to this degree use stack buffers in [`face_block`].
const STACK_DEGREE: usize = 8;

/// Computes the tangent columns (G_f or U_f) of a face into a slice.
type ColumnsOf = fn(&[Vector3<f64>], &FaceFrame, &mut [Vector3<f64>]);

/// Shared driver of the block kernels: columns C, then a_f CᵗC + λ WᵗW.
fn face_block(
    x: &[Vector3<f64>],
    lambda: f64,
    scratch: &mut Scratch,
    out: &mut [f64],
    columns_of: ColumnsOf,
    base_is_difference: bool,
) -> FaceFrame {
    let n = x.len();
    let frame = FaceFrame::new(x);
    if n <= STACK_DEGREE {
        let mut columns = [Vector3::zeros(); STACK_DEGREE];
        let mut work = [Vector3::zeros(); 2 * STACK_DEGREE];
        columns_of(x, &frame, &mut columns[..n]);
        stabilized_gram(x, frame.area, lambda, &columns[..n], base_is_difference, &mut work, out);
    } else {
        scratch.columns.clear();
        scratch.columns.resize(3 * n, Vector3::zeros());
        let (columns, work) = scratch.columns.split_at_mut(n);
        columns_of(x, &frame, columns);
        stabilized_gram(x, frame.area, lambda, columns, base_is_difference, work, out);
    }
    frame
}
