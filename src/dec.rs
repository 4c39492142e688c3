//! Global discrete exterior calculus on polygon meshes (§4): exterior
//! derivatives, Hodge stars (inner products), divergence, curl, the Laplacian
//! and the stacked face gradient, plus the per-element geometry they use.
//!
//! Sign conventions: global edges run from the lower to the higher vertex id;
//! (d0 φ)_e = φ_hi − φ_lo. The Laplacian is positive semi-definite
//! (L = d0ᵗ star1 d0, the Dirichlet energy of Eq. 15).

use crate::error::{Error, Result};
use crate::local::{self, FaceFrame, Scratch};
use crate::mesh::PolyMesh;
use crate::sparse::{csr_from_parts, diagonal, Csr};
use nalgebra::Vector3;

/// Checks that λ is a finite, non-negative stabilization weight.
pub fn check_lambda(lambda: f64) -> Result<()> {
    if lambda.is_finite() && lambda >= 0.0 {
        Ok(())
    } else {
        Err(Error::InvalidArgument(format!("lambda must be finite and >= 0, got {lambda}")))
    }
}

/// Frame (c_f, a_f, n_f, degeneracy) of every face.
pub fn face_frames(mesh: &PolyMesh) -> Vec<FaceFrame> {
    let mut x = Vec::new();
    (0..mesh.face_count())
        .map(|f| {
            mesh.face_positions_into(f, &mut x);
            FaceFrame::new(&x)
        })
        .collect()
}

/// Face areas a_f = |a_f| (Eq. 6).
pub fn face_areas(mesh: &PolyMesh) -> Vec<f64> {
    face_frames(mesh).iter().map(|fr| fr.area).collect()
}

/// Polygonal vector areas a_f (Eq. 6).
pub fn face_vector_areas(mesh: &PolyMesh) -> Vec<Vector3<f64>> {
    face_frames(mesh).iter().map(|fr| fr.vector_area).collect()
}

/// Face normals n_f = a_f / a_f.
pub fn face_normals(mesh: &PolyMesh) -> Vec<Vector3<f64>> {
    face_frames(mesh).iter().map(|fr| fr.normal).collect()
}

/// Face centers c_f (vertex averages, Table 1).
pub fn face_centers(mesh: &PolyMesh) -> Vec<Vector3<f64>> {
    face_frames(mesh).iter().map(|fr| fr.center).collect()
}

/// Vertex areas a_v = Σ_{f∋v} a_f / n_f (§6.3; the 0-form inner product of §4.4).
pub fn vertex_areas(mesh: &PolyMesh) -> Vec<f64> {
    vertex_areas_from_frames(mesh, &face_frames(mesh))
}

/// [`vertex_areas`] from one frame per face ([`face_frames`]), for callers that also need the frames.
pub(crate) fn vertex_areas_from_frames(mesh: &PolyMesh, frames: &[FaceFrame]) -> Vec<f64> {
    let mut areas = vec![0.0; mesh.vertex_count()];
    for (f, frame) in frames.iter().enumerate() {
        let face = mesh.face(f);
        let share = frame.area / face.len() as f64;
        for &v in face {
            areas[v as usize] += share;
        }
    }
    areas
}

/// Vertex normals n_v: the normalized sum of the incident faces' vector areas
/// (§5), with the fallbacks of [`NormalSource`] where that sum says nothing:
/// never zero, `NaN` only at vertices in no face.
pub fn vertex_normals(mesh: &PolyMesh) -> Vec<Vector3<f64>> {
    vertex_normals_from_frames(mesh, &face_frames(mesh))
}

/// [`vertex_normals`] from already computed face frames.
pub fn vertex_normals_from_frames(mesh: &PolyMesh, frames: &[FaceFrame]) -> Vec<Vector3<f64>> {
    vertex_normals_with_sources(mesh, frames).0
}

/// Where a vertex normal comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalSource {
    /// The normalized sum of the incident faces' vector areas (§5).
    VectorAreas,
    /// The incident vector areas cancel (|Σ a_f| ≤ [`NORMAL_CANCELLATION`] ·
    /// Σ a_f, e.g. a fold or faces of opposite orientation): the normal of the
    /// largest non-degenerate incident face.
    LargestFace,
    /// Every incident face is degenerate (§4.4): the normal of the
    /// least-squares plane through the vertex and its face neighbours,
    /// oriented along the (tiny) vector-area sum when it has a direction.
    NeighbourPlane,
    /// The vertex belongs to no face: its normal is `NaN`.
    Isolated,
}

impl NormalSource {
    /// True when at least one incident face has an area (§4.4): the vertex
    /// has a mass a_v and the quantities divided by it are defined.
    pub fn has_area(self) -> bool {
        matches!(self, NormalSource::VectorAreas | NormalSource::LargestFace)
    }
}

