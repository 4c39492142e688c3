//! Our preconditioned conjugate gradient and the Poisson problems built on it.

mod common;

use common::relative_residual;
use polyddg::apps::poisson::solve_poisson;
use polyddg::solve::{pcg, solve_symmetric, IncompleteCholesky, Jacobi, PcgOptions, PreconditionerKind};
use polyddg::sparse::{diagonal, Csr};
use polyddg::{dec, generate, SolveError};

/// A right-hand side of n entries spread over [−1, 1], every frequency present.
fn rhs(n: usize) -> Vec<f64> {
    (0..n).map(|i| ((i * 7919) % 101) as f64 / 50.0 - 1.0).collect()
}

/// L + εM on a bumpy hexagon sphere: SPD, not an M-matrix.
fn shifted_laplacian() -> Csr {
    let mesh = generate::hexagon_sphere(3);
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    &l + &(&dec::star0(&mesh) * 0.01)
}

#[test]
fn converges_on_spd_systems_with_every_preconditioner() {
    let a = shifted_laplacian();
    let b = rhs(a.rows());
    for kind in [PreconditionerKind::None, PreconditionerKind::Jacobi, PreconditionerKind::IncompleteCholesky] {
        let s = solve_symmetric(&a, &b, None, kind, &PcgOptions::default()).unwrap();
        assert!(relative_residual(&a, &s.x, &b) < 1e-9, "{kind:?}");
        assert!(s.residual <= 1e-10 && s.iterations > 0);
    }
}

#[test]
fn warm_start_from_the_solution_takes_no_iterations() {
    let a = shifted_laplacian();
    let b = vec![1.0; a.rows()];
    let first = solve_symmetric(&a, &b, None, PreconditionerKind::Jacobi, &PcgOptions::default()).unwrap();
    let again = solve_symmetric(&a, &b, Some(&first.x), PreconditionerKind::Jacobi, &PcgOptions::default()).unwrap();
    assert!(again.iterations <= 1, "{}", again.iterations);
}

#[test]
fn reports_non_convergence() {
    let a = shifted_laplacian();
    let b = vec![1.0; a.rows()];
    let options = PcgOptions { max_iterations: Some(3), ..PcgOptions::default() };
    match pcg(&a, &b, None, &Jacobi::new(&a), &options) {
        Err(SolveError::NotConverged { iterations: 3, residual, .. }) => assert!(residual > 1e-10),
        other => panic!("expected NotConverged, got {other:?}"),
    }
    let message = pcg(&a, &b, None, &Jacobi::new(&a), &options).unwrap_err().to_string();
    assert!(message.contains("did not converge") && message.contains("3 iterations"), "{message}");
}

#[test]
fn reports_indefinite_matrices_and_bad_input() {
    let a = diagonal(&[1.0, -1.0]);
    assert!(matches!(
        solve_symmetric(&a, &[1.0, 1.0], None, PreconditionerKind::None, &PcgOptions::default()),
        Err(SolveError::NotPositiveDefinite { .. })
    ));
    assert!(matches!(
        solve_symmetric(&a, &[1.0], None, PreconditionerKind::None, &PcgOptions::default()),
        Err(SolveError::DimensionMismatch(_))
    ));
    assert!(matches!(
        solve_symmetric(&diagonal(&[1.0, 2.0]), &[1.0, f64::NAN], None, PreconditionerKind::None, &PcgOptions::default()),
        Err(SolveError::NonFinite(_))
    ));
    assert!(matches!(IncompleteCholesky::new(&diagonal(&[1.0, 0.0])), Err(SolveError::Preconditioner(_))));
}

#[test]
fn ic0_needs_fewer_iterations_than_jacobi_on_a_100k_vertex_laplacian() {
    // Closed cube sphere with ~100k vertices: singular Laplacian, constant kernel.
    let mesh = generate::cube_sphere(129);
    assert!(mesh.vertex_count() >= 99_000, "{}", mesh.vertex_count());
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    let b: Vec<f64> = mesh.positions().iter().zip(dec::vertex_areas(&mesh)).map(|(p, a)| a * (p.x * p.y + p.z)).collect();
    let options = PcgOptions { tolerance: 1e-8, constant_nullspace: true, ..PcgOptions::default() };
    let jacobi = solve_symmetric(&l, &b, None, PreconditionerKind::Jacobi, &options).unwrap();
    let ic0 = solve_symmetric(&l, &b, None, PreconditionerKind::IncompleteCholesky, &options).unwrap();
    eprintln!("100k-vertex closed Laplacian: Jacobi {} iterations, IC(0) {}", jacobi.iterations, ic0.iterations);
    assert!(ic0.iterations * 2 < jacobi.iterations, "IC(0) {} vs Jacobi {}", ic0.iterations, jacobi.iterations);
    let mean: f64 = b.iter().sum::<f64>() / b.len() as f64;
    let projected: Vec<f64> = b.iter().map(|v| v - mean).collect();
    assert!(relative_residual(&l, &ic0.x, &projected) < 1e-7);
    assert!(ic0.x.iter().sum::<f64>().abs() < 1e-8 * ic0.x.iter().map(|v| v.abs()).sum::<f64>());
}

