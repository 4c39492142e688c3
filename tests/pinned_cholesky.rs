//! Direct solves with held entries (`PinnedCholesky`): the held values come
//! back exactly and the free rows are solved to rounding; new values factor
//! nothing, a held set near the factored one is solved with a border on
//! that factor and agrees with a fresh factorization, a distant one
//! refactors once; the complex form is kept where whole nodes are held;
//! failures are named and the next solve recovers.

use polyddg::error::SolveError;
use polyddg::solve::PinnedCholesky;
use polyddg::sparse::{diagonal, spmv, Csr};
use polyddg::vector::{vector_laplacian, vector_laplacian_complex, Connection};
use polyddg::{dec, generate};

/// ‖(b − A x)_F‖ / ‖(b − A x_C)_F‖ over the free rows, x_C the held values.
fn free_residual(a: &Csr, x: &[f64], b: &[f64], fixed: &[Option<f64>]) -> f64 {
    let n = a.rows();
    let (mut ax, mut ac) = (vec![0.0; n], vec![0.0; n]);
    spmv(a, x, &mut ax);
    let held: Vec<f64> = fixed.iter().map(|v| v.unwrap_or(0.0)).collect();
    spmv(a, &held, &mut ac);
    let free = |i: &usize| fixed[*i].is_none();
    let norm = |f: &dyn Fn(usize) -> f64| (0..n).filter(free).map(|i| f(i) * f(i)).sum::<f64>().sqrt();
    norm(&|i| b[i] - ax[i]) / norm(&|i| b[i] - ac[i])
}

fn values(n: usize, seed: usize) -> Vec<f64> {
    (0..n).map(|i| (((i + seed) * 37) % 101) as f64 / 50.0 - 1.0).collect()
}

/// Every 7th vertex and the first few, held at `values(seed)`.
fn held(n: usize, seed: usize) -> Vec<Option<f64>> {
    let v = values(n, seed);
    (0..n).map(|i| (i % 7 == 3 || i < 4).then_some(v[i])).collect()
}

#[test]
fn held_entries_come_back_exactly_and_the_free_rows_are_solved() {
    // A non-convex, non-planar grid: its Laplacian is singular (constants), A_FF is definite.
    let mesh = generate::grid_zigzag(24, 20, 0.3);
    let a = dec::laplacian(&mesh, 1.0).unwrap();
    let n = a.rows();
    let mut solver = PinnedCholesky::new(a.clone()).unwrap();
    let fixed = held(n, 0);
    let b = values(n, 5);
    let x = solver.solve(&b, &fixed).unwrap();
    assert!(x.iter().zip(&fixed).all(|(x, f)| f.is_none_or(|f| *x == f)), "held values changed");
    let residual = free_residual(&a, &x, &b, &fixed);
    // Measured 2e-16.
    assert!(residual < 1e-13, "free residual {residual:.1e}");
    assert_eq!(solver.factorizations(), 1);
}

#[test]
fn new_values_factor_nothing_and_a_new_held_set_refactors_once() {
    let mesh = generate::cube_sphere(12);
    let a = dec::laplacian(&mesh, 1.0).unwrap();
    let n = a.rows();
    let mut solver = PinnedCholesky::new(a.clone()).unwrap();
    let zeros = vec![0.0; n];
    solver.solve(&zeros, &held(n, 0)).unwrap();
    // New values on the same entries: the same factor answers, as a fresh one would.
    let moved = held(n, 11);
    let x = solver.solve(&zeros, &moved).unwrap();
    assert_eq!(solver.factorizations(), 1);
    let fresh = PinnedCholesky::new(a.clone()).unwrap().solve(&zeros, &moved).unwrap();
    let difference = x.iter().zip(&fresh).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(difference < 1e-13, "differs from a fresh factor by {difference:.1e}");
    assert!(free_residual(&a, &x, &zeros, &moved) < 1e-13);
    // A distant held set (every other vertex): one refactorization, and the new system solved.
    let other: Vec<Option<f64>> = (0..n).map(|i| (i % 2 == 0).then_some(i as f64 / n as f64)).collect();
    let y = solver.solve(&zeros, &other).unwrap();
    assert_eq!(solver.factorizations(), 2);
    let residual = free_residual(&a, &y, &zeros, &other);
    assert!(residual < 1e-13, "after the new set: {residual:.1e}");
    assert_eq!(y[n - 2], (n - 2) as f64 / n as f64);
}

/// max |x − y| / max |y|.
fn relative_difference(x: &[f64], y: &[f64]) -> f64 {
    let largest = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    x.iter().zip(y).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / largest
}

