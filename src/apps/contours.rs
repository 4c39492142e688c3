//! Suggestive contours and silhouettes of polygon meshes (DeCarlo et al.
//! 2003 with the adjoint shape operator, §7.2, Fig. 11).
//!
//! For a camera at o: the view vector u_v = x_v − o is projected on the
//! tangent plane of vertex v and normalized, and the radial curvature is
//! κ_v = u_vᵗ S̃_v u_v with the adjoint shape operator S̃_v (Eq. 26), written
//! through its principal curvatures and directions. Suggestive contours are
//! the zero level set of κ traced per polygon, kept on faces where the
//! directional derivative u_fᵗ (G_f κ) (Eq. 7, u_f the projected view vector
//! at the face centre) exceeds a threshold; silhouettes are the zero level set
//! of n_vᵗ (x_v − o). Level sets are traced on the polygons themselves: each
//! crossing of a polygon edge is a point, consecutive crossings around the
//! polygon are joined.

use crate::apps::level_set::zero_level_set;
use crate::dec;
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use crate::shape::{vertex_curvatures, Curvatures};
use crate::sparse::{spmv, Csr};
use crate::vector::Connection;
use nalgebra::Vector3;

/// A segment of a contour, in world coordinates.
pub type Segment = [Vector3<f64>; 2];

/// Contour lines for one camera position.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Contours {
    /// Suggestive contours (zero radial curvature, trimmed).
    pub suggestive: Vec<Segment>,
    /// Silhouettes (n_v · (x_v − o) = 0).
    pub silhouette: Vec<Segment>,
}

/// Everything that does not depend on the camera: vertex curvatures, normals,
/// face centres and normals, and the stacked face gradient.
#[derive(Debug, Clone)]
pub struct ContourExtractor {
    curvatures: Vec<Curvatures>,
    normals: Vec<Vector3<f64>>,
    centers: Vec<Vector3<f64>>,
    face_normals: Vec<Vector3<f64>>,
    gradient: Csr,
}

fn tangent_unit(u: Vector3<f64>, n: &Vector3<f64>) -> Vector3<f64> {
    let t = u - n * n.dot(&u);
    let len = t.norm();
    if len > 0.0 {
        t / len
    } else {
        Vector3::zeros()
    }
}

impl ContourExtractor {
    /// Precomputes the camera-independent parts.
    pub fn new(mesh: &PolyMesh) -> Result<Self> {
        let connection = Connection::levi_civita(mesh)?;
        let curvatures = vertex_curvatures(mesh, &connection)?;
        let frames = dec::face_frames(mesh);
        let centers = frames.iter().map(|f| f.center).collect();
        let face_normals = frames.iter().map(|f| f.normal).collect();
        Ok(Self { curvatures, normals: connection.vertex_normals.clone(), centers, face_normals, gradient: dec::gradient(mesh) })
    }

    /// Radial curvature κ_v along the projected view direction from `camera`.
    pub fn radial_curvature(&self, mesh: &PolyMesh, camera: &Vector3<f64>) -> Vec<f64> {
        mesh.positions()
            .iter()
            .zip(&self.normals)
            .zip(&self.curvatures)
            .map(|((x, n), k)| {
                let u = tangent_unit(x - camera, n);
                k.principal[0] * u.dot(&k.directions[0]).powi(2) + k.principal[1] * u.dot(&k.directions[1]).powi(2)
            })
            .collect()
    }

    /// Suggestive contours (where u_fᵗ G_f κ > `threshold`) and silhouettes.
    pub fn extract(&self, mesh: &PolyMesh, camera: &Vector3<f64>, threshold: f64) -> Result<Contours> {
        if !camera.iter().all(|c| c.is_finite()) || !threshold.is_finite() {
            return Err(Error::InvalidArgument("the camera position and the threshold must be finite".into()));
        }
        if mesh.vertex_count() != self.normals.len() || mesh.face_count() != self.centers.len() {
            return Err(Error::InvalidArgument("this contour extractor was built for another mesh".into()));
        }
        let kappa = self.radial_curvature(mesh, camera);
        let mut gradient = vec![0.0; 3 * mesh.face_count()];
        spmv(&self.gradient, &kappa, &mut gradient);
        let keep = |f: usize| {
            let u = tangent_unit(self.centers[f] - camera, &self.face_normals[f]);
            let g = Vector3::new(gradient[3 * f], gradient[3 * f + 1], gradient[3 * f + 2]);
            u.dot(&g) > threshold
        };
        let facing: Vec<f64> = mesh.positions().iter().zip(&self.normals).map(|(x, n)| n.dot(&(x - camera))).collect();
        Ok(Contours { suggestive: zero_level_set(mesh, &kappa, keep), silhouette: zero_level_set(mesh, &facing, |_| true) })
    }
}

/// One-shot [`ContourExtractor::extract`].
pub fn contours(mesh: &PolyMesh, camera: &Vector3<f64>, threshold: f64) -> Result<Contours> {
    ContourExtractor::new(mesh)?.extract(mesh, camera, threshold)
}
