//! Curvature from the Laplacian (§7.1, Fig. 2).

use crate::dec;
use crate::error::Result;
use crate::mesh::PolyMesh;
use crate::sparse::mul_vec;

/// Mean curvature per vertex, H_v = n_v · (L X)_v / (2 a_v) (§7.1, Fig. 2),
/// positive on a sphere with outward normals. `NaN` where it is undefined: at
/// vertices in no face and at vertices whose faces are all degenerate (a_v
/// carries no area, §4.4). Vertices whose vector areas cancel use the
/// fallback normal of [`dec::NormalSource::LargestFace`].
pub fn mean_curvature(mesh: &PolyMesh, lambda: f64) -> Result<Vec<f64>> {
    let l = dec::laplacian(mesh, lambda)?;
    let areas = dec::vertex_areas(mesh);
    let (normals, sources) = dec::vertex_normals_with_sources(mesh, &dec::face_frames(mesh));
    let mut lx = [Vec::new(), Vec::new(), Vec::new()];
    for (k, out) in lx.iter_mut().enumerate() {
        let coordinate: Vec<f64> = mesh.positions().iter().map(|p| p[k]).collect();
        *out = mul_vec(&l, &coordinate);
    }
    Ok((0..mesh.vertex_count())
        .map(|v| {
            if !sources[v].has_area() {
                return f64::NAN;
            }
            let n = normals[v];
            (n.x * lx[0][v] + n.y * lx[1][v] + n.z * lx[2][v]) / (2.0 * areas[v])
        })
        .collect())
}
