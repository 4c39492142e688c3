//! Smoothed-aggregation AMG as a CG preconditioner.

mod common;

use common::relative_residual;
use polyddg::solve::{pcg, solve_symmetric, Amg, AmgOptions, PcgOptions, PreconditionerKind};
use polyddg::sparse::{diagonal, mul_vec, Csr};
use polyddg::{dec, generate, read_obj, PolyMesh};

fn closed_solve(mesh: &PolyMesh) -> usize {
    let l = dec::laplacian(mesh, 1.0).unwrap();
    let areas = dec::vertex_areas(mesh);
    let mut b: Vec<f64> = mesh.positions().iter().zip(&areas).map(|(p, a)| a * (p.x * p.y + p.z * p.z - p.x)).collect();
    let mean = b.iter().sum::<f64>() / b.len() as f64;
    b.iter_mut().for_each(|v| *v -= mean);
    let amg = Amg::new(&l, &AmgOptions::default()).unwrap();
    let s = pcg(&l, &b, None, &amg, &PcgOptions { tolerance: 1e-10, constant_nullspace: true, ..Default::default() }).unwrap();
    assert!(relative_residual(&l, &s.x, &b) < 1e-9);
    s.iterations
}

#[test]
fn converges_on_closed_laplacians_of_every_tessellation() {
    let dir = common::shared_mesh_dir();
    let mut meshes = vec![
        ("cube sphere", generate::cube_sphere(30)),
        ("hex sphere", generate::hexagon_sphere(4)),
        ("icosphere", generate::icosphere(4)),
    ];
    for file in ["spot_quadrangulated.obj", "hexaSphere.obj", "wingnut.obj", "quadknot.obj"] {
        meshes.push((file, read_obj(&std::fs::read_to_string(dir.join(file)).unwrap()).unwrap()));
    }
    for (name, mesh) in &meshes {
        let iterations = closed_solve(mesh);
        eprintln!("{name}: V = {}, AMG-PCG {iterations} iterations to 1e-10", mesh.vertex_count());
        assert!(iterations < 60, "{name}: {iterations} iterations");
    }
}

#[test]
fn converges_with_dirichlet_boundaries_and_shifted_operators() {
    let dir = common::shared_mesh_dir();
    for mesh in [read_obj(&std::fs::read_to_string(dir.join("mixedFaring.obj")).unwrap()).unwrap(), generate::grid_zigzag(60, 60, 0.3)] {
        let boundary = mesh.topology().boundary_vertices(mesh.vertex_count());
        let fixed: Vec<(usize, f64)> = (0..mesh.vertex_count()).filter(|&v| boundary[v]).map(|v| (v, mesh.positions()[v].x)).collect();
        let rhs = dec::vertex_areas(&mesh);
        let s = polyddg::apps::poisson::solve_poisson(&mesh, &rhs, &fixed, 1.0, &PcgOptions::default()).unwrap();
        assert!(s.iterations < 60, "Dirichlet: {} iterations", s.iterations);
        // M + tL for small and large t.
        let l = dec::laplacian(&mesh, 1.0).unwrap();
        let m = diagonal(&dec::vertex_areas(&mesh));
        let h = mesh.mean_edge_length();
        for t in [h * h, 100.0 * h * h, 1e4 * h * h] {
            let a = &m + &(&l * t);
            let s = solve_symmetric(&a, &rhs, None, PreconditionerKind::Amg, &PcgOptions::default()).unwrap();
            assert!(s.iterations < 60 && relative_residual(&a, &s.x, &rhs) < 1e-9, "M + {t} L: {} iterations", s.iterations);
        }
    }
}

#[test]
fn iteration_counts_grow_mildly_with_size() {
    let small = closed_solve(&generate::cube_sphere(41));
    let large = closed_solve(&generate::cube_sphere(129));
    eprintln!("10k vertices: {small} iterations; 100k vertices: {large}");
    assert!(large <= small + small / 2 + 5, "10k: {small}, 100k: {large}");
    let amg = Amg::new(&dec::laplacian(&generate::cube_sphere(129), 1.0).unwrap(), &AmgOptions::default()).unwrap();
    assert!(amg.level_count() >= 3 && amg.level_sizes().last().unwrap() <= &AmgOptions::default().max_coarse);
}

