//! Parameterization (§6.1 Eq. 22, §7.2): Tutte and ARAP on disk-like polygon meshes.

use nalgebra::Vector3;
use polyddg::apps::parameterization::{arap, distortion, flipped_faces, require_disk, tutte, ArapOptions};
use polyddg::{generate, read_obj, PolyMesh};

fn shared(name: &str) -> PolyMesh {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("meshes");
    read_obj(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap()
}

/// A quad mesh of a disk-like region: the cube sphere with a cap cut off.
fn cut_cube_sphere() -> PolyMesh {
    let sphere = generate::cube_sphere(16);
    let keep: Vec<Vec<usize>> = sphere
        .faces()
        .filter(|f| f.iter().map(|&v| sphere.positions()[v as usize].z).sum::<f64>() / (f.len() as f64) < 0.6)
        .map(|f| f.iter().map(|&v| v as usize).collect())
        .collect();
    compact(sphere.positions(), &keep)
}

fn compact(positions: &[Vector3<f64>], faces: &[Vec<usize>]) -> PolyMesh {
    let mut id = vec![usize::MAX; positions.len()];
    let mut kept = Vec::new();
    let faces: Vec<Vec<usize>> = faces
        .iter()
        .map(|f| {
            f.iter()
                .map(|&v| {
                    if id[v] == usize::MAX {
                        id[v] = kept.len();
                        kept.push(positions[v]);
                    }
                    id[v]
                })
                .collect()
        })
        .collect();
    PolyMesh::new(kept, &faces).unwrap()
}

fn disks() -> Vec<(&'static str, PolyMesh)> {
    vec![("tetris.obj", shared("tetris.obj")), ("mountain.obj", shared("mountain.obj")), ("cut cube sphere (quads)", cut_cube_sphere())]
}

#[test]
fn non_disks_are_refused_with_their_topology() {
    let message = require_disk(&shared("suzanne-half.obj")).unwrap_err().to_string();
    assert!(message.contains("2 boundary loop(s)"), "{message}");
    let message = tutte(&generate::cube_sphere(4)).unwrap_err().to_string();
    assert!(message.contains("0 boundary loop(s)") && message.contains("genus 0"), "{message}");
    let torus = generate::torus(1.0, 0.3, 12, 8, generate::TorusTiling::Quads);
    assert!(arap(&torus, &ArapOptions::default()).unwrap_err().to_string().contains("genus 1"));
}

#[test]
fn tutte_embeddings_are_bijective() {
    for (name, mesh) in disks() {
        let uv = tutte(&mesh).unwrap();
        assert!(flipped_faces(&mesh, &uv).is_empty(), "{name}: flipped faces {:?}", flipped_faces(&mesh, &uv));
        assert!(uv.iter().all(|u| u.norm() <= 1.0 + 1e-12), "{name}: inside the unit disk");
    }
}

#[test]
fn arap_is_bijective_decreases_its_energy_and_converges() {
    for (name, mesh) in disks() {
        let result = arap(&mesh, &ArapOptions::default()).unwrap();
        let flipped = flipped_faces(&mesh, &result.uv);
        let d = distortion(&mesh, &result.uv).unwrap();
        let mean_area = d.iter().map(|x| x.area).sum::<f64>() / d.len() as f64;
        eprintln!(
            "{name}: ARAP {} iterations, energy {:.4e} → {:.4e}, |∇E|∞ {:.1e}, flipped {}, mean area distortion {mean_area:.3}",
            result.iterations,
            result.energies[0],
            result.energies.last().unwrap(),
            result.gradient_norm,
            flipped.len()
        );
        assert!(flipped.is_empty(), "{name}: flipped faces {flipped:?}");
        assert!(
            result.energies.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-12)),
            "{name}: energy must not increase: {:?}",
            result.energies
        );
        assert!(result.gradient_norm < 1e-4, "{name}: gradient {:.2e} after {} iterations", result.gradient_norm, result.iterations);
    }
}

#[test]
fn arap_on_a_planar_disk_is_an_isometry() {
    for mesh in [generate::grid_quads(12, 9), generate::grid_hexagons(8)] {
        let result = arap(&mesh, &ArapOptions { gradient_tolerance: 1e-9, ..Default::default() }).unwrap();
        let worst =
            distortion(&mesh, &result.uv).unwrap().iter().map(|d| (d.conformal - 1.0).abs().max((d.area - 1.0).abs())).fold(0.0, f64::max);
        eprintln!("planar disk: ARAP {} iterations, worst distortion |σ − 1| {worst:.1e}", result.iterations);
        assert!(worst < 1e-6, "distortion off 1 by {worst}");
    }
}
