//! Parameterization of disk-like polygon meshes (§6.1 Eq. 22, §7.2, Figs. 7
//! and 10), never triangulating: a Tutte embedding onto the unit disk, the
//! spectral conformal map of Mullen et al. 2008, As-Rigid-As-Possible (Liu
//! et al. 2008) local/global iterations, and projected Newton on any
//! isotropic distortion Ψ (symmetric Dirichlet, ARAP, MIPS conformal) with
//! the flip-avoiding line search of Smith & Schaefer 2015.
//!
//! The 2D deformation gradient of face f is F_f = T_fᵗ G_f U_f (2×2), with
//! G_f from Eq. 7 on the rest shape, T_f the face's tangent frame and U_f the
//! face's parameter coordinates (n_f × 2). Eq. 22 is
//! E(U) = Σ_f a_f Ψ(F_f) + λ ‖P_f D_f U_f‖², and since the polygon Laplacian
//! is L_f = a_f G_fᵗG_f + λ D_fᵗP_fᵗP_f D_f (Eq. 14), the stabilization is
//! the quadratic form of L − Σ_f a_f K_fᵗK_f with K_f = T_fᵗ G_f.
//!
//! Commentary: meshes are rescaled to unit area for every optimization, as in
//! the paper, and the results scaled back, so tolerances mean the same on any
//! model.

mod arap;
mod isotropic;
mod newton;
mod spectral;
mod tutte;

pub use arap::{arap, ArapOptions, DIRECT_ARAP_VERTICES};
pub use isotropic::{DistortionEnergy, SignedSvd};
pub use newton::{minimize_distortion, NewtonOptions, DIRECT_NEWTON_UNKNOWNS};
pub use spectral::{conformal_energy_matrix, spectral_conformal, AreaTerm, SpectralConformal, SpectralOptions, DIRECT_SPECTRAL_UNKNOWNS};
pub use tutte::tutte;

use crate::dec;
use crate::error::{Error, Result};
use crate::local::Face;
use crate::mesh::PolyMesh;
use crate::vector::TangentFrames;
use nalgebra::{Dyn, Matrix2, OMatrix, Vector2, U2};
use std::borrow::Cow;

/// Checks that the mesh's faces form a topological disk: one face-connected
/// component, one boundary loop, genus 0. Vertices in no face are not counted
/// (the parameterizations give them `NaN`).
pub fn require_disk(mesh: &PolyMesh) -> Result<()> {
    let topo = mesh.topology();
    let loops = topo.boundary_loops().len();
    let isolated = (0..mesh.vertex_count()).filter(|&v| topo.vertex_corners(v).is_empty()).count();
    let components = topo.component_count() - isolated;
    let chi = (mesh.vertex_count() - isolated) as i64 - mesh.edge_count() as i64 + mesh.face_count() as i64;
    if components == 1 && loops == 1 && chi == 1 {
        return Ok(());
    }
    let genus = (2 * components as i64 - chi - loops as i64) as f64 / 2.0;
    let split = if components > 1 { "; parameterize each component (PolyMesh::components) by itself" } else { "" };
    Err(Error::UnsupportedMesh(format!(
        "parameterization needs a disk (one component, one boundary loop, genus 0); this mesh has {components} component(s), {loops} boundary loop(s) and genus {genus}{split}"
    )))
}

/// The disk's own mesh when a disk-like mesh also has vertices in no face
/// (`None` when it has none): a parameterization runs on it and gives those
/// vertices `NaN` with [`scatter_uv`].
pub(crate) fn disk_without_isolated(mesh: &PolyMesh) -> Result<Option<crate::mesh::Components>> {
    require_disk(mesh)?;
    let components = mesh.components();
    Ok((!components.is_whole()).then_some(components))
}

/// Per-vertex parameter points of the whole mesh from the disk's.
pub(crate) fn scatter_uv(components: &crate::mesh::Components, uv: Vec<Vector2<f64>>) -> Vec<Vector2<f64>> {
    components.scatter_vertices(&[uv], Vector2::repeat(f64::NAN))
}

/// The disk's mesh of `components` (a single component).
pub(crate) fn disk_mesh<'a>(components: &'a crate::mesh::Components, whole: &'a PolyMesh) -> &'a PolyMesh {
    components.parts()[0].mesh(whole)
}

/// Signed area of a 2D polygon (shoelace).
pub fn signed_area(points: &[Vector2<f64>]) -> f64 {
    (0..points.len()).map(|i| points[i].perp(&points[(i + 1) % points.len()])).sum::<f64>() / 2.0
}