/// Relative size below which the sum of a vertex's vector areas is taken to cancel.
pub const NORMAL_CANCELLATION: f64 = 1e-10;

/// [`vertex_normals`] and, per vertex, which rule gave its normal.
pub fn vertex_normals_with_sources(mesh: &PolyMesh, frames: &[FaceFrame]) -> (Vec<Vector3<f64>>, Vec<NormalSource>) {
    let nv = mesh.vertex_count();
    let mut sums = vec![Vector3::zeros(); nv];
    let mut totals = vec![0.0; nv];
    let mut largest: Vec<Option<(f64, usize)>> = vec![None; nv];
    for (f, (face, frame)) in mesh.faces().zip(frames).enumerate() {
        for &v in face {
            let v = v as usize;
            sums[v] += frame.vector_area;
            totals[v] += frame.area;
            if !frame.degenerate && largest[v].is_none_or(|(area, _)| frame.area > area) {
                largest[v] = Some((frame.area, f));
            }
        }
    }
    let mut normals = Vec::with_capacity(nv);
    let mut sources = Vec::with_capacity(nv);
    for v in 0..nv {
        let (n, source) = if mesh.topology().vertex_corners(v).is_empty() {
            (Vector3::repeat(f64::NAN), NormalSource::Isolated)
        } else if let Some((_, f)) = largest[v] {
            let length = sums[v].norm();
            if length > NORMAL_CANCELLATION * totals[v] {
                (sums[v] / length, NormalSource::VectorAreas)
            } else {
                (frames[f].normal, NormalSource::LargestFace)
            }
        } else {
            (neighbour_plane_normal(mesh, v, &sums[v]), NormalSource::NeighbourPlane)
        };
        normals.push(n);
        sources.push(source);
    }
    (normals, sources)
}

/// Unit normal of the least-squares plane through vertex `v` and the other
/// vertices of its faces, oriented along `hint` (or, without one, so that its
/// largest coordinate is positive).
fn neighbour_plane_normal(mesh: &PolyMesh, v: usize, hint: &Vector3<f64>) -> Vector3<f64> {
    let x = mesh.positions();
    let mut points = vec![x[v]];
    for f in mesh.topology().vertex_faces(v) {
        points.extend(mesh.face(f).iter().map(|&w| x[w as usize]));
    }
    let center = points.iter().sum::<Vector3<f64>>() / points.len() as f64;
    let covariance: nalgebra::Matrix3<f64> = points.iter().map(|p| (p - center) * (p - center).transpose()).sum();
    let eigen = covariance.symmetric_eigen();
    let smallest = eigen.eigenvalues.imin();
    let mut n: Vector3<f64> = eigen.eigenvectors.column(smallest).into_owned();
    let reference = if hint.norm() > 0.0 { n.dot(hint) } else { n[n.iamax()] };
    if reference < 0.0 {
        n = -n;
    }
    n
}

/// d0, E × V: (d0 φ)_e = φ_hi − φ_lo; restricted to a face it is D_f up to the
/// edge signs (§4.1).
pub fn d0(mesh: &PolyMesh) -> Csr {
    let edges = mesh.topology().edges();
    let indptr = (0..=edges.len() as u32).map(|e| 2 * e).collect();
    let indices = edges.iter().flat_map(|&[lo, hi]| [lo, hi]).collect();
    let values = edges.iter().flat_map(|_| [-1.0, 1.0]).collect();
    csr_from_parts((edges.len(), mesh.vertex_count()), indptr, indices, values)
}

/// d1, F × E: sums the signed circulation of a 1-form around each face;
/// restricted to a face it is 1_fᵗ (§4.1). d1 d0 = 0.
pub fn d1(mesh: &PolyMesh) -> Csr {
    let topo = mesh.topology();
    let offsets = mesh.face_offsets();
    let mut indptr = Vec::with_capacity(offsets.len());
    let mut indices = Vec::with_capacity(mesh.corner_count());
    let mut values = Vec::with_capacity(mesh.corner_count());
    let mut row: Vec<(u32, f64)> = Vec::new();
    indptr.push(0u32);
    for w in offsets.windows(2) {
        row.clear();
        row.extend((w[0] as usize..w[1] as usize).map(|c| (topo.corner_edge(c) as u32, topo.corner_sign(c))));
        row.sort_unstable_by_key(|p| p.0);
        indices.extend(row.iter().map(|p| p.0));
        values.extend(row.iter().map(|p| p.1));
        indptr.push(indices.len() as u32);
    }
    csr_from_parts((mesh.face_count(), mesh.edge_count()), indptr, indices, values)
}

/// star0 = diag(a_v), the inner product of 0-forms (§4.4).
pub fn star0(mesh: &PolyMesh) -> Csr {
    diagonal(&vertex_areas(mesh))
}

