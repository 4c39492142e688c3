//! Curvature from the Laplacian (§7.1, Fig. 2).

use crate::dec;
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use crate::sparse::mul_vec;

/// Mean curvature per vertex, H_v = n_v · (L X)_v / (2 a_v) (§7.1, Fig. 2),
/// positive on a sphere with outward normals. Fails on isolated vertices
/// (a_v = 0) and on vertices whose normal is undefined.
pub fn mean_curvature(mesh: &PolyMesh, lambda: f64) -> Result<Vec<f64>> {
    mesh.require_no_isolated_vertices("mean curvature")?;
    let l = dec::laplacian(mesh, lambda)?;
    let areas = dec::vertex_areas(mesh);
    let normals = dec::vertex_normals(mesh);
    let mut lx = [Vec::new(), Vec::new(), Vec::new()];
    for (k, out) in lx.iter_mut().enumerate() {
        let coordinate: Vec<f64> = mesh.positions().iter().map(|p| p[k]).collect();
        *out = mul_vec(&l, &coordinate);
    }
    (0..mesh.vertex_count())
        .map(|v| {
            if !(areas[v] > 0.0) || normals[v].norm_squared() == 0.0 {
                return Err(Error::UnsupportedMesh(format!(
                    "mean curvature is undefined at vertex {v}: its faces have zero total area or cancelling normals"
                )));
            }
            let n = normals[v];
            Ok((n.x * lx[0][v] + n.y * lx[1][v] + n.z * lx[2][v]) / (2.0 * areas[v]))
        })
        .collect()
}
