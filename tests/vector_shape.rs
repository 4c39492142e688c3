//! §5–§6 operators: connection, covariant derivative, vector Laplacian, shape
//! operator and adjoint operators.

mod common;

use nalgebra::{DMatrix, Matrix2, Matrix3, Vector3};
use polyddg::generate::{self, TorusTiling};
use polyddg::shape::{adjoint_gradient, face_curvatures, shape_operator_asymmetry, vertex_curvatures};
use polyddg::vector::{self, covariant_derivative, face_tensor_to_world, minimal_rotation, rotation_angle, vector_laplacian, Connection};
use polyddg::{dec, sparse, PolyMesh};
use std::f64::consts::PI;

#[test]
fn minimal_rotation_takes_from_to_to_and_handles_opposites() {
    let mut rng = common::Rng::new(3);
    for k in 0..200 {
        let a = rng.vector(1.0).normalize();
        let b = if k % 10 == 0 {
            -a
        } else if k % 10 == 1 {
            (-a + rng.vector(1e-9)).normalize()
        } else {
            rng.vector(1.0).normalize()
        };
        let q = minimal_rotation(&a, &b);
        assert!((q * a - b).norm() < 1e-7, "{k}");
        assert!((q.transpose() * q - Matrix3::identity()).norm() < 1e-9);
        assert!((q.determinant() - 1.0).abs() < 1e-9);
        // Minimal: the axis a × b is fixed.
        let axis = a.cross(&b);
        if axis.norm() > 1e-6 {
            assert!((q * axis - axis).norm() < 1e-9);
        }
    }
}

#[test]
fn connection_rotations_are_rotations_and_flat_meshes_have_trivial_holonomy() {
    let sphere = generate::hexagon_sphere(2);
    let c = Connection::levi_civita(&sphere).unwrap();
    for r in &c.rotations {
        assert!((r.transpose() * r - Matrix2::identity()).norm() < 1e-12);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
    }
    // Flat mesh: transporting vertex → face → vertex around any interior vertex's faces changes nothing.
    let flat = generate::grid_zigzag(5, 5, 0.3);
    let c = Connection::levi_civita(&flat).unwrap();
    for r in &c.rotations {
        // All frames live in the same plane; R only expresses the frame change, and all frames are equal here.
        assert!(rotation_angle(r).abs() < 1e-12);
    }
    let boundary = flat.topology().boundary_vertices(flat.vertex_count());
    for v in (0..flat.vertex_count()).filter(|&v| !boundary[v]) {
        assert!(holonomy(&flat, &c, v).abs() < 1e-12, "vertex {v}: a vector carried around its one-ring must come back unchanged");
    }
}

/// Angle defect around v from the connection: Σ over the faces of v of the
/// rotation from T_v to T_v through each face and its successor.
fn holonomy(mesh: &PolyMesh, c: &Connection, v: usize) -> f64 {
    // Transport a vector to each face, then across the shared edge to the next face via the vertex:
    // equivalently, sum angle differences of R_f^v for consecutive faces measured in a common face frame.
    let topo = mesh.topology();
    let offsets = mesh.face_offsets();
    let corners = topo.vertex_corners(v);
    let mut total = 0.0;
    let mut c0 = corners[0] as usize;
    for _ in 0..corners.len() {
        let f = topo.corner_face(c0);
        let (s, e) = (offsets[f] as usize, offsets[f + 1] as usize);
        let previous = if c0 == s { e - 1 } else { c0 - 1 };
        let edge = topo.corner_edge(previous);
        let other = *topo.edge_corners(edge).iter().find(|&&o| topo.corner_face(o as usize) != f).unwrap() as usize;
        let g = topo.corner_face(other);
        let c1 = (offsets[g] as usize..offsets[g + 1] as usize).find(|&k| mesh.face_vertices()[k] as usize == v).unwrap();
        // Face-to-face transport across the edge (minimal rotation n_f → n_g), in the frames T_f, T_g.
        let q = minimal_rotation(&c.faces[f].normal, &c.faces[g].normal);
        let r_fg = c.face_frames[g].transpose() * q * c.face_frames[f];
        // Loop v → f → g → v: R_g^vᵀ · R_fg · R_f^v.
        let loop_rotation = c.rotations[c1].transpose() * r_fg * c.rotations[c0];
        total += rotation_angle(&loop_rotation);
        c0 = c1;
    }
    total
}