/// Faces whose parameter polygon has non-positive signed area (flipped or degenerate).
pub fn flipped_faces(mesh: &PolyMesh, uv: &[Vector2<f64>]) -> Vec<usize> {
    mesh.faces()
        .enumerate()
        .filter(|(_, face)| signed_area(&face.iter().map(|&v| uv[v as usize]).collect::<Vec<_>>()) <= 0.0)
        .map(|(f, _)| f)
        .collect()
}

/// Per-face distortion of a parameterization: singular values σ₁ ≥ σ₂ of F_f.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Distortion {
    /// Quasi-conformal distortion σ₁ / σ₂ (1 for a conformal map).
    pub conformal: f64,
    /// Area distortion σ₁ σ₂ (1 for an area-preserving map), unsigned: a
    /// face the map flips has a positive value too ([`flipped_faces`] finds those).
    pub area: f64,
}

/// A parameterization found by an iterative method ([`arap`], [`minimize_distortion`]) and how it was reached.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameterization {
    /// Parameter coordinates per vertex (mesh units).
    pub uv: Vec<Vector2<f64>>,
    /// Iterations done (local/global or Newton).
    pub iterations: usize,
    /// Energy of Eq. 22 (mesh at unit area) per iteration, starting with the initial one.
    pub energies: Vec<f64>,
    /// The final energy gradient's L∞ norm (mesh at unit area).
    pub gradient_norm: f64,
    /// Conjugate-gradient iterations over all linear solves; 0 where the
    /// system is factored instead ([`DIRECT_ARAP_VERTICES`],
    /// [`DIRECT_NEWTON_UNKNOWNS`]).
    pub linear_iterations: usize,
    /// Faces left out of the distortion energy Ψ because their rest polygon
    /// is degenerate (§4.4: no gradient, so no deformation gradient); their
    /// stabilization term still holds them.
    pub skipped_faces: usize,
}

impl Parameterization {
    /// The result of an optimization run on the unit-area mesh, with `uv`
    /// scaled back to mesh units (divided by the unit-area `scale`).
    pub(crate) fn scaled_back(
        uv: Vec<Vector2<f64>>,
        scale: f64,
        iterations: usize,
        energies: Vec<f64>,
        gradient_norm: f64,
        linear_iterations: usize,
        skipped_faces: usize,
    ) -> Self {
        Self { uv: uv.into_iter().map(|u| u / scale).collect(), iterations, energies, gradient_norm, linear_iterations, skipped_faces }
    }
}

/// Per-face data every flattening reuses: K_f = T_fᵗ G_f (2 × n_f), a_f,
/// and whether the rest face is degenerate (G_f = 0, §4.4).
pub(crate) struct FaceJacobians {
    pub(crate) tangent_gradients: Vec<OMatrix<f64, U2, Dyn>>,
    pub(crate) areas: Vec<f64>,
    pub(crate) degenerate: Vec<bool>,
}

impl FaceJacobians {
    pub(crate) fn new(mesh: &PolyMesh) -> Result<Self> {
        let frames = TangentFrames::new(mesh)?;
        let mut tangent_gradients = Vec::with_capacity(mesh.face_count());
        let mut areas = Vec::with_capacity(mesh.face_count());
        let mut degenerate = Vec::with_capacity(mesh.face_count());
        for (f, face) in mesh.faces().enumerate() {
            let rest = Face::new(face.iter().map(|&v| mesh.positions()[v as usize]).collect())?;
            tangent_gradients.push(frames.face_frames[f].transpose() * rest.gradient());
            areas.push(rest.area());
            degenerate.push(rest.is_degenerate());
        }
        Ok(Self { tangent_gradients, areas, degenerate })
    }

    /// Number of degenerate rest faces.
    pub(crate) fn degenerate_count(&self) -> usize {
        self.degenerate.iter().filter(|&&d| d).count()
    }

    /// F_f = T_fᵗ G_f U_f.
    pub(crate) fn jacobian(&self, face: &[u32], f: usize, uv: &[Vector2<f64>]) -> Matrix2<f64> {
        let g = &self.tangent_gradients[f];
        let mut m = Matrix2::zeros();
        for (i, &v) in face.iter().enumerate() {
            for r in 0..2 {
                m[(r, 0)] += g[(r, i)] * uv[v as usize].x;
                m[(r, 1)] += g[(r, i)] * uv[v as usize].y;
            }
        }
        m
    }
}

/// The mesh rescaled to unit area and the factor used (positions × scale).
/// Extreme coordinates ([`crate::mesh::SAFE_COORDINATES`]) are first brought
/// to a largest coordinate of 1, where their area is in double range.
pub(crate) fn unit_area(mesh: &PolyMesh) -> Result<(PolyMesh, f64)> {
    let (mesh, largest) = mesh.at_safe_scale()?;
    let mesh = mesh.as_ref();
    let area: f64 = dec::face_areas(mesh).iter().sum();
    if !(area > 0.0 && area.is_finite()) {
        return Err(Error::UnsupportedMesh("the mesh has zero area".into()));
    }
    let scale = 1.0 / area.sqrt();
    let faces: Vec<Vec<usize>> = mesh.faces().map(|f| f.iter().map(|&v| v as usize).collect()).collect();
    Ok((PolyMesh::new(mesh.positions().iter().map(|p| p * scale).collect(), &faces)?, scale / largest))
}