/// star1 = Σ_f S_fᵗ M_f S_f, E × E, the inner product of 1-forms assembled from
/// Eq. 13 with the face's edge signs S_f.
pub fn star1(mesh: &PolyMesh, lambda: f64) -> Result<Csr> {
    check_lambda(lambda)?;
    mesh.require_assemblable("star1", 1)?;
    let topo = mesh.topology();
    let offsets = mesh.face_offsets();
    let mut x = Vec::new();
    let mut scratch = Scratch::default();
    Ok(mesh.edge_block_pattern().assemble(offsets, |f, block| {
        mesh.face_positions_into(f, &mut x);
        local::inner_product_block(&x, lambda, &mut scratch, block);
        let n = x.len();
        let base = offsets[f] as usize;
        for i in 0..n {
            for j in 0..n {
                block[i * n + j] *= topo.corner_sign(base + i) * topo.corner_sign(base + j);
            }
        }
    }))
}

/// star2 = diag(1/a_f), the inner product of 2-forms (§4.4); 0 on degenerate faces.
pub fn star2(mesh: &PolyMesh) -> Csr {
    let inv: Vec<f64> = face_frames(mesh).iter().map(|fr| if fr.degenerate { 0.0 } else { 1.0 / fr.area }).collect();
    diagonal(&inv)
}

/// Divergence of 1-forms, V × E: d0ᵗ star1 = Σ_f D_fᵗ M_f (§4.5).
pub fn divergence(mesh: &PolyMesh, lambda: f64) -> Result<Csr> {
    let s1 = star1(mesh, lambda)?;
    Ok(&d0(mesh).transpose_view().to_csr() * &s1)
}

/// Curl of 1-forms, F × E: d1, restricted to a face 1_fᵗ (§4.5).
pub fn curl(mesh: &PolyMesh) -> Csr {
    d1(mesh)
}

/// The Laplacian L = Σ_f D_fᵗ M_f D_f (Eq. 14), V × V, symmetric positive
/// semi-definite; equal to d0ᵗ star1 d0 and, on triangles, to the cotan Laplacian.
pub fn laplacian(mesh: &PolyMesh, lambda: f64) -> Result<Csr> {
    laplacian_passing_frames(mesh, lambda, |_| {})
}

/// [`laplacian`] and the frame of every face ([`face_frames`]), which its assembly builds anyway.
pub(crate) fn laplacian_and_frames(mesh: &PolyMesh, lambda: f64) -> Result<(Csr, Vec<FaceFrame>)> {
    let mut frames = Vec::with_capacity(mesh.face_count());
    let laplacian = laplacian_passing_frames(mesh, lambda, |frame| frames.push(frame))?;
    Ok((laplacian, frames))
}

/// [`laplacian`], handing each face's frame to `frame`, face by face in order.
fn laplacian_passing_frames(mesh: &PolyMesh, lambda: f64, mut frame: impl FnMut(FaceFrame)) -> Result<Csr> {
    check_lambda(lambda)?;
    mesh.require_assemblable("the Laplacian", 1)?;
    let mut x = Vec::new();
    let mut scratch = Scratch::default();
    Ok(mesh.vertex_block_pattern().assemble(mesh.face_offsets(), |f, block| {
        mesh.face_positions_into(f, &mut x);
        frame(local::laplacian_block(&x, lambda, &mut scratch, block));
    }))
}

/// The stacked face gradient, 3F × V: rows 3f..3f+2 are G_f (Eq. 7), with
/// column v holding g_f^v (Eq. 8).
pub fn gradient(mesh: &PolyMesh) -> Csr {
    gradient_from_frames(mesh, &face_frames(mesh))
}

/// [`gradient`] from one frame per face ([`face_frames`]), for callers that also need the frames.
pub(crate) fn gradient_from_frames(mesh: &PolyMesh, frames: &[FaceFrame]) -> Csr {
    let mut indptr = Vec::with_capacity(3 * mesh.face_count() + 1);
    let mut indices = Vec::with_capacity(3 * mesh.corner_count());
    let mut values = Vec::with_capacity(3 * mesh.corner_count());
    indptr.push(0u32);
    let (mut x, mut g) = (Vec::new(), Vec::new());
    let mut order: Vec<usize> = Vec::new();
    for (f, frame) in frames.iter().enumerate() {
        mesh.face_positions_into(f, &mut x);
        local::gradient_vectors(&x, frame, &mut g);
        let face = mesh.face(f);
        order.clear();
        order.extend(0..face.len());
        order.sort_unstable_by_key(|&i| face[i]);
        for axis in [0, 1, 2] {
            for &i in &order {
                indices.push(face[i]);
                values.push(g[i][axis]);
            }
            indptr.push(indices.len() as u32);
        }
    }
    csr_from_parts((3 * mesh.face_count(), mesh.vertex_count()), indptr, indices, values)
}
