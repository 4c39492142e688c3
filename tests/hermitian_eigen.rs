//! The complex LOBPCG of the smoothest field: the same smallest eigenpair as
//! the real block solver on the real form, a true eigenvector of the real
//! matrix, and clear errors for bad input.

use polyddg::solve::{smallest_eigenpairs, smallest_hermitian_eigenpair, Amg, AmgOptions, EigenOptions};
use polyddg::sparse::{diagonal, exact_hermitian_lower, mul_vec, ComplexCsr};
use polyddg::vector::{vector_laplacian, Connection};
use polyddg::{dec, generate, Csr, SolveError};

/// A noisy scan-like quad mesh with a hole: its 4-direction vector
/// Laplacian (real form), lumped vertex areas, the real form's mass (each
/// area twice) and the complex lower triangle.
struct Problem {
    l: Csr,
    areas: Vec<f64>,
    mass: Vec<f64>,
    lower: ComplexCsr,
}

fn problem() -> Problem {
    let mesh = generate::scan_like(&generate::cube_sphere(8));
    let connection = Connection::levi_civita(&mesh).unwrap();
    let l = vector_laplacian(&mesh, &connection, 1.0, 4).unwrap();
    let areas = dec::vertex_areas(&mesh);
    let mass = areas.iter().flat_map(|&a| [a, a]).collect();
    let lower = exact_hermitian_lower(&l).expect("the vector Laplacian is the real form of a Hermitian matrix");
    Problem { l, areas, mass, lower }
}

impl Problem {
    /// The multigrid of L + shift · M.
    fn multigrid(&self, shift: f64) -> Amg {
        Amg::new(&(&self.l + &(&diagonal(&self.mass) * shift)), &AmgOptions::vector()).unwrap()
    }

    /// σ₁ of the real form by the real block solver, converged far below any test's tolerance.
    fn converged_minimum(&self) -> f64 {
        let strict = EigenOptions { tolerance: 1e-10, max_iterations: 5000, ..EigenOptions::default() };
        smallest_eigenpairs(&self.l, &self.mass, 1, &[], &strict).unwrap().values[0]
    }
}

#[test]
fn the_complex_solver_finds_the_real_forms_smallest_eigenpair() {
    let problem = problem();
    let Problem { l, areas, mass, lower } = &problem;
    let reference = problem.converged_minimum();
    let amg = problem.multigrid(1e-6 * reference);
    let options = EigenOptions { tolerance: 1e-9, ..EigenOptions::default() };
    let pair = smallest_hermitian_eigenpair(lower, areas, &options, &amg).unwrap();
    eprintln!("σ = {:.15} in {} iterations, reference {reference:.15}", pair.value, pair.iterations);
    assert!((pair.value - reference).abs() <= 1e-10 * reference, "σ = {} against {reference}", pair.value);
    // An eigenvector of the real matrix, measured here, not by the solver.
    let x = &pair.vector;
    let norm: f64 = x.iter().zip(mass).map(|(x, m)| m * x * x).sum();
    assert!((norm - 1.0).abs() < 1e-12, "xᴴ M x = {norm}");
    let lx = mul_vec(l, x);
    let quotient: f64 = x.iter().zip(&lx).map(|(a, b)| a * b).sum();
    assert!((quotient - reference).abs() <= 1e-10 * reference, "Rayleigh quotient {quotient} against {reference}");
    let residual: f64 = lx.iter().zip(x).zip(mass).map(|((lx, x), m)| (lx - reference * m * x).powi(2) / m).sum::<f64>().sqrt();
    assert!(residual <= 1e-8 * reference, "‖L x − σ M x‖ = {residual:e}, σ = {reference}");
    // Measured: 43 iterations (50 from a generic start, without the multigrid's coarse modes).
    assert!(pair.iterations <= 60, "{} iterations", pair.iterations);
}

#[test]
fn the_energy_stop_lands_within_its_tolerance_of_the_minimum() {
    let problem = problem();
    let Problem { l, areas, lower, .. } = &problem;
    let reference = problem.converged_minimum();
    let amg = problem.multigrid(1e-6 * reference);
    let loose = EigenOptions { tolerance: 1e-5, energy_tolerance: Some(1e-8), ..EigenOptions::default() };
    let pair = smallest_hermitian_eigenpair(lower, areas, &loose, &amg).unwrap();
    let lx = mul_vec(l, &pair.vector);
    let energy: f64 = pair.vector.iter().zip(&lx).map(|(a, b)| a * b).sum();
    eprintln!("energy {energy:.15} in {} iterations, minimum {reference:.15}", pair.iterations);
    assert!(energy >= reference * (1.0 - 1e-12), "below the minimum: {energy} < {reference}");
    // Measured: 1.4e-10 relative, in 25 iterations.
    assert!(energy - reference <= 3e-10 * reference, "energy {energy} against the minimum {reference}");
}

