//! The heat method's accuracy against exact polyhedral geodesics, and the
//! heat time that keeps the heat non-negative.
//!
//! The fixtures in tests/data/exact_geodesics hold libigl's exact geodesic
//! distance from vertex 0 on the fan triangulation of each shared mesh, and
//! libigl's own heat-method error on that triangulation
//! (benches/peers/write_exact_geodesics.py).

use polyddg::apps::geodesic::{geodesic_distance, mean_edge_length, GeodesicOptions, GeodesicSolver, NEGATIVE_HEAT_AREA};
use polyddg::solve::SparseCholesky;
use polyddg::{dec, PolyMesh};

fn mesh(name: &str) -> PolyMesh {
    let path = format!("{}/meshes/{name}.obj", env!("CARGO_MANIFEST_DIR"));
    polyddg::read_obj(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// (exact distances from vertex 0, libigl's heat-method error).
fn fixture(name: &str) -> (Vec<f64>, f64) {
    let path = format!("{}/tests/data/exact_geodesics/{name}.txt", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap();
    let libigl = text.lines().find_map(|l| l.split("max exact = ").nth(1)).unwrap().trim().parse().unwrap();
    let exact = text.lines().filter(|l| !l.starts_with('#')).map(|l| l.parse().unwrap()).collect();
    (exact, libigl)
}

/// Mean |d − d_exact| / max d_exact.
fn error(d: &[f64], exact: &[f64]) -> f64 {
    let largest = exact.iter().fold(0.0f64, |m, &x| m.max(x));
    d.iter().zip(exact).map(|(a, b)| (a - b).abs()).sum::<f64>() / d.len() as f64 / largest
}

#[test]
fn heat_geodesics_are_at_least_as_accurate_as_libigls_heat_method() {
    // Measured: Spot 0.0092, knot 0.0415, wingnut 0.0164, Blub 0.0060, the
    // mountain 0.0024 (libigl's heat method: 0.0107, 0.0442, 0.0265, 0.0222, 0.0089).
    for (name, measured) in
        [("spot_quadrangulated", 0.0092), ("quadknot", 0.0415), ("wingnut", 0.0164), ("blub_quadrangulated", 0.0060), ("mountain", 0.0024)]
    {
        let mesh = mesh(name);
        let (exact, libigl) = fixture(name);
        assert_eq!(exact.len(), mesh.vertex_count(), "{name}: fixture");
        let ours = error(&geodesic_distance(&mesh, &[0], &GeodesicOptions::default()).unwrap(), &exact);
        eprintln!("{name}: mean error {ours:.4}, libigl's heat method {libigl:.4}");
        assert!(ours <= libigl && ours <= 1.5 * measured, "{name}: mean error {ours}, libigl {libigl}");
    }
}

/// The share of the area (vertex areas) where (M + t L)⁻¹ δ_0 is negative,
/// at t = factor · h̄² (h̄ the mean edge length, computed here) and λ = 1/3.
fn negative_heat_area(mesh: &PolyMesh, factor: f64) -> f64 {
    let x = mesh.positions();
    let edges: Vec<f64> =
        mesh.faces().flat_map(|f| (0..f.len()).map(move |i| (x[f[i] as usize] - x[f[(i + 1) % f.len()] as usize]).norm())).collect();
    let h = edges.iter().sum::<f64>() / edges.len() as f64;
    assert!((h - mean_edge_length(mesh)).abs() < 1e-12 * h);
    let laplacian = dec::laplacian(mesh, 1.0 / 3.0).unwrap();
    let areas = dec::vertex_areas(mesh);
    let heat = &polyddg::sparse::diagonal(&areas) + &(&laplacian * (factor * h * h));
    let mut delta = vec![0.0; mesh.vertex_count()];
    delta[0] = 1.0;
    let u = SparseCholesky::new(&heat).unwrap().solve(&delta).unwrap();
    u.iter().zip(&areas).filter(|&(&v, _)| v < 0.0).map(|(_, a)| a).sum::<f64>() / areas.iter().sum::<f64>()
}

#[test]
fn the_heat_time_is_the_shortest_doubling_whose_heat_is_negative_on_little_area() {
    // Measured time factors from vertex 0: Spot, the knot 0.5; wingnut,
    // Blub, the mountain 2. Negative heat there: none, none; 0.20% of the
    // area on wingnut, none on Blub, 0.30% on the mountain; at half the time
    // 4.0%, 1.4%, 2.7%.
    for (name, lengthenings, negative) in [
        ("spot_quadrangulated", 0, false),
        ("quadknot", 0, false),
        ("wingnut", 2, true),
        ("blub_quadrangulated", 2, false),
        ("mountain", 2, true),
    ] {
        let mesh = mesh(name);
        let mut solver = GeodesicSolver::new(&mesh, &GeodesicOptions::default()).unwrap();
        solver.distance(&mesh, &[0]).unwrap();
        let factor = solver.time_factors()[0].unwrap();
        let share = negative_heat_area(&mesh, factor);
        eprintln!("{name}: time factor {factor:.3}, negative heat on {:.2}% of the area", 100.0 * share);
        assert!((factor - 0.5 * 2f64.powi(lengthenings)).abs() < 1e-12, "{name}: time factor {factor}");
        assert!(share <= NEGATIVE_HEAT_AREA, "{name}: negative heat on {share} of the area at the chosen time");
        // Some heat is negative where the bound, not non-negativity, ended the doubling.
        assert_eq!(share > 0.0, negative, "{name}: negative heat on {share} of the area");
        if lengthenings > 0 {
            let shorter = negative_heat_area(&mesh, factor / 2.0);
            assert!(shorter > 2.0 * NEGATIVE_HEAT_AREA, "{name}: at half the time, negative heat on only {shorter} of the area");
            // Without adapting, the time stays the shortest one.
            let mut fixed = GeodesicSolver::new(&mesh, &GeodesicOptions { adapt_time: false, ..Default::default() }).unwrap();
            fixed.distance(&mesh, &[0]).unwrap();
            assert_eq!(fixed.time_factors()[0], Some(0.5), "{name}");
        }
    }
}

/// A query that lengthens the time answers later queries with it, and a
/// kept solver's answer is then a fresh solver's at that fixed time.
#[test]
fn a_lengthened_heat_time_is_kept_for_later_queries() {
    let mesh = mesh("wingnut");
    let mut solver = GeodesicSolver::new(&mesh, &GeodesicOptions::default()).unwrap();
    solver.distance(&mesh, &[388]).unwrap();
    let first = solver.time_factors()[0].unwrap();
    solver.distance(&mesh, &[0]).unwrap();
    let second = solver.time_factors()[0].unwrap();
    let later = solver.distance(&mesh, &[388]).unwrap();
    // Measured 1 after vertex 388, then 2 after vertex 0.
    eprintln!("wingnut: time factor {first:.3} after vertex 388, {second:.3} after vertex 0");
    assert!(second > first, "vertex 0 needs a longer time than vertex 388 ({first} then {second})");
    let fresh = GeodesicOptions { time_factor: second, adapt_time: false, ..Default::default() };
    let expected = geodesic_distance(&mesh, &[388], &fresh).unwrap();
    let gap = later.iter().zip(&expected).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(gap < 1e-9, "kept and fresh differ by {gap}");
}

/// On a large noisy mesh the heat's far field changes sign at values far
/// below rounding relative to the source (−10⁻³³ of it from vertex 0 at the
/// shortest time), and those faces still orient the distance: the negative
/// area counts whatever the size of the values, not only visible ones.
#[test]
fn far_field_signs_lengthen_the_heat_time_on_a_large_noisy_mesh() {
    let scan = polyddg::generate::scan_like(&mesh("blub_quadrangulated"));
    let mut solver = GeodesicSolver::new(&scan, &GeodesicOptions::default()).unwrap();
    solver.distance(&scan, &[0]).unwrap();
    let factor = solver.time_factors()[0].unwrap();
    // Measured 4 (three doublings); the heat at 2 has 1,346 negative values
    // (1.0% of the area), the least −1.4e-26 of the largest.
    eprintln!("scan-like, {} vertices: time factor {factor}", scan.vertex_count());
    assert_eq!(factor, 4.0);
    assert_eq!(negative_heat_area(&scan, factor), 0.0);
    assert!(negative_heat_area(&scan, factor / 2.0) > NEGATIVE_HEAT_AREA);
}

/// The default λ = 1/3: the Laplacian of a square couples opposite corners
/// with λ − 1/2, and on a grid of unit squares at λ = 1/3 a vertex's row is
/// the isotropic nine-point stencil (20, −4 at edge neighbours, −1 at
/// diagonal ones) / 6.
#[test]
fn the_geodesic_lambda_makes_squares_the_nine_point_stencil() {
    assert_eq!(GeodesicOptions::default().lambda, 1.0 / 3.0);
    let square = polyddg::generate::grid_quads(1, 1);
    for lambda in [1.0 / 3.0, 0.5, 1.0] {
        let l = dec::laplacian(&square, lambda).unwrap().to_dense();
        // Vertices 0 = (0, 0) and 3 = (1, 1) are opposite corners.
        assert!((l[(0, 3)] - (lambda - 0.5)).abs() < 1e-14, "λ = {lambda}: {}", l[(0, 3)]);
    }
    let grid = polyddg::generate::grid_quads(4, 4);
    let l = dec::laplacian(&grid, 1.0 / 3.0).unwrap().to_dense();
    // Vertex 6 = (1, 1) of the 5 × 5 grid: neighbours 1, 5, 7, 11 by an edge, 0, 2, 10, 12 diagonally.
    let expected = |j: usize| match j {
        6 => 20.0 / 6.0,
        1 | 5 | 7 | 11 => -4.0 / 6.0,
        0 | 2 | 10 | 12 => -1.0 / 6.0,
        _ => 0.0,
    };
    assert!((0..25).all(|j| (l[(6, j)] - expected(j)).abs() < 1e-14), "{:?}", l.row(6));
}