/// L^∇ + 10⁻³ M (n-direction vector Laplacian, Eq. 20) and a smooth right-hand side.
fn vector_system(mesh: &PolyMesh, degree: i32) -> (Csr, Vec<f64>) {
    let connection = polyddg::vector::Connection::levi_civita(mesh).unwrap();
    let l = polyddg::vector::vector_laplacian(mesh, &connection, 1.0, degree).unwrap();
    let mass: Vec<f64> = dec::vertex_areas(mesh).iter().flat_map(|&a| [a, a]).collect();
    let b: Vec<f64> =
        mesh.positions().iter().zip(mass.chunks(2)).flat_map(|(p, m)| [m[0] * (p.x + p.y * p.z), m[1] * (p.y - p.x * p.x)]).collect();
    (&l + &(&diagonal(&mass) * 1e-3), b)
}

fn iterations(a: &Csr, b: &[f64], options: &AmgOptions) -> usize {
    let amg = Amg::new(a, options).unwrap();
    let s = pcg(a, b, None, &amg, &PcgOptions { tolerance: 1e-10, ..Default::default() }).unwrap();
    assert!(relative_residual(a, &s.x, b) < 1e-9);
    s.iterations
}

#[test]
fn block_amg_converges_on_vector_laplacians() {
    let dir = common::shared_mesh_dir();
    let mut meshes = vec![
        ("cube sphere", generate::cube_sphere(30)),
        ("icosphere", generate::icosphere(4)),
        ("quad torus", generate::torus(1.0, 0.4, 60, 30, generate::TorusTiling::Quads)),
    ];
    for file in ["spot_quadrangulated.obj", "hexaSphere.obj", "mixedFaring.obj"] {
        meshes.push((file, read_obj(&std::fs::read_to_string(dir.join(file)).unwrap()).unwrap()));
    }
    for (name, mesh) in &meshes {
        for degree in [1, 4] {
            let (a, b) = vector_system(mesh, degree);
            let block = iterations(&a, &b, &AmgOptions::vector());
            let scalar = iterations(&a, &b, &AmgOptions::default());
            eprintln!("{name} (2V = {}), n = {degree}: block AMG {block}, scalar AMG {scalar} iterations", a.rows());
            assert!(block < 40, "{name}, n = {degree}: {block} iterations");
        }
    }
    // Frames rotate arbitrarily from vertex to vertex on a sphere: scalar
    // aggregation cannot see parallel fields, the block prolongator can.
    let (a, b) = vector_system(&generate::cube_sphere(60), 1);
    let (block, scalar) = (iterations(&a, &b, &AmgOptions::vector()), iterations(&a, &b, &AmgOptions::default()));
    assert!(2 * block < scalar, "block {block}, scalar {scalar}");
}

#[test]
fn vector_laplacians_run_on_their_complex_form() {
    // L^∇ is made of 2×2 blocks αI + βJ: its complex form multiplies alike,
    // and the multigrid builds on it (one entry per block) unless asked a
    // matrix without that structure, which keeps real 2×2 blocks.
    let (a, b) = vector_system(&generate::cube_sphere(30), 4);
    let (complex, defect) = polyddg::sparse::complex_form(&a);
    assert_eq!(defect, 0.0);
    assert!(complex.rows() == a.rows() / 2 && 4 * complex.nnz() >= a.nnz());
    let mut y = vec![0.0; a.rows()];
    polyddg::sparse::spmv(&complex, polyddg::sparse::as_complex(&b), polyddg::sparse::as_complex_mut(&mut y));
    let reference = mul_vec(&a, &b);
    let scale = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(y.iter().zip(&reference).all(|(p, q)| (p - q).abs() <= 1e-14 * scale));
    // Its lower triangle alone multiplies alike (the matrix is Hermitian).
    let lower = polyddg::sparse::lower_triangle(&complex);
    polyddg::sparse::hermitian_spmv(&lower, polyddg::sparse::as_complex(&b), polyddg::sparse::as_complex_mut(&mut y));
    assert!(y.iter().zip(&reference).all(|(p, q)| (p - q).abs() <= 1e-14 * scale));
    assert!(Amg::new(&a, &AmgOptions::vector()).unwrap().is_complex());
    // Shifting only the first unknown of every vertex breaks the structure.
    let skew: Vec<f64> = (0..a.rows()).map(|i| if i % 2 == 0 { 1e-3 * a.get(i, i).unwrap() } else { 0.0 }).collect();
    let broken = &a + &diagonal(&skew);
    assert!(polyddg::sparse::complex_form(&broken).1 > 1e-6);
    assert!(!Amg::new(&broken, &AmgOptions::vector()).unwrap().is_complex());
    let (on_complex, on_real) = (iterations(&a, &b, &AmgOptions::vector()), iterations(&broken, &b, &AmgOptions::vector()));
    eprintln!("complex hierarchy {on_complex}, real 2×2 blocks {on_real} iterations");
    assert!(on_complex <= on_real + 3 && on_real < 40, "complex {on_complex}, real {on_real}");
}