#[test]
fn holonomy_around_a_vertex_of_the_sphere_approximates_the_enclosed_curvature() {
    let sphere = generate::cube_sphere(12);
    let c = Connection::levi_civita(&sphere).unwrap();
    let areas = dec::vertex_areas(&sphere);
    let holonomies: Vec<f64> = (0..sphere.vertex_count()).map(|v| holonomy(&sphere, &c, v)).collect();
    let total: f64 = holonomies.iter().sum();
    // Gauss–Bonnet: the holonomies add up to 4π exactly; each approximates K·a_v = a_v.
    assert!((total - 4.0 * PI).abs() < 1e-9, "total holonomy {total}");
    let mut relative: Vec<f64> = holonomies.iter().zip(&areas).map(|(h, a)| (h - a).abs() / a).collect();
    relative.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let (median, worst) = (relative[relative.len() / 2], relative[relative.len() - 1]);
    eprintln!("holonomy vs a_v: median relative error {median:.4}, worst {worst:.4}");
    // Barycentric a_v is not the area a vertex's holonomy encloses at the 8 irregular
    // corners (cf. mean curvature), so the bound on the worst vertex is loose.
    assert!(median < 0.05, "median relative holonomy error {median}");
    assert!(worst < 0.5, "worst relative holonomy error {worst}");
}

#[test]
fn covariant_derivative_is_linear_precise_on_planar_meshes() {
    for mesh in [generate::grid_zigzag(6, 5, 0.3), generate::grid_hexagons(6)] {
        let c = Connection::levi_civita(&mesh).unwrap();
        let a = Matrix3::new(0.3, -1.2, 0.0, 0.8, 0.5, 0.0, 0.0, 0.0, 0.0);
        let field: Vec<Vector3<f64>> = mesh.positions().iter().map(|p| a * p + Vector3::new(0.2, -0.1, 0.0)).collect();
        let u = c.to_vertex_coordinates(&field);
        let grad = covariant_derivative(&mesh, &c, &u).unwrap();
        for (f, m) in grad.iter().enumerate() {
            // World tensor: row = derivative direction, column = component: ∂_i u_j = A_ji.
            let world = face_tensor_to_world(&c, f, m);
            assert!((world - a.transpose()).norm() < 1e-12, "face {f}");
            // The quantities read from it (§5.2): div u = tr A = 0.8, curl u =
            // ∂₁u₂ − ∂₂u₁ = A₂₁ − A₁₂ = 2.0, the Killing part ½(A + Aᵗ), and the
            // derivative along s, A s.
            assert!((vector::divergence(m) - 0.8).abs() < 1e-12, "face {f}: divergence {}", vector::divergence(m));
            assert!((vector::curl(m) - 2.0).abs() < 1e-12, "face {f}: curl {}", vector::curl(m));
            let killing = face_tensor_to_world(&c, f, &vector::killing(m));
            assert!((killing - (a + a.transpose()) * 0.5).norm() < 1e-12, "face {f}: Killing part");
            let frame = c.face_frames[f];
            let along = Vector3::new(0.6, -1.7, 0.0);
            let derivative = frame * vector::directional_derivative(m, &(frame.transpose() * along));
            assert!((derivative - a * along).norm() < 1e-12, "face {f}: derivative along s off by {:.1e}", (derivative - a * along).norm());
        }
    }
}

#[test]
fn fig3_covariant_derivative_converges_on_spheres() {
    // Measured slopes 1.80, 1.89, 1.03.
    use polyddg::experiments::standard;
    let series = polyddg::experiments::fig3_covariant_derivative(&standard::COVARIANT_QUADS, &standard::COVARIANT_LEVELS).unwrap();
    assert_eq!(series.len(), standard::COVARIANT_RATES.len());
    for (s, bound) in series.iter().zip(standard::COVARIANT_RATES) {
        let slope = s.slope();
        eprintln!("{}: covariant derivative errors {:?}, slope {slope:.3}", s.family, s.error);
        assert!(slope >= bound, "{}: slope {slope}", s.family);
    }
}

