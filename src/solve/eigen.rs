//! Smallest eigenpairs of the generalized problem A x = σ M x (A symmetric
//! positive semi-definite, M diagonal positive), optionally M-orthogonal to
//! given vectors, by the locally optimal block preconditioned conjugate
//! gradient method (LOBPCG) preconditioned by IC(0) of A + shift·M.
//!
//! References: Knyazev, *Toward the optimal preconditioned eigensolver:
//! LOBPCG*, SIAM J. Sci. Comput. 23(2), 2001; Hetmaniuk & Lehoucq, *Basis
//! selection in LOBPCG*, J. Comput. Phys. 218, 2006 (we M-orthonormalize the
//! whole trial basis [X, W, P] every step, dropping dependent directions).
//!
//! Commentary: the block carries a few more vectors than requested, which
//! keeps convergence fast when eigenvalues cluster (symmetric meshes, and
//! the paired eigenvalues of the real form of complex operators such as the
//! vector Laplacian).

use super::{IncompleteCholesky, Preconditioner};
use crate::error::SolveError;
use crate::sparse::{as_complex, as_complex_mut, diagonal, diagonal_of, exact_hermitian_lower, hermitian_spmv, spmv, ComplexCsr, Csr};
use nalgebra::{DMatrix, SymmetricEigen};

/// Options of [`smallest_eigenpairs`].
#[derive(Debug, Clone, PartialEq)]
pub struct EigenOptions {
    /// Shift s ≥ 0 of the preconditioner's matrix A + s M; `None` picks
    /// 10⁻⁶ · max_i A_ii / M_ii.
    pub shift: Option<f64>,
    /// Stop when every wanted ‖A x − σ M x‖_{M⁻¹} ≤ tolerance · max(σ, σ₀)
    /// (‖x‖_M = 1), where σ₀ = mean_i A_ii / Σ_i M_ii is a unit of the
    /// spectrum that scales with the problem (about 1/area for a Laplacian
    /// with lumped mass), so that the test means the same in metres and in
    /// millimetres. Default 1e-8.
    pub tolerance: f64,
    /// Iteration cap. Default 1000.
    pub max_iterations: usize,
    /// Extra block vectors beyond the requested count. Default 4.
    pub extra_vectors: usize,
    /// Also stop when the sum of the wanted Ritz values (the energy) changed
    /// by at most this much, relative to max(sum, σ₀), in each of the last
    /// four iterations and the largest eigen-residual did not grow in the
    /// last one: for callers content with any vector of (nearly) the bottom
    /// eigenspace, such as the smoothest direction field, whose eigenvector
    /// residual stalls on clustered spectra while the energy has long
    /// converged. The residual condition keeps the solve from stopping on a
    /// plateau, a higher member of a cluster where the energy rests before
    /// the lower members' components grow (and with them the residual).
    /// `None` (the default) stops on the residual only.
    pub energy_tolerance: Option<f64>,
}

impl Default for EigenOptions {
    fn default() -> Self {
        Self { shift: None, tolerance: 1e-8, max_iterations: 1000, extra_vectors: 4, energy_tolerance: None }
    }
}

/// Eigenpairs found: values ascending, vectors M-orthonormal.
#[derive(Debug, Clone, PartialEq)]
pub struct Eigenpairs {
    /// σ₁ ≤ σ₂ ≤ …
    pub values: Vec<f64>,
    /// x_k with x_jᵗ M x_k = δ_jk.
    pub vectors: Vec<Vec<f64>>,
    /// LOBPCG iterations done.
    pub iterations: usize,
}

/// Iterations over which the energy must have settled ([`EnergyTest`]).
const SETTLED_ITERATIONS: usize = 4;

/// The energy stop of [`EigenOptions::energy_tolerance`].
///
/// Commentary: where the lowest eigenvalues cluster (near-symmetric meshes),
/// a one-vector (or small-block) iteration first converges towards a higher
/// member of the cluster: the energy settles on a plateau while the lower
/// members' components are still tiny, and then falls again as they grow,
/// the eigen-residual rising as it does. A plateau's energy can lie 10⁻⁵ to
/// 10⁻⁴ (relative) above the minimum. Settling over four iterations and a
/// residual that has stopped growing tell those plateaus from the bottom:
/// on spheres, tori, the shared meshes and a scan, from the solver's start
/// and from an edge-aligned one, the result lies within 10⁻⁶ of the fully
/// converged minimum (`tests/direction_fields.rs` holds three of them).
/// Three settled iterations were not enough from the edge-aligned start on
/// the quad knot (a plateau 9·10⁻⁵ above). It is a heuristic: no test on
/// one vector can tell a tight enough cluster from a single eigenvalue.
#[derive(Debug, Clone)]
pub(super) struct EnergyTest {
    limit: Option<f64>,
    previous_energy: f64,
    previous_residual: f64,
    settled: usize,
}