#[test]
fn dirichlet_poisson_reproduces_linear_functions_on_planar_polygons() {
    // Harmonic (linear) boundary data on a concave zigzag mesh: exact interior solution.
    let mesh = generate::grid_zigzag(12, 10, 0.3);
    let boundary = mesh.topology().boundary_vertices(mesh.vertex_count());
    let exact: Vec<f64> = mesh.positions().iter().map(|p| 2.0 * p.x - 0.5 * p.y + 1.0).collect();
    let fixed: Vec<(usize, f64)> = (0..mesh.vertex_count()).filter(|&v| boundary[v]).map(|v| (v, exact[v])).collect();
    let s = solve_poisson(&mesh, &vec![0.0; mesh.vertex_count()], &fixed, 1.0, &PcgOptions { tolerance: 1e-13, ..PcgOptions::default() })
        .unwrap();
    let err = s.x.iter().zip(&exact).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(err < 1e-10, "max error {err}");
}

#[test]
fn poisson_input_errors_are_clear() {
    let mesh = generate::grid_quads(3, 3);
    let zero = vec![0.0; mesh.vertex_count()];
    assert!(solve_poisson(&mesh, &zero[1..], &[(0, 0.0)], 1.0, &PcgOptions::default()).unwrap_err().to_string().contains("length 15"));
    assert!(solve_poisson(&mesh, &zero, &[(99, 0.0)], 1.0, &PcgOptions::default()).unwrap_err().to_string().contains("vertex 99"));
    let two = polyddg::PolyMesh::new(
        (0..6).map(|i| nalgebra::Vector3::new(i as f64, (i * i) as f64, 0.0)).collect(),
        &[vec![0, 1, 2], vec![3, 4, 5]],
    )
    .unwrap();
    // Two triangles: each is solved by itself, with zero mean, its
    // right-hand side projected to zero sum (here 3 − 3 and 0 + 2 − 2).
    let rhs = [3.0, -3.0, 0.0, 0.0, 2.0, -2.0];
    let u = solve_poisson(&two, &rhs, &[], 1.0, &PcgOptions::default()).unwrap().x;
    let l = polyddg::dec::laplacian(&two, 1.0).unwrap();
    let lu = polyddg::sparse::mul_vec(&l, &u);
    for part in [0..3, 3..6] {
        assert!(u[part.clone()].iter().sum::<f64>().abs() < 1e-12, "{u:?}");
        assert!(part.clone().all(|v| (lu[v] - rhs[v]).abs() < 1e-9), "{lu:?}");
        assert!(u[part].iter().any(|x| x.abs() > 0.1));
    }
}

/// Where elimination makes no fill (a tridiagonal matrix in its own order),
/// IC(0) drops nothing: it is the exact Cholesky factor, without a shift,
/// and CG preconditioned by it converges in one iteration.
#[test]
fn ic0_is_the_exact_factor_where_elimination_makes_no_fill() {
    let n = 300;
    let mut tri = sprs::TriMatI::<f64, u32>::new((n, n));
    for i in 0..n {
        let coupling = 0.5 + (i * 37 % 11) as f64 / 10.0;
        tri.add_triplet(i, i, 2.0 * coupling + 0.1 + (i % 3) as f64);
        if i + 1 < n {
            tri.add_triplet(i, i + 1, -coupling);
            tri.add_triplet(i + 1, i, -coupling);
        }
    }
    let a: Csr = tri.to_csr();
    let ic0 = IncompleteCholesky::new(&a).unwrap();
    assert_eq!(ic0.shift(), 0.0);
    let b = rhs(n);
    let s = pcg(&a, &b, None, &ic0, &PcgOptions { tolerance: 1e-12, ..PcgOptions::default() }).unwrap();
    assert_eq!(s.iterations, 1);
    assert!(relative_residual(&a, &s.x, &b) < 1e-13);
}

/// The unstabilized (λ = 0) Laplacian of concave zigzag octagons plus
/// 10⁻³ M is positive definite, but IC(0) breaks down on it: the diagonal
/// is scaled by 1 + s for s = 10⁻³, 4·10⁻³, … until every pivot is
/// positive, here at s = 0.064, and CG still converges with it (a hard
/// system: measured 1,023 iterations to 10⁻⁸, Jacobi 1,138).
#[test]
fn ic0_shifts_the_diagonal_until_it_factors() {
    let mesh = generate::grid_zigzag(20, 20, 0.45);
    let a = &dec::laplacian(&mesh, 0.0).unwrap() + &(&dec::star0(&mesh) * 1e-3);
    let ic0 = IncompleteCholesky::new(&a).unwrap();
    assert_eq!(ic0.shift(), 0.064);
    let b = rhs(a.rows());
    let options = PcgOptions { tolerance: 1e-8, ..PcgOptions::default() };
    let with_ic0 = pcg(&a, &b, None, &ic0, &options).unwrap();
    eprintln!("IC(0) with shift {}: {} iterations", ic0.shift(), with_ic0.iterations);
    assert!(relative_residual(&a, &with_ic0.x, &b) < 1e-7);
}

/// Jacobi is the exact inverse of a diagonal matrix: CG converges in one
/// iteration, where without a preconditioner it needs up to one per
/// distinct diagonal value (50 here; measured 41 to 10⁻¹²).
#[test]
fn jacobi_is_the_exact_inverse_of_a_diagonal_matrix() {
    let d: Vec<f64> = (0..200).map(|i| 1.0 + (i % 50) as f64 * 0.37).collect();
    let a = diagonal(&d);
    let b = rhs(d.len());
    let options = PcgOptions { tolerance: 1e-12, ..PcgOptions::default() };
    let s = pcg(&a, &b, None, &Jacobi::new(&a), &options).unwrap();
    assert_eq!(s.iterations, 1);
    assert!(relative_residual(&a, &s.x, &b) < 1e-14);
    let plain = pcg(&a, &b, None, &polyddg::solve::Identity, &options).unwrap();
    assert!(plain.iterations > 20, "{} iterations without a preconditioner", plain.iterations);
}