#[test]
fn vector_laplacian_is_symmetric_psd_and_parallel_fields_cost_nothing() {
    let flat = generate::grid_zigzag(5, 4, 0.3);
    let c = Connection::levi_civita(&flat).unwrap();
    for degree in [1, 2, 4] {
        let l = vector_laplacian(&flat, &c, 1.0, degree).unwrap();
        assert!(sparse::asymmetry(&l) < 1e-14);
        let parallel: Vec<f64> = (0..flat.vertex_count()).flat_map(|_| [0.6, -0.8]).collect();
        let lu = sparse::mul_vec(&l, &parallel);
        assert!(lu.iter().all(|v| v.abs() < 1e-12), "degree {degree}");
    }
    let sphere = generate::hexagon_sphere(1);
    let c = Connection::levi_civita(&sphere).unwrap();
    let l = vector_laplacian(&sphere, &c, 1.0, 1).unwrap();
    let mut dense = DMatrix::zeros(l.rows(), l.cols());
    for (v, (i, j)) in l.iter() {
        dense[(i as usize, j as usize)] = *v;
    }
    let min = dense.symmetric_eigenvalues().iter().fold(f64::MAX, |a, &b| a.min(b));
    assert!(min > 0.0, "no parallel vector field exists on a sphere: min eigenvalue {min}");
}

#[test]
fn vector_laplacian_of_degree_n_uses_nth_powers() {
    // Flat mesh: all connection angles vanish, so every degree gives the same matrix.
    let flat = generate::grid_hexagons(5);
    let c = Connection::levi_civita(&flat).unwrap();
    let (l1, l4) = (vector_laplacian(&flat, &c, 1.0, 1).unwrap(), vector_laplacian(&flat, &c, 1.0, 4).unwrap());
    assert!((&l1 - &l4).data().iter().all(|v| v.abs() < 1e-14));
    // Curved: the degree changes the energy of the same field.
    let mesh = generate::torus(1.0, 0.4, 10, 6, TorusTiling::Hexagons);
    let c = Connection::levi_civita(&mesh).unwrap();
    let u: Vec<f64> = (0..mesh.vertex_count()).flat_map(|v| [(v as f64 * 0.37).cos(), (v as f64 * 0.37).sin()]).collect();
    let energy = |l: &polyddg::Csr| u.iter().zip(sparse::mul_vec(l, &u)).map(|(a, b)| a * b).sum::<f64>();
    let (e1, e4) = (energy(&vector_laplacian(&mesh, &c, 1.0, 1).unwrap()), energy(&vector_laplacian(&mesh, &c, 1.0, 4).unwrap()));
    assert!(e1 > 0.0 && e4 > 0.0 && (e1 - e4).abs() > 1e-6 * e1);
    let r4 = vector::rotation_power(&vector::rotation2(0.3), 4);
    assert!((rotation_angle(&r4) - 1.2).abs() < 1e-12);
    // Every degree and sign, against the rotation by n times the angle, in the exact form [[c, −s], [s, c]].
    for k in 0..200 {
        let theta = std::f64::consts::PI * (k as f64 / 100.0 - 1.0);
        for n in -12..=12 {
            let power = vector::rotation_power(&vector::rotation2(theta), n);
            let expected = vector::rotation2(n as f64 * theta);
            assert!((power - expected).amax() < 1e-14, "θ = {theta}, n = {n}: {power} against {expected}");
            assert!(power[(0, 0)] == power[(1, 1)] && power[(0, 1)] == -power[(1, 0)]);
        }
    }
}

#[test]
fn fig8_shape_operator_converges_on_tori() {
    use polyddg::experiments::standard;
    let refinements = standard::SHAPE_REFINEMENTS;
    for (tiling, required) in standard::SHAPE_RATES {
        let (mean, gaussian) = polyddg::experiments::fig8_shape_operator(tiling, &refinements).unwrap();
        // The skew part of the unsymmetrized shape operator vanishes under refinement.
        let skew: Vec<f64> = refinements
            .iter()
            .map(|&k| {
                let m = generate::torus(1.0, 0.4, 12 * k, 6 * k, tiling);
                let c = Connection::levi_civita(&m).unwrap();
                let asym = shape_operator_asymmetry(&m, &c);
                let area: f64 = c.faces.iter().map(|f| f.area).sum();
                (asym.iter().zip(&c.faces).map(|(s, f)| f.area * s * s).sum::<f64>() / area).sqrt()
            })
            .collect();
        let (sm, sg) = (mean.slope(), gaussian.slope());
        eprintln!("{tiling:?}: mean {:?} slope {sm:.2}; gaussian {:?} slope {sg:.2}; skew {skew:?}", mean.error, gaussian.error);
        assert!(sm >= required && sg >= required, "{tiling:?}: slopes {sm:.2}, {sg:.2} < {required}");
        assert!(skew.last().unwrap() < &(skew[0] * 0.5 + 1e-12), "{tiling:?}: skew part does not decrease");
    }
}