impl EnergyTest {
    pub(super) fn new(limit: Option<f64>) -> Self {
        Self { limit, previous_energy: f64::INFINITY, previous_residual: f64::INFINITY, settled: 0 }
    }

    /// Records one iteration's energy and (relative) eigen-residual; whether
    /// the energy has settled, relative to max(|energy|, `unit`).
    pub(super) fn settled(&mut self, energy: f64, residual: f64, unit: f64) -> bool {
        let Some(limit) = self.limit else { return false };
        let small_change = (self.previous_energy - energy).abs() <= limit * energy.abs().max(unit);
        self.settled = if small_change { self.settled + 1 } else { 0 };
        let residual_not_growing = residual <= self.previous_residual;
        (self.previous_energy, self.previous_residual) = (energy, residual);
        self.settled >= SETTLED_ITERATIONS && residual_not_growing
    }
}

fn m_dot(m: &[f64], a: &[f64], b: &[f64]) -> f64 {
    m.iter().zip(a).zip(b).map(|((m, a), b)| m * a * b).sum()
}

fn axpy(alpha: f64, x: &[f64], y: &mut [f64]) {
    y.iter_mut().zip(x).for_each(|(y, x)| *y += alpha * x);
}

/// Removes from `v` its M-components along the M-orthonormal `basis`.
fn m_project_out(m: &[f64], basis: &[Vec<f64>], v: &mut [f64]) {
    for b in basis {
        let c = m_dot(m, b, v);
        axpy(-c, b, v);
    }
}

/// M-orthonormalizes `candidates` against `fixed` (already M-orthonormal) and
/// each other, twice, dropping vectors that lose all but 10⁻¹⁰ of their norm.
fn m_orthonormal_basis(m: &[f64], fixed: &[Vec<f64>], candidates: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut basis: Vec<Vec<f64>> = Vec::with_capacity(candidates.len());
    for mut v in candidates {
        let before = m_dot(m, &v, &v).sqrt();
        if !(before > 0.0) {
            continue;
        }
        for _ in 0..2 {
            m_project_out(m, fixed, &mut v);
            m_project_out(m, &basis, &mut v);
        }
        let after = m_dot(m, &v, &v).sqrt();
        if after > 1e-10 * before {
            v.iter_mut().for_each(|x| *x /= after);
            basis.push(v);
        }
    }
    basis
}

/// How A multiplies a vector: as stored, or, when A is exactly the real form
/// of a Hermitian matrix (the vector Laplacian), by the lower triangle of its
/// complex form on interleaved (re, im) vectors, a quarter of the entries
/// and indices.
enum Product<'a> {
    Real(&'a Csr),
    Hermitian(ComplexCsr),
}

impl<'a> Product<'a> {
    fn of(a: &'a Csr) -> Self {
        exact_hermitian_lower(a).map_or(Product::Real(a), Product::Hermitian)
    }

    fn apply(&self, x: &[f64], y: &mut [f64]) {
        match self {
            Product::Real(a) => spmv(a, x, y),
            Product::Hermitian(lower) => hermitian_spmv(lower, as_complex(x), as_complex_mut(y)),
        }
    }
}

/// Rayleigh–Ritz on an M-orthonormal `basis`: the eigen-decomposition of
/// Bᵗ A B, its columns ordered by ascending eigenvalue, and A B (whose
/// combinations give A times each Ritz vector without another product).
fn rayleigh_ritz(a: &Product<'_>, basis: &[Vec<f64>]) -> (SymmetricEigen<f64, nalgebra::Dyn>, Vec<usize>, Vec<Vec<f64>>) {
    let dim = basis.len();
    let a_basis: Vec<Vec<f64>> = basis
        .iter()
        .map(|v| {
            let mut out = vec![0.0; v.len()];
            a.apply(v, &mut out);
            out
        })
        .collect();
    let h = DMatrix::from_fn(dim, dim, |i, j| basis[i].iter().zip(&a_basis[j]).map(|(a, b)| a * b).sum::<f64>());
    let eig = SymmetricEigen::new((&h + h.transpose()) * 0.5);
    let mut order: Vec<usize> = (0..dim).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    (eig, order, a_basis)
}

