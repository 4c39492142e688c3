//! Solvers on the inputs users send: weakly coupled matrices (the multigrid
//! must not turn into a dense factorization), malformed CSR, non-symmetric
//! matrices, zero right-hand sides, and the residual a solve reports.

use polyddg::dec::{laplacian, star0};
use polyddg::generate;
use polyddg::solve::{
    check_symmetric, pcg, solve_symmetric, Amg, AmgOptions, Jacobi, PcgOptions, PreconditionerKind, PreparedSolve, PreparedSolver,
};
use polyddg::sparse::{csr_from_raw, diagonal, mul_vec, spmv, Csr};
use polyddg::SolveError;

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn true_residual(a: &Csr, x: &[f64], b: &[f64]) -> f64 {
    let ax = mul_vec(a, x);
    norm(&ax.iter().zip(b).map(|(p, q)| p - q).collect::<Vec<_>>()) / norm(b)
}

/// M + t L on an nx × ny quad grid of unit size (h = 1/nx).
fn implicit_smoothing(nx: usize, t_over_h2: f64) -> Csr {
    let mesh = generate::grid_quads(nx, nx);
    let h2 = 1.0 / (nx * nx) as f64;
    let l = laplacian(&mesh, 1.0).unwrap();
    &star0(&mesh) + &l.map(|v| v * t_over_h2 * h2)
}

fn amg_iterations(a: &Csr, b: &[f64]) -> (usize, Amg) {
    let amg = Amg::new(a, &AmgOptions::default()).unwrap();
    let solution = pcg(a, b, None, &amg, &PcgOptions { tolerance: 1e-10, ..PcgOptions::default() }).unwrap();
    assert!(true_residual(a, &solution.x, b) < 2e-10);
    (solution.iterations, amg)
}

#[test]
fn weakly_coupled_matrices_get_a_bounded_coarsest_level() {
    // A diagonal matrix: no aggregate forms, the coarsest level is the
    // whole matrix, smoothed (exact for a diagonal), never factored densely.
    let n = 40_000;
    let d: Vec<f64> = (0..n).map(|i| 1.0 + (i % 7) as f64).collect();
    let a = diagonal(&d);
    let b: Vec<f64> = (0..n).map(|i| ((i * 13) % 17) as f64 - 8.0).collect();
    let (iterations, amg) = amg_iterations(&a, &b);
    eprintln!("diagonal {n}: {iterations} iterations, levels {:?}", amg.level_sizes());
    assert!(amg.coarsest_is_smoothed() && amg.level_count() == 1, "levels {:?}", amg.level_sizes());
    assert!(iterations <= 1, "{iterations} iterations");

    // Implicit smoothing M + 0.01 h² L: diagonally dominant rows without
    // strong couplings take no coarse unknown.
    let a = implicit_smoothing(80, 0.01);
    let b: Vec<f64> = (0..a.rows()).map(|i| ((i * 7) % 11) as f64 - 5.0).collect();
    let (iterations, amg) = amg_iterations(&a, &b);
    eprintln!("M + 0.01 h² L, 80²: {iterations} iterations, levels {:?}", amg.level_sizes());
    assert!(*amg.level_sizes().last().unwrap() <= 1000 || amg.coarsest_is_smoothed());
    assert!(iterations <= 8, "{iterations} iterations (4 measured)");

    // Larger than the old dense coarsest level could allocate in wasm.
    let a = implicit_smoothing(200, 0.01);
    let b: Vec<f64> = (0..a.rows()).map(|i| ((i * 7) % 11) as f64 - 5.0).collect();
    let (iterations, amg) = amg_iterations(&a, &b);
    eprintln!("M + 0.01 h² L, 200²: {iterations} iterations, levels {:?}", amg.level_sizes());
    assert!(*amg.level_sizes().last().unwrap() <= 1000 || amg.coarsest_is_smoothed());
    assert!(iterations <= 6, "{iterations} iterations (3 measured)");
}