/// `fixed` with the entries of `add` held at `value` and those of `free` freed.
fn edited(fixed: &[Option<f64>], add: &[usize], free: &[usize], value: f64) -> Vec<Option<f64>> {
    let mut out = fixed.to_vec();
    add.iter().for_each(|&i| out[i] = Some(value + i as f64 / fixed.len() as f64));
    free.iter().for_each(|&i| out[i] = None);
    out
}

#[test]
fn a_held_set_near_the_factored_one_is_solved_on_that_factor() {
    let mesh = generate::grid_zigzag(24, 20, 0.3);
    let a = dec::laplacian(&mesh, 1.0).unwrap();
    let n = a.rows();
    let b = values(n, 5);
    let base = held(n, 0);
    let mut solver = PinnedCholesky::new(a.clone()).unwrap();
    solver.solve(&b, &base).unwrap();
    // Entries added to the held set (a stroke), base entries freed (an undo), and both.
    let (free_now, held_base): (Vec<usize>, Vec<usize>) = (0..n).partition(|&i| base[i].is_none());
    let added: Vec<usize> = free_now.iter().copied().step_by(40).collect();
    let freed: Vec<usize> = held_base.iter().copied().skip(2).step_by(9).collect();
    for (add, free) in [(&added[..], &[][..]), (&[][..], &freed[..]), (&added[..], &freed[..]), (&added[..3], &freed[..1])] {
        let fixed = edited(&base, add, free, 0.7);
        let x = solver.solve(&b, &fixed).unwrap();
        let fresh = PinnedCholesky::new(a.clone()).unwrap().solve(&b, &fixed).unwrap();
        let difference = relative_difference(&x, &fresh);
        // Measured 4e-16 to 3e-15.
        assert!(difference < 1e-14, "{} added, {} freed: {difference:.1e} from a fresh factor", add.len(), free.len());
        assert!(x.iter().zip(&fixed).all(|(x, f)| f.is_none_or(|f| *x == f)), "held values changed");
    }
    assert_eq!(solver.factorizations(), 1, "each set was solved on the first factor");
}

/// The vector Laplacian L^∇ of `degree` on a hexagon torus, in real form,
/// and kept by a solver given that real form or its complex Hermitian form.
fn vector_solvers(degree: i32) -> (Csr, [PinnedCholesky; 2]) {
    let mesh = generate::torus(1.0, 0.4, 24, 12, generate::TorusTiling::Hexagons);
    let connection = Connection::levi_civita(&mesh).unwrap();
    let a = vector_laplacian(&mesh, &connection, 1.0, degree).unwrap();
    let complex = vector_laplacian_complex(&mesh, &connection, 1.0, degree).unwrap();
    (a.clone(), [PinnedCholesky::new(a).unwrap(), PinnedCholesky::hermitian(complex).unwrap()])
}

#[test]
fn a_complex_factor_takes_whole_vertices_added_and_freed_as_a_border() {
    let (a, solvers) = vector_solvers(4);
    let n = a.rows();
    let v = values(n, 3);
    let b = values(n, 8);
    let whole = |vertices: &dyn Fn(usize) -> bool| -> Vec<Option<f64>> { (0..n).map(|i| vertices(i / 2).then_some(v[i])).collect() };
    let base = whole(&|vertex| vertex % 11 == 0);
    // Vertices 5, 6, 7 (a stroke) added, vertices 0 and 11 freed.
    let fixed = whole(&|vertex| (vertex % 11 == 0 && vertex > 11) || (5..8).contains(&vertex));
    let fresh = PinnedCholesky::new(a.clone()).unwrap().solve(&b, &fixed).unwrap();
    for mut solver in solvers {
        solver.solve(&b, &base).unwrap();
        let x = solver.solve(&b, &fixed).unwrap();
        assert!(solver.is_complex());
        assert_eq!(solver.factorizations(), 1);
        let difference = relative_difference(&x, &fresh);
        // Measured 8.9e-16 with either form given.
        assert!(difference < 1e-14, "{difference:.1e} from a fresh factor");
        // The stroke grows by two vertices: the border keeps the columns and
        // the (complex) Gram entries of the five it had and adds two.
        let longer = whole(&|vertex| (vertex % 11 == 0 && vertex > 11) || (5..10).contains(&vertex));
        let fresh_longer = PinnedCholesky::new(a.clone()).unwrap().solve(&b, &longer).unwrap();
        let difference = relative_difference(&solver.solve(&b, &longer).unwrap(), &fresh_longer);
        // Measured 1.1e-15 with either form given (1.6e-1 with the kept
        // entries read transposed, conjugated for a complex factor).
        assert!(difference < 1e-14, "grown stroke: {difference:.1e} from a fresh factor");
        // Back to the base set: the factor itself.
        let y = solver.solve(&b, &base).unwrap();
        assert!(free_residual(&a, &y, &b, &base) < 1e-13);
        assert_eq!(solver.factorizations(), 1);
    }
}