/// σ₀ = mean_i A_ii / Σ_i M_ii: the floor of the relative eigen-residual
/// test, with the units of the eigenvalues (1 when that is not positive and finite).
fn spectrum_unit(diag: &[f64], mass: &[f64]) -> f64 {
    let unit = diag.iter().sum::<f64>() / diag.len().max(1) as f64 / mass.iter().sum::<f64>();
    if unit > 0.0 && unit.is_finite() {
        unit
    } else {
        1.0
    }
}

/// Ritz vector `column` of [`rayleigh_ritz`], summed over the basis vectors from index `from` on.
fn ritz_vector(basis: &[Vec<f64>], eig: &SymmetricEigen<f64, nalgebra::Dyn>, column: usize, from: usize) -> Vec<f64> {
    let mut out = vec![0.0; basis.first().map_or(0, Vec::len)];
    for (j, v) in basis.iter().enumerate().skip(from) {
        axpy(eig.eigenvectors[(j, column)], v, &mut out);
    }
    out
}

/// The `count` smallest eigenpairs of A x = σ M x with x M-orthogonal to
/// every vector of `orthogonal_to` (e.g. the constants for a Laplacian).
pub fn smallest_eigenpairs(
    a: &Csr,
    mass: &[f64],
    count: usize,
    orthogonal_to: &[Vec<f64>],
    options: &EigenOptions,
) -> Result<Eigenpairs, SolveError> {
    smallest_eigenpairs_with(a, mass, count, orthogonal_to, options, None)
}