#[test]
fn heat_steps_of_every_size_coarsen_or_smooth() {
    // From strongly to weakly coupled: every step converges in few
    // iterations and no coarsest level above the dense limit is factored.
    // (t / h², measured iterations to 1e-10: 17, 11, 6, 3, 2; bound 2×).
    for (t, bound) in [(100.0, 34), (1.0, 22), (0.1, 12), (0.01, 6), (1e-4, 4)] {
        let a = implicit_smoothing(100, t);
        let b: Vec<f64> = (0..a.rows()).map(|i| ((i * 7) % 11) as f64 - 5.0).collect();
        let (iterations, amg) = amg_iterations(&a, &b);
        eprintln!("M + {t} h² L: {iterations} iterations, levels {:?}", amg.level_sizes());
        assert!(*amg.level_sizes().last().unwrap() <= 1000 || amg.coarsest_is_smoothed());
        assert!(iterations <= bound, "t = {t}: {iterations} iterations");
    }
}

#[test]
fn malformed_csr_is_refused_with_the_problem_named() {
    let ok = csr_from_raw((2, 2), vec![0, 1, 2], vec![0, 1], vec![1.0, 2.0]);
    assert!(ok.is_ok());
    type Case = ((usize, usize), Vec<u32>, Vec<u32>, Vec<f64>, &'static str);
    let cases: Vec<Case> = vec![
        ((2, 2), vec![4, 5, 6], vec![0, 1], vec![1.0, 2.0], "indptr must start at 0"),
        ((2, 2), vec![0, 2, 1], vec![0, 1], vec![1.0, 2.0], "indptr decreases at row 1"),
        ((2, 2), vec![0, 1, 3], vec![0, 1], vec![1.0, 2.0], "indptr ends at 3"),
        ((2, 2), vec![0, 1], vec![0], vec![1.0], "indptr has length 2"),
        ((2, 2), vec![0, 1, 2], vec![0, 5], vec![1.0, 2.0], "row 1 has column index 5"),
        ((2, 2), vec![0, 2, 2], vec![1, 0], vec![1.0, 2.0], "row 0 has an unsorted column index"),
        ((2, 2), vec![0, 2, 2], vec![1, 1], vec![1.0, 2.0], "row 0 has a duplicate column index"),
        ((2, 2), vec![0, 1, 2], vec![0, 1], vec![1.0, f64::NAN], "entry (1, 1) is NaN"),
        ((2, 2), vec![0, 1, 2], vec![0, 1], vec![1.0], "2 indices but 1 values"),
    ];
    for (shape, indptr, indices, values, expected) in cases {
        let message = csr_from_raw(shape, indptr, indices, values).unwrap_err();
        assert!(message.contains(expected), "{message:?} should say {expected:?}");
    }
}

#[test]
fn kernels_read_matrices_whose_indptr_is_offset() {
    // sprs admits row pointers that start past 0 (a view of some rows of a
    // larger matrix); every kernel must read them relative to their start.
    let a = laplacian(&generate::grid_quads(30, 30), 1.0).unwrap();
    let offset = 7u32;
    let indptr: Vec<u32> = a.indptr().raw_storage().iter().map(|p| p + offset).collect();
    let shifted = Csr::try_new(a.shape(), indptr, a.indices().to_vec(), a.data().to_vec()).unwrap();
    let x: Vec<f64> = (0..a.cols()).map(|i| (i as f64 * 0.37).sin()).collect();
    let mut y = vec![0.0; a.rows()];
    spmv(&shifted, &x, &mut y);
    assert_eq!(y, mul_vec(&a, &x));
    let product = polyddg::sparse::multiply(&shifted, &shifted);
    assert_eq!(product, polyddg::sparse::multiply(&a, &a));
    let lower = polyddg::sparse::lower_triangle(&a);
    let lower_shifted = Csr::try_new(
        lower.shape(),
        lower.indptr().raw_storage().iter().map(|p| p + offset).collect(),
        lower.indices().to_vec(),
        lower.data().to_vec(),
    )
    .unwrap();
    let (mut y1, mut y2) = (vec![0.0; a.rows()], vec![0.0; a.rows()]);
    polyddg::sparse::hermitian_spmv(&lower, &x, &mut y1);
    polyddg::sparse::hermitian_spmv(&lower_shifted, &x, &mut y2);
    assert_eq!(y1, y2);
}

/// A Dirichlet problem written by replacing the fixed rows with identity rows.
fn row_replaced_dirichlet() -> (Csr, Vec<f64>) {
    let mesh = generate::grid_quads(10, 10);
    let a = laplacian(&mesh, 1.0).unwrap();
    let boundary: Vec<bool> = (0..a.rows()).map(|v| v < 11).collect();
    let mut t = sprs::TriMatI::<f64, u32>::new(a.shape());
    for (i, row) in a.outer_iterator().enumerate() {
        if boundary[i] {
            t.add_triplet(i, i, 1.0);
        } else {
            row.iter().for_each(|(j, &v)| t.add_triplet(i, j, v));
        }
    }
    let b = (0..a.rows()).map(|i| if boundary[i] { 1.0 } else { 0.0 }).collect();
    (t.to_csr(), b)
}

#[test]
fn non_symmetric_matrices_are_refused() {
    let mesh = generate::grid_quads(12, 12);
    let l = &laplacian(&mesh, 1.0).unwrap() + &star0(&mesh);
    assert!(check_symmetric(&l).is_ok());
    // A skew part: the solver used to return "converged" with a true residual of 0.13.
    let mut skew = sprs::TriMatI::<f64, u32>::new(l.shape());
    skew.add_triplet(3, 4, 0.01);
    skew.add_triplet(4, 3, -0.01);
    let broken = &l + &skew.to_csr();
    let b = vec![1.0; l.rows()];
    let error = solve_symmetric(&broken, &b, None, PreconditionerKind::Amg, &PcgOptions::default()).unwrap_err();
    let message = error.to_string();
    assert!(matches!(error, SolveError::NotSymmetric { row: 3, col: 4, .. }), "{message}");
    assert!(message.contains("entry (3, 4)") && !message.contains("Dirichlet"), "{message}");
    assert!(PreparedSolver::new(broken, PreconditionerKind::Amg, &AmgOptions::default()).is_err());
    // A 2×2-block system is checked too, when it is not the real form of a
    // Hermitian matrix: here a block αI at (3, 4) without its transpose,
    // which keeps the complex form's structure.
    let sphere = generate::cube_sphere(4);
    let connection = polyddg::vector::Connection::levi_civita(&sphere).unwrap();
    let vector = polyddg::vector::vector_laplacian(&sphere, &connection, 1.0, 4).unwrap();
    let shifted = &vector + &polyddg::sparse::diagonal(&vec![1e-3; vector.rows()]);
    assert!(PreparedSolver::new(shifted.clone(), PreconditionerKind::Amg, &AmgOptions::vector()).is_ok());
    let mut one_sided = sprs::TriMatI::<f64, u32>::new(shifted.shape());
    one_sided.add_triplet(6, 8, 0.01);
    one_sided.add_triplet(7, 9, 0.01);
    let broken_block = &shifted + &one_sided.to_csr();
    let error = PreparedSolver::new(broken_block, PreconditionerKind::Amg, &AmgOptions::vector()).unwrap_err();
    assert!(matches!(error, SolveError::NotSymmetric { .. }), "{error}");
    // Rounding-level asymmetry is accepted.
    let mut tiny = sprs::TriMatI::<f64, u32>::new(l.shape());
    tiny.add_triplet(3, 4, 1e-14 * l.get(3, 4).unwrap());
    assert!(check_symmetric(&(&l + &tiny.to_csr())).is_ok());
    // Rows replaced by identity rows get advice, not "enable the constant nullspace".
    let (a, b) = row_replaced_dirichlet();
    let message = solve_symmetric(&a, &b, None, PreconditionerKind::Amg, &PcgOptions::default()).unwrap_err().to_string();
    assert!(message.contains("Dirichlet") && message.contains("eliminate the fixed unknowns"), "{message}");
    assert!(!message.contains("constant nullspace"), "{message}");
}

/// L + 10⁻³M on a 40 × 40 quad grid and a right-hand side with every
/// frequency: nearly singular, so CG's recurrence drifts from the true
/// residual near 1e-12.
fn nearly_singular_system() -> (Csr, Vec<f64>) {
    let mesh = generate::grid_quads(40, 40);
    let a = &laplacian(&mesh, 1.0).unwrap() + &star0(&mesh).map(|v| v * 1e-3);
    let b: Vec<f64> = (0..a.rows()).map(|i| ((i * 7) % 11) as f64 - 5.0).collect();
    (a, b)
}

#[test]
fn the_reported_residual_is_the_true_one() {
    // The reported residual is ‖b − Ax‖/‖b‖ recomputed from x.
    let (a, b) = nearly_singular_system();
    for kind in [PreconditionerKind::Jacobi, PreconditionerKind::IncompleteCholesky, PreconditionerKind::Amg] {
        let solution = solve_symmetric(&a, &b, None, kind, &PcgOptions { tolerance: 1e-8, ..PcgOptions::default() }).unwrap();
        let actual = true_residual(&a, &solution.x, &b);
        assert!((solution.residual - actual).abs() <= 1e-3 * actual, "{kind:?}: reported {} actual {actual}", solution.residual);
        assert!(actual < 1e-8 * 10.0);
    }
    // An inconsistent singular system (b not in the range of a closed
    // mesh's Laplacian, without the constant nullspace): whatever CG's
    // recurrence says, the solve must not report success.
    let sphere = generate::cube_sphere(8);
    let l = laplacian(&sphere, 1.0).unwrap();
    let b = vec![1.0; l.rows()];
    let result = pcg(&l, &b, None, &Jacobi::new(&l), &PcgOptions { max_iterations: Some(5000), ..PcgOptions::default() });
    match result {
        Ok(solution) => panic!("an inconsistent system reported convergence: residual {}", solution.residual),
        Err(e) => eprintln!("inconsistent system: {e}"),
    }
}

#[test]
fn a_zero_right_hand_side_returns_zero_at_once() {
    let mesh = generate::grid_quads(30, 30);
    let a = &laplacian(&mesh, 1.0).unwrap() + &star0(&mesh);
    let zeros = vec![0.0; a.rows()];
    let guess: Vec<f64> = (0..a.rows()).map(|i| (i as f64).sin()).collect();
    for kind in [PreconditionerKind::Jacobi, PreconditionerKind::Amg] {
        let solution = polyddg::solve::solve_symmetric(&a, &zeros, Some(&guess), kind, &PcgOptions::default()).unwrap();
        assert_eq!(solution.iterations, 0);
        assert!(solution.x.iter().all(|&v| v == 0.0));
    }
    let mut prepared = PreparedSolver::new(a.clone(), PreconditionerKind::Amg, &AmgOptions::default()).unwrap();
    let b: Vec<f64> = (0..a.rows()).map(|i| (i % 3) as f64).collect();
    prepared.solve(&b, &PcgOptions::default()).unwrap();
    let solution = prepared.solve(&zeros, &PcgOptions::default()).unwrap();
    assert_eq!(solution.iterations, 0);
    assert!(solution.x.iter().all(|&v| v == 0.0));
    // With fixed values the effective right-hand side is b_F − A_FB x_B:
    // zero only when the fixed values are zero too.
    let fixed: Vec<Option<f64>> = (0..a.rows()).map(|i| (i == 0).then_some(1.0)).collect();
    let request = PreparedSolve { fixed: Some(&fixed), ..PreparedSolve::default() };
    let solution = prepared.solve_with(&zeros, &PcgOptions::default(), request).unwrap();
    assert!(solution.iterations > 0 && solution.x[0] == 1.0 && solution.x[1] > 0.0);
}

/// A strength threshold too high for Blub's anisotropic quads makes small
/// aggregates, and each Galerkin product denser (on the 112k scan-like mesh
/// at θ = 0.25: 109, then 536 entries per row): coarsening stops at the first
/// level averaging more than 200 per row, which is smoothed, instead of
/// multiplying nearly dense matrices for minutes.
#[test]
fn coarsening_stops_where_galerkin_products_turn_dense() {
    let blub =
        polyddg::read_obj(&std::fs::read_to_string(format!("{}/meshes/blub_quadrangulated.obj", env!("CARGO_MANIFEST_DIR"))).unwrap())
            .unwrap();
    let mesh = polyddg::generate::scan_like(&blub);
    let masses = polyddg::dec::vertex_areas(&mesh);
    let mean = masses.iter().sum::<f64>() / masses.len() as f64;
    let a = &polyddg::dec::laplacian(&mesh, 1.0).unwrap()
        + &polyddg::sparse::diagonal(&masses.iter().map(|m| 1e-3 * m / mean).collect::<Vec<_>>());
    let amg = Amg::new(&a, &AmgOptions { strength_threshold: 0.25, ..AmgOptions::default() }).unwrap();
    let (sizes, entries) = (amg.level_sizes(), amg.level_entries());
    eprintln!("θ = 0.25: levels {sizes:?}, entries {entries:?}");
    let last = sizes.len() - 1;
    assert!(amg.coarsest_is_smoothed() && entries[last] > 200 * sizes[last], "{sizes:?} {entries:?}");
    assert!((0..last).all(|k| entries[k] <= 200 * sizes[k]), "{sizes:?} {entries:?}");
    // It still preconditions: CG converges.
    let b: Vec<f64> = (0..a.rows()).map(|i| ((i * 7919) % 1000) as f64 / 1000.0 - 0.5).collect();
    let solution = pcg(&a, &b, None, &amg, &PcgOptions { tolerance: 1e-8, ..PcgOptions::default() }).unwrap();
    eprintln!("θ = 0.25: {} CG iterations", solution.iterations);
    assert!(solution.residual < 1e-8);
}

#[test]
fn a_tolerance_below_reach_is_refused_and_not_reported_met() {
    // The nearly singular system stalls near a true relative residual of
    // 1e-12 (measured 0.9–2.5e-12) while CG's recurrence keeps falling: asked
    // for 1e-14, every preconditioner's recurrence claims it, and the solve
    // throws, because the true residual misses it by more than 10× (89–250×).
    let (a, b) = nearly_singular_system();
    for kind in [PreconditionerKind::Jacobi, PreconditionerKind::IncompleteCholesky, PreconditionerKind::Amg] {
        match solve_symmetric(&a, &b, None, kind, &PcgOptions { tolerance: 1e-14, ..PcgOptions::default() }) {
            Err(SolveError::Inaccurate { actual, claimed, tolerance }) => {
                assert!(claimed <= tolerance, "{kind:?}: the recurrence claimed {claimed:.1e}");
                assert!(actual > 10.0 * tolerance && actual < 1e-11, "{kind:?}: true residual {actual:.1e}");
            }
            other => panic!("{kind:?}: {other:?}"),
        }
        // Asked for what it can reach, it succeeds and reports the true residual.
        let solution = solve_symmetric(&a, &b, None, kind, &PcgOptions { tolerance: 1e-11, ..PcgOptions::default() }).unwrap();
        assert!(solution.residual <= 1e-10 && (solution.residual - true_residual(&a, &solution.x, &b)).abs() <= 1e-3 * solution.residual);
    }
}