/// `max_coarse` counts real unknowns on a complex hierarchy too: the quad
/// knot's vector Laplacian (1440 vertices) coarsens to 385 vertices in one
/// step, which a limit of 400 complex rows would keep as the coarsest level
/// (a dense factorization of 770 real unknowns' cost, most of the setup);
/// it coarsens once more, and converges almost as fast.
#[test]
fn a_complex_hierarchy_counts_real_unknowns_towards_its_coarsest_size() {
    let dir = common::shared_mesh_dir();
    let knot = read_obj(&std::fs::read_to_string(dir.join("quadknot.obj")).unwrap()).unwrap();
    let (a, b) = vector_system(&knot, 4);
    let options = AmgOptions::vector();
    let amg = Amg::new(&a, &options).unwrap();
    let sizes = amg.level_sizes();
    eprintln!("levels (real unknowns) {sizes:?}");
    assert!(amg.is_complex());
    assert!(*sizes.last().unwrap() <= options.max_coarse && sizes.len() >= 3, "levels {sizes:?}");
    let its = iterations(&a, &b, &options);
    let factored = iterations(&a, &b, &AmgOptions { max_coarse: 800, ..options });
    eprintln!("{its} iterations, {factored} with the 385-vertex level factored");
    assert!(its <= factored + 3, "{its} iterations against {factored}");
}

#[test]
fn block_amg_does_not_depend_on_the_vertex_frames() {
    // The same planar vector Laplacian in aligned and in randomly rotated
    // vertex frames (A' = Qᵗ A Q): block AMG must converge alike.
    let mesh = generate::grid_quads(80, 80);
    let (a, _) = vector_system(&mesh, 1);
    let n = a.rows() / 2;
    let mut q = sprs::TriMatI::<f64, u32>::new((2 * n, 2 * n));
    for v in 0..n {
        let (s, c) = ((v as f64 * 2.399).sin() * 3.0).sin_cos();
        q.add_triplet(2 * v, 2 * v, c);
        q.add_triplet(2 * v, 2 * v + 1, -s);
        q.add_triplet(2 * v + 1, 2 * v, s);
        q.add_triplet(2 * v + 1, 2 * v + 1, c);
    }
    let q: Csr = q.to_csr();
    let rotated = &q.transpose_view().to_csr() * &(&a * &q);
    let b: Vec<f64> = (0..2 * n).map(|i| (i * 37 % 101) as f64 / 101.0 - 0.5).collect();
    let aligned = iterations(&a, &b, &AmgOptions::vector());
    let turned = iterations(&rotated, &b, &AmgOptions::vector());
    eprintln!("aligned frames {aligned}, rotated frames {turned} iterations");
    assert!(turned <= aligned + 3 && aligned < 40, "aligned {aligned}, rotated {turned}");
}

#[test]
fn one_million_unknowns_in_under_sixty_iterations() {
    // 6 · 409² + 2 ≈ 1.0M vertices; the iteration count stays near the 10k one.
    let small = closed_solve(&generate::cube_sphere(41));
    let large = closed_solve(&generate::cube_sphere(409));
    eprintln!("AMG-PCG to 1e-10: {small} iterations at 10k unknowns, {large} at 1M");
    assert!(large < 60 && large <= 2 * small, "10k: {small}, 1M: {large}");
}