#[test]
fn unit_sphere_face_and_vertex_curvatures_are_one() {
    // Cube sphere with 6144 quads: area-weighted mean errors of the face H and K
    // below 1 % (measured 0.37 % and 0.71 %); the faces at the 8 valence-3
    // corners stay off by up to 9 %, like every estimate that uses vertex normals there.
    let mesh = generate::cube_sphere(32);
    let c = Connection::levi_civita(&mesh).unwrap();
    let total: f64 = c.faces.iter().map(|f| f.area).sum();
    let k = face_curvatures(&mesh, &c);
    let mean_h = k.iter().zip(&c.faces).map(|(k, f)| f.area * (k.mean - 1.0).abs()).sum::<f64>() / total;
    let mean_k = k.iter().zip(&c.faces).map(|(k, f)| f.area * (k.gaussian - 1.0).abs()).sum::<f64>() / total;
    assert!(mean_h < 0.01 && mean_k < 0.01, "face curvature errors H {mean_h}, K {mean_k}");
    // Adjoint (vertex) shape operator: within 1 % everywhere.
    let vertex = vertex_curvatures(&mesh, &c).unwrap();
    let worst = vertex.iter().map(|k| (k.mean - 1.0).abs().max((k.gaussian - 1.0).abs() / 2.0)).fold(0.0, f64::max);
    assert!(worst < 0.01, "adjoint curvature off by {worst}");
}

#[test]
fn adjoint_gradient_approximates_the_gradient() {
    let mesh = generate::grid_quads(10, 10);
    let c = Connection::levi_civita(&mesh).unwrap();
    let phi: Vec<f64> = c.faces.iter().map(|f| 2.0 * f.center.x - f.center.y).collect();
    let g = adjoint_gradient(&mesh, &c, &phi).unwrap();
    let boundary = mesh.topology().boundary_vertices(mesh.vertex_count());
    for (v, gv) in g.iter().enumerate().filter(|(v, _)| !boundary[*v]) {
        assert!((gv - Vector3::new(2.0, -1.0, 0.0)).norm() < 1e-12, "vertex {v}: {gv:?}");
    }
}

#[test]
fn adjoint_gradient_on_a_sphere_is_tangent_and_converges() {
    // φ = z at the face centres: the surface gradient is e_z − (e_z·n) n.
    // Transported back by (Q_f^v)ᵗ, every vertex's value lies in its tangent
    // plane exactly; without the transport it would not.
    let mut errors = Vec::new();
    for n in [6, 12, 24] {
        let mesh = generate::cube_sphere(n);
        let c = Connection::levi_civita(&mesh).unwrap();
        let phi: Vec<f64> = c.faces.iter().map(|f| f.center.z).collect();
        let g = adjoint_gradient(&mesh, &c, &phi).unwrap();
        let mut error = 0.0;
        for (v, gv) in g.iter().enumerate() {
            let normal = c.vertex_normals[v];
            assert!(gv.dot(&normal).abs() < 1e-12 * gv.norm().max(1.0), "vertex {v}: normal part {}", gv.dot(&normal));
            let p = mesh.positions()[v].normalize();
            error += (gv - (Vector3::z() - p * p.z)).norm() / mesh.vertex_count() as f64;
        }
        errors.push(error);
    }
    eprintln!("adjoint gradient of z on cube spheres: mean errors {errors:?}");
    // Measured ratios 0.30 and 0.27 (second order).
    assert!(errors.windows(2).all(|w| w[1] < 0.4 * w[0]), "{errors:?}");
}