/// [`smallest_eigenpairs`] with a given preconditioner, an approximate
/// inverse of A + shift·M (e.g. a multigrid hierarchy kept for other
/// solves); `None` builds IC(0) of A + shift·M.
pub fn smallest_eigenpairs_with(
    a: &Csr,
    mass: &[f64],
    count: usize,
    orthogonal_to: &[Vec<f64>],
    options: &EigenOptions,
    preconditioner: Option<&dyn Preconditioner>,
) -> Result<Eigenpairs, SolveError> {
    let n = a.rows();
    if a.cols() != n || mass.len() != n {
        return Err(SolveError::DimensionMismatch(format!("A is {}x{} and M has {} entries", n, a.cols(), mass.len())));
    }
    if mass.iter().any(|m| !(*m > 0.0 && m.is_finite())) {
        return Err(SolveError::NonFinite("mass matrix (entries must be positive)"));
    }
    if a.data().iter().any(|v| !v.is_finite()) {
        return Err(SolveError::NonFinite("matrix"));
    }
    if count == 0 || count + orthogonal_to.len() > n {
        return Err(SolveError::DimensionMismatch(format!(
            "cannot find {count} eigenpairs of a {n}x{n} problem orthogonal to {} vectors",
            orthogonal_to.len()
        )));
    }
    let fixed = m_orthonormal_basis(mass, &[], orthogonal_to.to_vec());
    let diag = diagonal_of(a);
    let shift = options.shift.unwrap_or_else(|| 1e-6 * diag.iter().zip(mass).map(|(d, m)| d / m).fold(0.0, f64::max));
    let unit = spectrum_unit(&diag, mass);
    let built;
    let preconditioner: &dyn Preconditioner = match preconditioner {
        Some(p) => p,
        None => {
            built = IncompleteCholesky::new(&(a + &(&diagonal(mass) * shift)))?;
            &built
        }
    };
    let block = (count + options.extra_vectors).min(n - fixed.len());
    // Deterministic, well-spread start vectors.
    let start: Vec<Vec<f64>> =
        (0..block).map(|k| (0..n).map(|i| (((i + 1) * (2 * k + 3)) as f64 * 0.618_033_988_749_895).fract() - 0.5).collect()).collect();
    let mut x = m_orthonormal_basis(mass, &fixed, start);
    let product = Product::of(a);
    // A x_k for the current block, combined from Rayleigh–Ritz's A B.
    let mut ax: Vec<Vec<f64>> = Vec::new();
    let mut p: Vec<Vec<f64>> = Vec::new();
    let mut values = vec![0.0; x.len()];
    let mut worst = f64::INFINITY;
    let mut energy_test = EnergyTest::new(options.energy_tolerance);

    for iteration in 0..=options.max_iterations {
        // Rayleigh–Ritz on span [X, W, P].
        let w: Vec<Vec<f64>> = if iteration == 0 {
            Vec::new()
        } else {
            x.iter()
                .zip(&ax)
                .zip(&values)
                .map(|((xk, axk), &theta)| {
                    let r: Vec<f64> = axk.iter().zip(xk).zip(mass).map(|((ax, x), m)| ax - theta * m * x).collect();
                    let mut z = vec![0.0; n];
                    preconditioner.apply(&r, &mut z);
                    z
                })
                .collect()
        };
        let basis = m_orthonormal_basis(mass, &fixed, x.iter().cloned().chain(w).chain(p.iter().cloned()).collect());
        let dim = basis.len();
        let (eig, mut order, a_basis) = rayleigh_ritz(&product, &basis);
        order.truncate(block.min(dim));
        let x_len = x.len().min(dim);
        let new_x: Vec<Vec<f64>> = order.iter().map(|&c| ritz_vector(&basis, &eig, c, 0)).collect();
        ax = order.iter().map(|&c| ritz_vector(&a_basis, &eig, c, 0)).collect();
        // P: the part of the new X outside the old X's span (locally optimal direction).
        p = if iteration == 0 { Vec::new() } else { order.iter().map(|&c| ritz_vector(&basis, &eig, c, x_len)).collect() };
        x = new_x;
        values = order.iter().map(|&c| eig.eigenvalues[c]).collect();
        // Residuals of the wanted pairs.
        worst = 0.0;
        for k in 0..count.min(x.len()) {
            let r: f64 = ax[k].iter().zip(&x[k]).zip(mass).map(|((ax, x), m)| (ax - values[k] * m * x).powi(2) / m).sum::<f64>().sqrt();
            worst = worst.max(r / values[k].abs().max(unit));
        }
        let energy: f64 = values.iter().take(count).sum();
        let settled = energy_test.settled(energy, worst, unit);
        if (worst <= options.tolerance || settled) && x.len() >= count {
            x.truncate(count);
            values.truncate(count);
            return Ok(Eigenpairs { values, vectors: x, iterations: iteration });
        }
    }
    Err(SolveError::EigenNotConverged { iterations: options.max_iterations, residual: worst, tolerance: options.tolerance })
}

/// What [`inverse_subspace_iteration`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct InverseIteration {
    /// The eigenpairs (values ascending, vectors B-orthonormal); `iterations`
    /// counts the block iterations.
    pub pairs: Eigenpairs,
    /// CG iterations summed over every solve.
    pub linear_iterations: usize,
}

/// The `count` smallest eigenpairs of A x = σ B x with B diagonal and only
/// positive *semi*-definite (e.g. supported on boundary vertices, where
/// LOBPCG's B-orthonormal bases do not exist), x B-orthogonal to
/// `orthogonal_to`, by inverse subspace iteration with Rayleigh–Ritz:
/// Y = A⁻¹ B X (one prepared, warm-started PCG solve per block vector),
/// then X from the smallest Ritz pairs of (Yᵗ A Y, Yᵗ B Y).
///
/// `start` holds the initial block (at least `count` vectors; a few more
/// speed convergence to (σ_count / σ_block)^k). When A is singular, `fixed`
/// pins entries to zero in every solve so that the pinned system is
/// definite (e.g. one vertex for translations); the iteration is exact when
/// the pinned entries remove exactly A's kernel and B X ⊥ that kernel.
/// Converged when every wanted ‖A x − σ B x‖ ≤ tolerance · ‖A‖∞ ‖x‖ (a
/// scale that stays meaningful for σ = 0).
#[allow(clippy::too_many_arguments)]
pub fn inverse_subspace_iteration(
    solver: &mut super::PreparedSolver,
    b: &[f64],
    start: Vec<Vec<f64>>,
    count: usize,
    orthogonal_to: &[Vec<f64>],
    fixed: Option<&[Option<f64>]>,
    pcg: &super::PcgOptions,
    options: &EigenOptions,
) -> Result<InverseIteration, SolveError> {
    let mut operator = IterativeInverse { solver, fixed, pcg };
    inverse_iteration_with(&mut operator, b, start, count, orthogonal_to, options)
}