/// The V-cycle's z and the product B z it reports, checked against B z
/// multiplied out (B with the fixed rows and columns left out).
fn check_product(a: &Csr, options: &AmgOptions, fixed: Option<&[bool]>) -> bool {
    use polyddg::solve::Preconditioner;
    let amg = Amg::new(a, options).unwrap();
    let n = a.rows();
    let free = |i: usize| fixed.is_none_or(|f| !f[i]);
    let r: Vec<f64> = (0..n).map(|i| if free(i) { ((i * 37 % 11) as f64 - 5.0) * (1.0 + 0.1 * (i % 3) as f64) } else { 0.0 }).collect();
    let (mut z, mut product) = (vec![0.0; n], vec![f64::NAN; n]);
    let done = amg.apply_with_product(&r, &mut z, &mut product, fixed);
    // z is the preconditioner's, product or not.
    let mut reference = vec![0.0; n];
    match fixed {
        Some(mask) => amg.apply_fixed(&r, &mut reference, mask),
        None => amg.apply(&r, &mut reference),
    }
    assert_eq!(z, reference);
    assert!((0..n).all(|i| free(i) || z[i] == 0.0), "z is not zero on the fixed entries");
    if done {
        let explicit = mul_vec(a, &z);
        let scale = explicit.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            let expected = if free(i) { explicit[i] } else { 0.0 };
            assert!((product[i] - expected).abs() <= 1e-12 * scale, "row {i}: {} against {expected}", product[i]);
        }
    }
    done
}

#[test]
fn the_last_sweep_gives_the_product_of_z_with_the_matrix() {
    // Scalar, complex and real 2×2-block hierarchies, free and with fixed
    // entries (whole vertices for the vector systems).
    let grid = generate::grid_quads(60, 60);
    let scalar = &dec::laplacian(&grid, 1.0).unwrap() + &diagonal(&dec::vertex_areas(&grid));
    let every_seventh: Vec<bool> = (0..scalar.rows()).map(|i| i % 7 == 3).collect();
    assert!(check_product(&scalar, &AmgOptions::default(), None));
    assert!(check_product(&scalar, &AmgOptions::default(), Some(&every_seventh)));
    let (vector, _) = vector_system(&generate::cube_sphere(20), 4);
    let vertices: Vec<bool> = (0..vector.rows()).map(|i| (i / 2) % 5 == 1).collect();
    assert!(Amg::new(&vector, &AmgOptions::vector()).unwrap().is_complex());
    assert!(check_product(&vector, &AmgOptions::vector(), None));
    assert!(check_product(&vector, &AmgOptions::vector(), Some(&vertices)));
    // One unknown of a vertex fixed alone: smoothed as free, so no product.
    let halves: Vec<bool> = (0..vector.rows()).map(|i| i == 10).collect();
    assert!(!check_product(&vector, &AmgOptions::vector(), Some(&halves)));
    let skew: Vec<f64> = (0..vector.rows()).map(|i| if i % 2 == 0 { 1e-3 * vector.get(i, i).unwrap() } else { 0.0 }).collect();
    let real_blocks = &vector + &diagonal(&skew);
    assert!(!Amg::new(&real_blocks, &AmgOptions::vector()).unwrap().is_complex());
    assert!(check_product(&real_blocks, &AmgOptions::vector(), Some(&vertices)));
    // A matrix small enough to be its own coarsest level has no sweep.
    let small = &dec::laplacian(&generate::grid_quads(8, 8), 1.0).unwrap() + &diagonal(&[1.0; 81]);
    assert!(!check_product(&small, &AmgOptions::default(), Some(&every_seventh[..81])));
}

/// ⟨M⁻¹x, y⟩ − ⟨x, M⁻¹y⟩ relative to their size: CG needs a symmetric V-cycle.
fn asymmetry(a: &Csr, options: &AmgOptions, fixed: Option<&[bool]>) -> f64 {
    use polyddg::solve::Preconditioner;
    let amg = Amg::new(a, options).unwrap();
    let n = a.rows();
    let free = |i: usize| fixed.is_none_or(|f| !f[i]);
    let x: Vec<f64> = (0..n).map(|i| if free(i) { ((i * 37 % 11) as f64 - 5.0).sin() } else { 0.0 }).collect();
    let y: Vec<f64> = (0..n).map(|i| if free(i) { ((i * 53 % 13) as f64 - 6.0).cos() } else { 0.0 }).collect();
    let apply = |v: &[f64]| {
        let mut z = vec![0.0; n];
        match fixed {
            Some(mask) => amg.apply_fixed(v, &mut z, mask),
            None => amg.apply(v, &mut z),
        }
        z
    };
    let dot = |p: &[f64], q: &[f64]| p.iter().zip(q).map(|(a, b)| a * b).sum::<f64>();
    let (mx, my) = (apply(&x), apply(&y));
    (dot(&mx, &y) - dot(&x, &my)).abs() / (dot(&mx, &mx).sqrt() * dot(&y, &y).sqrt())
}