#[test]
fn vector_energies_dirichlet_matches_the_vector_laplacian_and_killing_vanishes_on_rotations() {
    use polyddg::vector::{vector_energy, VectorEnergy};
    let mesh = generate::grid_zigzag(6, 5, 0.3);
    let c = Connection::levi_civita(&mesh).unwrap();
    let dirichlet = vector_energy(&mesh, &c, 1.0, VectorEnergy::Dirichlet).unwrap();
    let laplacian = vector_laplacian(&mesh, &c, 1.0, 1).unwrap();
    let diff = &dirichlet - &laplacian;
    assert!(diff.data().iter().all(|v| v.abs() < 1e-12), "Dirichlet energy ≠ vector Laplacian");
    // A rigid rotation field (−y, x) is Killing (zero Killing energy from the first term) and
    // divergence-free with curl 2; a gradient field (x, −y) is curl- and divergence-free.
    let energy = |m: &polyddg::Csr, field: &dyn Fn(&Vector3<f64>) -> Vector3<f64>| {
        let world: Vec<Vector3<f64>> = mesh.positions().iter().map(field).collect();
        let u: Vec<f64> = c.to_vertex_coordinates(&world).iter().flat_map(|u| [u.x, u.y]).collect();
        u.iter().zip(sparse::mul_vec(m, &u)).map(|(a, b)| a * b).sum::<f64>()
    };
    let killing = vector_energy(&mesh, &c, 0.0, VectorEnergy::Killing).unwrap();
    let hodge = vector_energy(&mesh, &c, 0.0, VectorEnergy::HodgeLaplace).unwrap();
    let rotation = |p: &Vector3<f64>| Vector3::new(-p.y, p.x, 0.0);
    let gradient = |p: &Vector3<f64>| Vector3::new(p.x, -p.y, 0.0);
    let area: f64 = c.faces.iter().map(|f| f.area).sum();
    assert!(energy(&killing, &rotation).abs() < 1e-12);
    assert!((energy(&hodge, &rotation) - 4.0 * area).abs() < 1e-10, "curl of a unit rotation is 2");
    assert!(energy(&hodge, &gradient).abs() < 1e-12);
    assert!((energy(&killing, &gradient) - 2.0 * area).abs() < 1e-10);
}

#[test]
fn a_connection_built_on_given_frames_is_the_levi_civita_one() {
    let mesh = generate::torus(1.0, 0.4, 20, 10, TorusTiling::ShearedQuads);
    let reference = Connection::levi_civita(&mesh).unwrap();
    let frames = vector::TangentFrames::new(&mesh).unwrap();
    let connection = Connection::from_frames(&mesh, frames.clone()).unwrap();
    assert_eq!(connection.rotations, reference.rotations);
    // R_f^v = T_fᵗ Q T_v (Eq. 16), with Q the rotation about n_v × n_f taking
    // n_v to n_f written out here (Rodrigues), corner by corner in face order.
    let mut corner = 0;
    for (f, face) in mesh.faces().enumerate() {
        let nf = frames.faces[f].normal;
        for &v in face {
            let nv = frames.vertex_normals[v as usize];
            let axis = nv.cross(&nf);
            let (sin, cos) = (axis.norm(), nv.dot(&nf));
            let k = if sin > 0.0 { axis / sin } else { Vector3::zeros() };
            let kx = Matrix3::new(0.0, -k.z, k.y, k.z, 0.0, -k.x, -k.y, k.x, 0.0);
            let q = Matrix3::identity() + kx * sin + kx * kx * (1.0 - cos);
            let expected = frames.face_frames[f].transpose() * q * frames.vertex_frames[v as usize];
            assert!((connection.rotations[corner] - expected).norm() < 1e-12, "face {f}, vertex {v}");
            corner += 1;
        }
    }
    assert_eq!(corner, connection.rotations.len());
    // Q_f^v takes n_v to n_f, corner by corner.
    for (f, face) in mesh.faces().enumerate() {
        for &v in face {
            let q = connection.vertex_to_face(v as usize, f);
            assert!((q * connection.vertex_normals[v as usize] - connection.faces[f].normal).norm() < 1e-12);
            assert!((q.transpose() * q - Matrix3::identity()).norm() < 1e-12 && q.determinant() > 0.0);
        }
    }
    // Frames of another mesh are refused.
    let other = generate::torus(1.0, 0.4, 20, 12, TorusTiling::ShearedQuads);
    let error = Connection::from_frames(&other, frames).unwrap_err().to_string();
    assert!(error.contains("frames for"), "{error}");
}