#[test]
fn freeing_every_held_vertex_of_a_closed_laplacian_is_refused_by_name() {
    // L is singular without held vertices: the border's Schur complement
    // vanishes, and the refactorization names the failed pivot.
    let mesh = generate::cube_sphere(8);
    let a = dec::laplacian(&mesh, 1.0).unwrap();
    let n = a.rows();
    let zeros = vec![0.0; n];
    let mut solver = PinnedCholesky::new(a.clone()).unwrap();
    let two: Vec<Option<f64>> = (0..n).map(|i| (i == 0 || i == n / 2).then_some(1.0)).collect();
    solver.solve(&zeros, &two).unwrap();
    assert!(matches!(solver.solve(&zeros, &vec![None; n]), Err(SolveError::Factorization { .. })));
    // And the next solve factors again.
    let x = solver.solve(&zeros, &two).unwrap();
    assert!(free_residual(&a, &x, &zeros, &two) < 1e-13);
}

#[test]
fn a_vector_laplacian_held_at_whole_vertices_keeps_its_complex_factor() {
    let (a, solvers) = vector_solvers(1);
    let n = a.rows();
    let v = values(n, 3);
    let b = values(n, 8);
    // Both unknowns of every 5th vertex.
    let whole: Vec<Option<f64>> = (0..n).map(|i| (i / 2 % 5 == 0).then_some(v[i])).collect();
    let mut half = whole.clone();
    half[3] = Some(0.5);
    for (given_complex, mut solver) in [false, true].into_iter().zip(solvers) {
        let x = solver.solve(&b, &whole).unwrap();
        assert!(solver.is_complex(), "held whole vertices keep the 2×2 blocks complex");
        assert!(free_residual(&a, &x, &b, &whole) < 1e-13);
        // One unknown of a vertex held: no complex form, a real factor, still exact.
        let y = solver.solve(&b, &half).unwrap();
        assert!(!solver.is_complex());
        let residual = free_residual(&a, &y, &b, &half);
        assert!(residual < 1e-13, "half-held: {residual:.1e}");
        // Back to whole vertices: a solver given the complex form factors it
        // again; one given the real form refactors its real factor.
        let z = solver.solve(&b, &whole).unwrap();
        assert_eq!(solver.is_complex(), given_complex);
        let difference = relative_difference(&z, &x);
        // Measured 1.2e-15 and 0.
        assert!(difference < 1e-14, "{difference:.1e}");
    }
}

#[test]
fn failures_are_named_and_the_next_solve_factors_again() {
    let mesh = generate::cube_sphere(8);
    let l = dec::laplacian(&mesh, 1.0).unwrap();
    let n = l.rows();
    // L − s I: indefinite (L has constants in its kernel), definite on a
    // single free vertex (s below every diagonal entry).
    let s = 0.5 * dec::laplacian(&mesh, 1.0).unwrap().diag().data().iter().cloned().fold(f64::INFINITY, f64::min);
    let a = &l - &diagonal(&vec![s; n]);
    let mut solver = PinnedCholesky::new(a.clone()).unwrap();
    let zeros = vec![0.0; n];
    let nothing_held = vec![None; n];
    assert!(matches!(solver.solve(&zeros, &nothing_held), Err(SolveError::Factorization { .. })));
    let mut one_free: Vec<Option<f64>> = (0..n).map(|i| Some(i as f64 / n as f64)).collect();
    one_free[n / 2] = None;
    let x = solver.solve(&zeros, &one_free).unwrap();
    assert!(free_residual(&a, &x, &zeros, &one_free) < 1e-13);
    // Wrong lengths and non-finite values are named; the factor keeps serving.
    assert!(matches!(solver.solve(&zeros[1..], &one_free), Err(SolveError::DimensionMismatch(_))));
    let mut nan_held = one_free.clone();
    nan_held[0] = Some(f64::NAN);
    match solver.solve(&zeros, &nan_held) {
        Err(SolveError::DimensionMismatch(message)) => assert!(message.contains("entry 0"), "{message}"),
        other => panic!("expected the non-finite fixed value to be named, got {other:?}"),
    }
    let mut nan_rhs = zeros.clone();
    nan_rhs[1] = f64::INFINITY;
    assert!(matches!(solver.solve(&nan_rhs, &one_free), Err(SolveError::NonFinite(_))));
    assert_eq!(solver.solve(&zeros, &one_free).unwrap(), x);
    assert_eq!(solver.factorizations(), 2);
    assert!(matches!(PinnedCholesky::new(Csr::zero((3, 4))), Err(SolveError::DimensionMismatch(_))));
}