/// [`inverse_subspace_iteration`] with a sparse Cholesky factor of the
/// (positive definite) A: each solve is exact, so the iteration converges at
/// the full rate (σ_count / σ_block)^k, and `linear_iterations` stays 0.
pub fn factored_inverse_subspace_iteration(
    a: &crate::sparse::Csr,
    factor: &super::SparseCholesky,
    b: &[f64],
    start: Vec<Vec<f64>>,
    count: usize,
    orthogonal_to: &[Vec<f64>],
    options: &EigenOptions,
) -> Result<InverseIteration, SolveError> {
    if factor.rows() != a.rows() {
        return Err(SolveError::DimensionMismatch(format!("the factor has {} rows, the matrix {}", factor.rows(), a.rows())));
    }
    inverse_iteration_with(&mut FactoredInverse { a, factor }, b, start, count, orthogonal_to, options)
}

/// A and the application of A⁻¹ that inverse subspace iteration uses.
trait Inverse {
    fn matrix(&self) -> &crate::sparse::Csr;
    /// A⁻¹ rhs and the CG iterations it took; (x, σ) is the current Ritz pair, for warm starts.
    fn solve(&mut self, rhs: &[f64], x: &[f64], sigma: f64) -> Result<(Vec<f64>, usize), SolveError>;
}

/// A prepared, warm-started PCG solve per application.
struct IterativeInverse<'a> {
    solver: &'a mut super::PreparedSolver,
    fixed: Option<&'a [Option<f64>]>,
    pcg: &'a super::PcgOptions,
}

impl Inverse for IterativeInverse<'_> {
    fn matrix(&self) -> &crate::sparse::Csr {
        self.solver.matrix()
    }

    /// Warm-started at x / σ (exact for converged pairs).
    fn solve(&mut self, rhs: &[f64], x: &[f64], sigma: f64) -> Result<(Vec<f64>, usize), SolveError> {
        let guess: Vec<f64> = if sigma > 0.0 { x.iter().map(|x| x / sigma).collect() } else { vec![0.0; x.len()] };
        let request = super::PreparedSolve { fixed: self.fixed, initial_guess: Some(&guess), ..Default::default() };
        self.solver.solve_with(rhs, self.pcg, request).map(|s| (s.x, s.iterations))
    }
}

/// Forward and backward substitution with a factor of A.
struct FactoredInverse<'a> {
    a: &'a crate::sparse::Csr,
    factor: &'a super::SparseCholesky,
}

impl Inverse for FactoredInverse<'_> {
    fn matrix(&self) -> &crate::sparse::Csr {
        self.a
    }

    fn solve(&mut self, rhs: &[f64], _: &[f64], _: f64) -> Result<(Vec<f64>, usize), SolveError> {
        self.factor.solve(rhs).map(|x| (x, 0))
    }
}