#[test]
fn principal_directions_follow_the_meridians_and_parallels_of_a_torus() {
    // Mean and Gaussian curvature do not see the principal directions; here
    // d₁ must be the meridian and d₂ the parallel, face by face (Eq. 23) and
    // vertex by vertex (Eq. 26), on tilings whose frames are not aligned
    // with them. κ₁ = 2.5 > 0.72 ≥ κ₂ everywhere, so the directions are
    // defined at every point. Bounds: about twice the measured worst |sin|
    // of the angle to the smooth direction and error of the value (triangles
    // 2.4e-2 and 6.2e-2, sheared quads 2.0e-3 and 7.7e-3, hexagons 2.1e-2
    // and 4.9e-2).
    for (tiling, angle_bound, value_bound) in
        [(TorusTiling::Triangles, 5e-2, 0.12), (TorusTiling::ShearedQuads, 4e-3, 1.5e-2), (TorusTiling::Hexagons, 4e-2, 0.1)]
    {
        let mesh = generate::torus(1.0, 0.4, 96, 48, tiling);
        let c = Connection::levi_civita(&mesh).unwrap();
        let faces = face_curvatures(&mesh, &c);
        let vertices = vertex_curvatures(&mesh, &c).unwrap();
        // Eq. 26 symmetrizes: the adjoint shape operator is symmetric to rounding.
        let skew = polyddg::shape::adjoint_shape_operator(&mesh, &c)
            .unwrap()
            .iter()
            .map(|s| (s[(0, 1)] - s[(1, 0)]).abs() / s.norm())
            .fold(0.0, f64::max);
        assert!(skew < 1e-13, "{tiling:?}: the adjoint shape operator's skew part is {skew:.1e} of its size");
        let points = c.faces.iter().map(|f| f.center).zip(&faces).chain(mesh.positions().iter().copied().zip(&vertices));
        let (mut worst_angle, mut worst_value) = (0.0f64, 0.0f64);
        for (p, k) in points {
            let torus = common::nearest_torus_point(1.0, 0.4, &p);
            let (directions, principal) = ([torus.meridian, torus.parallel], [torus.meridian_curvature, torus.parallel_curvature]);
            for i in 0..2 {
                assert!((k.directions[i].norm() - 1.0).abs() < 1e-12, "{tiling:?}: d{} is not a unit vector", i + 1);
                worst_angle = worst_angle.max(k.directions[i].cross(&directions[i]).norm());
                worst_value = worst_value.max((k.principal[i] - principal[i]).abs());
            }
        }
        eprintln!("{tiling:?}: principal directions within |sin| {worst_angle:.2e} of the smooth torus', values within {worst_value:.2e}");
        assert!(
            worst_angle < angle_bound && worst_value < value_bound,
            "{tiling:?}: directions off by |sin| {worst_angle}, values by {worst_value}"
        );
    }
}

#[test]
fn adjoint_covariant_derivative_of_a_rotation_field_on_a_sphere_is_its_angular_velocity() {
    // u = ω × x on the unit sphere is a Killing field: its covariant
    // derivative is skew, ∇_a u_b = (ω·n) ε_ba, with no symmetric part. Eq. 25
    // transports each face's vector back to the vertex frame by (R_f^v)ᵗ; the
    // frames of neighbouring faces and vertices differ by arbitrary
    // rotations, so a wrong transport shows as O(1) errors.
    use polyddg::shape::adjoint_covariant_derivative;
    let omega = Vector3::new(0.3, -0.5, 0.8);
    let mut errors = Vec::new();
    for n in [6, 12, 24] {
        let mesh = generate::cube_sphere(n);
        let c = Connection::levi_civita(&mesh).unwrap();
        let u: Vec<_> = (0..mesh.face_count()).map(|f| c.face_frames[f].transpose() * omega.cross(&c.faces[f].center)).collect();
        let derivative = adjoint_covariant_derivative(&mesh, &c, &u).unwrap();
        let mut error = 0.0;
        for (v, d) in derivative.iter().enumerate() {
            let rate = omega.dot(&c.vertex_normals[v]);
            error += (d - Matrix2::new(0.0, rate, -rate, 0.0)).norm() / mesh.vertex_count() as f64;
        }
        errors.push(error / omega.norm());
    }
    eprintln!("adjoint covariant derivative of ω × x on cube spheres: mean errors relative to |ω| {errors:?}");
    // Measured 2.8e-2, 8.4e-3, 2.2e-3: second order (ratios 0.30, 0.27).
    assert!(errors[2] < 4.5e-3, "mean error {:.2e} at n = 24", errors[2]);
    assert!(errors.windows(2).all(|w| w[1] < 0.4 * w[0]), "errors {errors:?} do not fall at second order");
}