/// The Tutte embedding of the unit-area mesh, scaled to unit area (π → 1).
pub(crate) fn unit_tutte(unit: &PolyMesh) -> Result<Vec<Vector2<f64>>> {
    Ok(tutte(unit)?.into_iter().map(|u| u / std::f64::consts::PI.sqrt()).collect())
}

pub(crate) fn closest_rotation(m: &Matrix2<f64>) -> Matrix2<f64> {
    let angle = (m[(1, 0)] - m[(0, 1)]).atan2(m[(0, 0)] + m[(1, 1)]);
    let (s, c) = angle.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// A mesh and a map of it, each borrowed or scaled.
type ScaledMap<'a> = (Cow<'a, PolyMesh>, Cow<'a, [Vector2<f64>]>);

/// `mesh` at its safe scale ([`PolyMesh::at_safe_scale`]) and `uv` divided
/// by the same factor: mesh and map scaled alike keep every Jacobian.
fn map_at_safe_scale<'a>(mesh: &'a PolyMesh, uv: &'a [Vector2<f64>]) -> Result<ScaledMap<'a>> {
    let (mesh, factor) = mesh.at_safe_scale()?;
    let uv = match mesh {
        Cow::Borrowed(_) => Cow::Borrowed(uv),
        Cow::Owned(_) => Cow::Owned(uv.iter().map(|u| u / factor).collect()),
    };
    Ok((mesh, uv))
}

/// Per-face distortion of `uv` on `mesh`; NaN in both fields on faces whose
/// rest polygon is degenerate (they have no deformation gradient, §4.4).
pub fn distortion(mesh: &PolyMesh, uv: &[Vector2<f64>]) -> Result<Vec<Distortion>> {
    if uv.len() != mesh.vertex_count() {
        return Err(Error::InvalidArgument(format!("{} parameter points for {} vertices", uv.len(), mesh.vertex_count())));
    }
    if uv.iter().any(|u| !(u.x.is_finite() && u.y.is_finite())) {
        return Err(Error::InvalidArgument("parameter points must be finite".into()));
    }
    let (mesh, uv) = map_at_safe_scale(mesh, uv)?;
    let jacobians = FaceJacobians::new(&mesh)?;
    Ok(mesh
        .faces()
        .enumerate()
        .map(|(f, face)| {
            if jacobians.degenerate[f] {
                return Distortion { conformal: f64::NAN, area: f64::NAN };
            }
            let svd = SignedSvd::new(&jacobians.jacobian(face, f, &uv));
            let (s1, s2) = (svd.sigma[0], svd.sigma[1].abs());
            Distortion { conformal: if s2 > 0.0 { s1 / s2 } else { f64::INFINITY }, area: s1 * s2 }
        })
        .collect())
}

/// The area-weighted mean of σ₁/σ₂ over the faces where it is defined, and
/// how many degenerate rest faces were left out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeanDistortion {
    /// Area-weighted mean quasi-conformal distortion (1 for a conformal map).
    pub mean: f64,
    /// Degenerate rest faces left out of the mean.
    pub skipped_faces: usize,
}

/// [`mean_conformal_distortion`] with the count of faces it left out.
pub fn mean_distortion(mesh: &PolyMesh, uv: &[Vector2<f64>]) -> Result<MeanDistortion> {
    // Relative weights, so taken at the safe scale too, where `distortion` finds nothing to rescale.
    let (mesh, uv) = map_at_safe_scale(mesh, uv)?;
    let d = distortion(&mesh, &uv)?;
    let areas = dec::face_areas(&mesh);
    let (mut sum, mut weight, mut skipped) = (0.0, 0.0, 0);
    for (d, a) in d.iter().zip(&areas) {
        if d.conformal.is_nan() {
            skipped += 1;
        } else {
            sum += d.conformal * a;
            weight += a;
        }
    }
    let mean = if weight > 0.0 { sum / weight } else { f64::NAN };
    Ok(MeanDistortion { mean, skipped_faces: skipped })
}

/// Area-weighted mean of the per-face quasi-conformal distortion σ₁/σ₂ (the
/// paper's Fig. 10 measure; 1 for a conformal map), over the faces whose
/// rest polygon is not degenerate.
pub fn mean_conformal_distortion(mesh: &PolyMesh, uv: &[Vector2<f64>]) -> Result<f64> {
    Ok(mean_distortion(mesh, uv)?.mean)
}