/// The iteration itself, for either way of applying A⁻¹.
fn inverse_iteration_with(
    operator: &mut impl Inverse,
    b: &[f64],
    start: Vec<Vec<f64>>,
    count: usize,
    orthogonal_to: &[Vec<f64>],
    options: &EigenOptions,
) -> Result<InverseIteration, SolveError> {
    let n = operator.matrix().rows();
    if b.len() != n || start.iter().any(|v| v.len() != n) || orthogonal_to.iter().any(|v| v.len() != n) {
        return Err(SolveError::DimensionMismatch(format!("vectors must have length {n}")));
    }
    if b.iter().any(|m| !(*m >= 0.0 && m.is_finite())) {
        return Err(SolveError::NonFinite("B (entries must be non-negative)"));
    }
    let constraints = m_orthonormal_basis(b, &[], orthogonal_to.to_vec());
    let mut x = m_orthonormal_basis(b, &constraints, start);
    if x.len() < count {
        return Err(SolveError::DimensionMismatch(format!(
            "the start block spans {} B-independent directions, {count} are wanted",
            x.len()
        )));
    }
    let mut values: Vec<f64> = vec![0.0; x.len()];
    let mut linear_iterations = 0;
    let mut worst = f64::INFINITY;
    let a_norm = operator.matrix().outer_iterator().map(|row| row.iter().map(|(_, v)| v.abs()).sum::<f64>()).fold(0.0, f64::max);
    for iteration in 0..=options.max_iterations {
        let mut y = Vec::with_capacity(x.len());
        for (xk, &sigma) in x.iter().zip(&values) {
            let rhs: Vec<f64> = xk.iter().zip(b).map(|(x, b)| x * b).collect();
            let (solution, iterations) = operator.solve(&rhs, xk, sigma)?;
            linear_iterations += iterations;
            y.push(solution);
        }
        // Rayleigh–Ritz on span Y, B-orthonormalized.
        let basis = m_orthonormal_basis(b, &constraints, y);
        let (eig, order, a_basis) = rayleigh_ritz(&Product::Real(operator.matrix()), &basis);
        x = order.iter().map(|&c| ritz_vector(&basis, &eig, c, 0)).collect();
        values = order.iter().map(|&c| eig.eigenvalues[c]).collect();
        worst = 0.0;
        for k in 0..count.min(x.len()) {
            let ax = ritz_vector(&a_basis, &eig, order[k], 0);
            let scale = a_norm * x[k].iter().map(|v| v * v).sum::<f64>().sqrt();
            let r: f64 = ax.iter().zip(&x[k]).zip(b).map(|((ax, x), b)| (ax - values[k] * b * x).powi(2)).sum::<f64>().sqrt();
            worst = worst.max(if scale > 0.0 { r / scale } else { r });
        }
        if worst <= options.tolerance && x.len() >= count {
            x.truncate(count);
            values.truncate(count);
            return Ok(InverseIteration { pairs: Eigenpairs { values, vectors: x, iterations: iteration + 1 }, linear_iterations });
        }
    }
    Err(SolveError::EigenNotConverged { iterations: options.max_iterations, residual: worst, tolerance: options.tolerance })
}

#[cfg(test)]
mod tests {
    use super::EnergyTest;

    /// Feeds (energy, residual) pairs and returns the 1-based iteration at which the test stops.
    fn stop(sequence: &[(f64, f64)]) -> Option<usize> {
        let mut test = EnergyTest::new(Some(1e-8));
        sequence.iter().position(|&(energy, residual)| test.settled(energy, residual, 1.0)).map(|k| k + 1)
    }

    /// The energy rests on a plateau while the residual turns and grows:
    /// not settled. The same energies with a falling residual are.
    #[test]
    fn a_plateau_whose_residual_grows_is_not_settled() {
        let e = 4.0007;
        let plateau = [(4.1, 1e-1), (e, 1e-2), (e - 1e-9, 4e-3), (e - 2e-9, 3e-3), (e - 3e-9, 2e-3), (e - 4e-9, 7e-3), (e - 5e-9, 2e-2)];
        assert_eq!(stop(&plateau), None);
        let falling: Vec<(f64, f64)> = plateau.iter().enumerate().map(|(k, &(e, _))| (e, 10f64.powi(-(k as i32) - 1))).collect();
        assert_eq!(stop(&falling), Some(6));
    }

    /// Three settled iterations are not enough; a change above the limit restarts the count.
    #[test]
    fn four_settled_iterations_are_needed() {
        let e = 2.0;
        assert_eq!(stop(&[(e + 1.0, 1.0), (e, 0.5), (e, 0.4), (e, 0.3), (e, 0.2)]), None);
        assert_eq!(stop(&[(e + 1.0, 1.0), (e, 0.5), (e, 0.4), (e, 0.3), (e, 0.2), (e, 0.1)]), Some(6));
        let restarted =
            [(e + 1.0, 1.0), (e, 0.5), (e, 0.4), (e, 0.3), (e - 1e-6, 0.2), (e - 1e-6, 0.1), (e - 1e-6, 0.05), (e - 1e-6, 0.02)];
        assert_eq!(stop(&restarted), None);
        assert_eq!(stop(&[(e, 1.0), (e, 0.5), (e, 0.4), (e, 0.3), (e, 0.2)]), Some(5));
        // Without a limit it never stops.
        let mut off = EnergyTest::new(None);
        assert!((0..10).all(|_| !off.settled(e, 0.1, 1.0)));
    }
}