#[test]
fn elongated_faces_are_smoothed_by_blocks_and_converge_as_fast_as_isotropic_ones() {
    // Wingnut's thin faces (aspect ratios up to ~10) leave point smoothing
    // slow modes; block solves on their strongly coupled aggregates remove
    // them. A cube sphere has no such aggregate, so nothing changes there.
    let dir = common::shared_mesh_dir();
    let wingnut = read_obj(&std::fs::read_to_string(dir.join("wingnut.obj")).unwrap()).unwrap();
    let (vector, b) = vector_system(&wingnut, 4);
    let amg = Amg::new(&vector, &AmgOptions::vector()).unwrap();
    assert!(amg.is_complex());
    let blocked = amg.block_smoothed_rows();
    // Measured 794 of 3047 vertices.
    assert!((400..=1200).contains(&blocked), "{blocked} block-smoothed vertices");
    let its = iterations(&vector, &b, &AmgOptions::vector());
    // With the block sweeps turned off, the same hierarchy smooths by points alone.
    let mut point_only = Amg::new(&vector, &AmgOptions::vector()).unwrap();
    point_only.set_block_smoothing(false);
    let point_its = pcg(&vector, &b, None, &point_only, &PcgOptions { tolerance: 1e-10, ..Default::default() }).unwrap().iterations;
    eprintln!("wingnut: {blocked} block-smoothed vertices, {its} iterations ({point_its} with point smoothing alone)");
    // Measured 21 and 35.
    assert!(its <= 26, "{its} iterations");
    assert!(point_its >= 30, "{point_its} iterations with point smoothing");
    let scalar =
        &dec::laplacian(&wingnut, 1.0).unwrap() + &diagonal(&dec::vertex_areas(&wingnut).iter().map(|m| 1e-3 * m).collect::<Vec<_>>());
    assert!(Amg::new(&scalar, &AmgOptions::default()).unwrap().block_smoothed_rows() > 0);
    let (sphere, _) = vector_system(&generate::cube_sphere(30), 4);
    assert_eq!(Amg::new(&sphere, &AmgOptions::vector()).unwrap().block_smoothed_rows(), 0);
    // The block sweeps keep the V-cycle symmetric, with and without fixed
    // vertices, and the last sweep's product exact.
    let vertices: Vec<bool> = (0..vector.rows()).map(|i| (i / 2) % 5 == 1).collect();
    let every_seventh: Vec<bool> = (0..scalar.rows()).map(|i| i % 7 == 3).collect();
    for (a, options, fixed) in [
        (&vector, AmgOptions::vector(), None),
        (&vector, AmgOptions::vector(), Some(&vertices[..])),
        (&scalar, AmgOptions::default(), None),
        (&scalar, AmgOptions::default(), Some(&every_seventh[..])),
    ] {
        let defect = asymmetry(a, &options, fixed);
        eprintln!("asymmetry {defect:.1e}");
        // Measured 4e-18 to 3e-14.
        assert!(defect < 5e-14, "asymmetry {defect:.1e}");
        assert!(check_product(a, &options, fixed));
    }
}

/// The vector threshold θ = 0.25 leaves most of a triangle mesh's edges
/// weak (cotangent weights vary widely): aggregated at θ, the mountain's
/// finest level makes aggregates of 2.8 nodes and a second level with more
/// entries than the first (201k against 178k), which every V-cycle then
/// pays for. A level below three nodes per aggregate is aggregated again
/// at θ/4.
#[test]
fn a_triangle_mesh_vector_hierarchy_coarsens_to_fewer_entries() {
    let dir = common::shared_mesh_dir();
    let mountain = read_obj(&std::fs::read_to_string(dir.join("mountain.obj")).unwrap()).unwrap();
    let (a, b) = vector_system(&mountain, 4);
    let amg = Amg::new(&a, &AmgOptions::vector()).unwrap();
    let (sizes, entries) = (amg.level_sizes(), amg.level_entries());
    let its = iterations(&a, &b, &AmgOptions::vector());
    eprintln!("levels (real unknowns) {sizes:?}, entries {entries:?}, {its} iterations");
    assert!(2 * entries[1] < entries[0], "entries {entries:?}");
    assert!(4 * sizes[1] < sizes[0], "sizes {sizes:?}");
    assert!(its < 40, "{its} iterations");
}