#[test]
fn bad_input_is_refused_by_name() {
    let problem = problem();
    let Problem { areas, lower, .. } = &problem;
    let amg = problem.multigrid(1e-3);
    let options = EigenOptions::default();
    let short = &areas[1..];
    assert!(matches!(smallest_hermitian_eigenpair(lower, short, &options, &amg), Err(SolveError::DimensionMismatch(_))));
    let mut zero = areas.to_vec();
    zero[3] = 0.0;
    assert!(matches!(smallest_hermitian_eigenpair(lower, &zero, &options, &amg), Err(SolveError::NonFinite(_))));
    let mut broken = lower.clone();
    broken.data_mut()[5].re = f64::NAN;
    assert!(matches!(smallest_hermitian_eigenpair(&broken, areas, &options, &amg), Err(SolveError::NonFinite(_))));
    let capped = EigenOptions { tolerance: 1e-14, max_iterations: 3, ..EigenOptions::default() };
    assert!(matches!(smallest_hermitian_eigenpair(lower, areas, &capped, &amg), Err(SolveError::EigenNotConverged { iterations: 3, .. })));
}

/// A "preconditioner" that returns one fixed vector: from the second step
/// on, its direction is already in the search space, the Gram matrix of
/// the trial basis is singular and the step M-orthonormalizes explicitly,
/// dropping it. The iteration is stuck in a plane: without the energy stop
/// it ends in a clear non-convergence error with a finite residual; with
/// it, it returns the plane's best vector, whose Rayleigh quotient is the
/// value reported and lies above σ₁.
struct FixedDirection;

impl polyddg::solve::Preconditioner for FixedDirection {
    fn apply(&self, _r: &[f64], z: &mut [f64]) {
        z.iter_mut().enumerate().for_each(|(i, z)| *z = 1.0 + (i % 3) as f64);
    }
}

#[test]
fn a_search_direction_that_repeats_is_dropped_cleanly() {
    let problem = problem();
    let Problem { l, areas, mass, lower } = &problem;
    let options = EigenOptions { tolerance: 1e-9, max_iterations: 40, ..EigenOptions::default() };
    match smallest_hermitian_eigenpair(lower, areas, &options, &FixedDirection) {
        Err(SolveError::EigenNotConverged { iterations, residual, .. }) => {
            assert_eq!(iterations, 40);
            assert!(residual.is_finite() && residual > 1e-9, "residual {residual}");
        }
        other => panic!("expected non-convergence, got {other:?}"),
    }
    let settled = EigenOptions { energy_tolerance: Some(1e-8), ..options };
    let pair = smallest_hermitian_eigenpair(lower, areas, &settled, &FixedDirection).unwrap();
    let x = &pair.vector;
    let norm: f64 = x.iter().zip(mass).map(|(x, m)| m * x * x).sum();
    let quotient: f64 = x.iter().zip(&mul_vec(l, x)).map(|(a, b)| a * b).sum::<f64>() / norm;
    let reference = problem.converged_minimum();
    eprintln!("stuck: σ = {:.6e} in {} iterations, quotient {quotient:.6e}, reference {reference:.6e}", pair.value, pair.iterations);
    assert!((quotient - pair.value).abs() <= 1e-10 * pair.value, "value {} but Rayleigh quotient {quotient}", pair.value);
    assert!((norm - 1.0).abs() < 1e-10, "xᴴ M x = {norm}");
    assert!(pair.value > reference);
}

/// A preconditioner of one's own may offer start vectors that do not fit:
/// of another length, or not finite. They are left out, and the iteration
/// is the one from the good modes alone.
struct OddModes(Amg);

impl polyddg::solve::Preconditioner for OddModes {
    fn apply(&self, r: &[f64], z: &mut [f64]) {
        self.0.apply(r, z);
    }

    fn eigen_start(&self, mass: &[f64], count: usize) -> Vec<Vec<f64>> {
        let mut modes = self.0.eigen_start(mass, count);
        let n = modes.first().map_or(0, Vec::len);
        modes.insert(0, vec![1.0; n + 2]);
        modes.push(vec![f64::NAN; n]);
        modes
    }
}

#[test]
fn start_vectors_that_do_not_fit_are_left_out() {
    let problem = problem();
    let amg = problem.multigrid(1e-6 * problem.converged_minimum());
    let options = EigenOptions { tolerance: 1e-9, ..EigenOptions::default() };
    let plain = smallest_hermitian_eigenpair(&problem.lower, &problem.areas, &options, &amg).unwrap();
    let odd = smallest_hermitian_eigenpair(&problem.lower, &problem.areas, &options, &OddModes(amg)).unwrap();
    assert_eq!((odd.value, odd.iterations), (plain.value, plain.iterations));
}
