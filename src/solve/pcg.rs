//! Preconditioned conjugate gradient for symmetric positive (semi-)definite
//! CSR systems.
//!
//! References: Hestenes & Stiefel 1952; Saad, *Iterative Methods for Sparse
//! Linear Systems*, Alg. 9.1. For a singular system whose kernel is the
//! constant vector (the Laplacian of a closed connected mesh), the right-hand
//! side and every preconditioned residual are projected to zero mean, so CG
//! runs in the range of A and returns the zero-mean solution.

use super::precond::{zero_fixed, Preconditioner};
use crate::error::SolveError;
use crate::sparse::{spmv, Csr};

/// Options of [`pcg`].
#[derive(Debug, Clone, PartialEq)]
pub struct PcgOptions {
    /// Stop when |r| ≤ tolerance · |b| (relative residual). Default 1e-10.
    pub tolerance: f64,
    /// Or when |r| ≤ absolute_tolerance. Default 0.
    pub absolute_tolerance: f64,
    /// Iteration cap. Default: max(1000, 10 · n) — enough for any well-posed
    /// mesh system with a reasonable preconditioner.
    pub max_iterations: Option<usize>,
    /// Treat the constant vector as the kernel of A (closed-mesh Laplacians).
    pub constant_nullspace: bool,
}

impl Default for PcgOptions {
    fn default() -> Self {
        Self { tolerance: 1e-10, absolute_tolerance: 0.0, max_iterations: None, constant_nullspace: false }
    }
}

/// The result of a converged solve.
#[derive(Debug, Clone, PartialEq)]
pub struct PcgSolution {
    /// The solution x.
    pub x: Vec<f64>,
    /// Iterations taken.
    pub iterations: usize,
    /// Final relative residual ‖b − A x‖ / ‖b‖, recomputed from x (over the
    /// free entries, against b_F − A_FB x_B, when entries are fixed).
    pub residual: f64,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Subtracts the mean of `v` from it and returns that mean.
fn remove_mean(v: &mut [f64]) -> f64 {
    let mean = v.iter().sum::<f64>() / v.len().max(1) as f64;
    v.iter_mut().for_each(|x| *x -= mean);
    mean
}

/// Most stored entries a row may have for the solvers: their setup and
/// iterations cost O(entries) per row and more (multigrid aggregation walks
/// neighbourhoods, IC(0) on dense rows is a dense factorization), so a
/// nearly dense system (one polygon with thousands of vertices) would take
/// minutes instead of failing.
pub const MAX_ROW_ENTRIES: usize = 256;

/// Fails with [`SolveError::DenseRow`] when a row of `a` has more than
/// [`MAX_ROW_ENTRIES`] entries.
pub fn check_row_lengths(a: &Csr) -> Result<(), SolveError> {
    check_lengths(&a.proper_indptr(), 1)
}

/// [`check_row_lengths`] of the real form ([`crate::sparse::real_form`]) of
/// a complex matrix, without forming it: complex row i is real rows 2i and
/// 2i + 1, each with two real entries per complex one.
pub(crate) fn check_complex_row_lengths(a: &crate::sparse::ComplexCsr) -> Result<(), SolveError> {
    check_lengths(&a.proper_indptr(), 2)
}

/// The first row of `indptr` whose entries, each `reals` real entries in
/// `reals` real rows, exceed [`MAX_ROW_ENTRIES`], as an error on the first
/// of those real rows.
fn check_lengths(indptr: &[u32], reals: usize) -> Result<(), SolveError> {
    let rows = indptr.len().saturating_sub(1);
    match (0..rows).map(|i| (i, reals * (indptr[i + 1] - indptr[i]) as usize)).find(|&(_, k)| k > MAX_ROW_ENTRIES) {
        Some((row, entries)) => Err(SolveError::DenseRow { row: reals * row, entries, limit: MAX_ROW_ENTRIES }),
        None => Ok(()),
    }
}

/// Checks that `a` is square, finite, sparse enough ([`check_row_lengths`])
/// and sized like `b`.
pub fn check_system(a: &Csr, b: &[f64]) -> Result<(), SolveError> {
    if a.rows() != a.cols() {
        return Err(SolveError::DimensionMismatch(format!("the matrix is {}x{}, not square", a.rows(), a.cols())));
    }
    if b.len() != a.rows() {
        return Err(SolveError::DimensionMismatch(format!(
            "the matrix has {} rows but the right-hand side has length {}",
            a.rows(),
            b.len()
        )));
    }
    if a.data().iter().any(|v| !v.is_finite()) {
        return Err(SolveError::NonFinite("matrix"));
    }
    if b.iter().any(|v| !v.is_finite()) {
        return Err(SolveError::NonFinite("right-hand side"));
    }
    check_row_lengths(a)
}

/// Relative tolerance of [`check_symmetric`]: |a_ij − a_ji| ≤ 1e-12 · max(|a_ij|, |a_ji|).
pub const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// Checks that `a` is symmetric to a relative [`SYMMETRY_TOLERANCE`] (one pass
/// over A and its transpose). The error names the first mismatching entry;
/// when one of its two rows holds nothing but its diagonal while its column
/// does (rows replaced by identity rows, the usual way of writing a Dirichlet
/// condition into a matrix), it says how to keep the system symmetric.
pub fn check_symmetric(a: &Csr) -> Result<(), SolveError> {
    let Some((row, col, value, transposed)) = crate::sparse::first_asymmetry(a, SYMMETRY_TOLERANCE) else { return Ok(()) };
    let only_diagonal = |i: usize| a.outer_view(i).is_some_and(|r| r.iter().all(|(j, &v)| j == i || v == 0.0));
    let replaced = [row, col].into_iter().find(|&i| only_diagonal(i));
    let hint = match replaced {
        Some(k) => format!(
            "; row {k} holds only its diagonal but column {k} does not, as when a Dirichlet condition replaces rows. \
             Keep the system symmetric: eliminate the fixed unknowns (move A_FB x_B to the right-hand side and drop their rows \
             and columns), or keep the matrix and pass them as `fixed` to a prepared solver"
        ),
        None => String::new(),
    };
    Err(SolveError::NotSymmetric { row, col, value, transposed, hint })
}

/// Progress of a running solve, passed to a [`PcgControl::monitor`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// Iterations done so far.
    pub iteration: usize,
    /// Current relative residual (the recurrence's value).
    pub residual: f64,
}

/// Optional controls of [`pcg_with`].
#[derive(Default)]
pub struct PcgControl<'a> {
    /// `fixed[i]` = true holds x_i at its initial value: CG then solves
    /// A_FF x_F = b_F − A_FB x_B over the free entries, with the
    /// preconditioner restricted to them (z = P_F M⁻¹ P_F r). This lets one
    /// preconditioner of the full matrix serve any set of constraints.
    pub fixed: Option<&'a [bool]>,
    /// Called every `monitor_every` iterations (and at the first); returning
    /// `false` stops the solve with [`SolveError::Cancelled`].
    pub monitor: Option<&'a mut dyn FnMut(Progress) -> bool>,
    /// Iterations between monitor calls (0 is treated as 1).
    pub monitor_every: usize,
    /// `Some(c)` declares that the preconditioner was built from A + diag(c)
    /// (c all zero: from A itself), with at most the fixed entries' rows and
    /// columns left out. CG then takes A p from the preconditioner's
    /// product B z ([`Preconditioner::apply_with_product`]): with p = z + β p′,
    /// A p = B z − c∘z + β A p′, and skips its own multiplication.
    pub product_correction: Option<&'a [f64]>,
}

impl std::fmt::Debug for PcgControl<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PcgControl")
            .field("fixed", &self.fixed.map(|m| m.iter().filter(|&&v| v).count()))
            .field("monitor", &self.monitor.is_some())
            .field("monitor_every", &self.monitor_every)
            .field("product_correction", &self.product_correction.is_some())
            .finish()
    }
}

/// Solves A x = b by preconditioned CG, starting from `x0` (zero if `None`).
///
/// ```
/// use polyddg::solve::{pcg, Jacobi, PcgOptions};
/// let a = polyddg::sparse::diagonal(&[2.0, 4.0]);
/// let sol = pcg(&a, &[2.0, 2.0], None, &Jacobi::new(&a), &PcgOptions::default()).unwrap();
/// assert!((sol.x[0] - 1.0).abs() < 1e-12 && (sol.x[1] - 0.5).abs() < 1e-12);
/// ```
pub fn pcg(
    a: &Csr,
    b: &[f64],
    x0: Option<&[f64]>,
    preconditioner: &dyn Preconditioner,
    options: &PcgOptions,
) -> Result<PcgSolution, SolveError> {
    pcg_with(a, b, x0, preconditioner, options, PcgControl::default())
}

/// [`pcg`] with fixed entries and a progress monitor (see [`PcgControl`]).
/// The relative residual is measured against the free part of
/// b − A x_B, x_B being the fixed values.
pub fn pcg_with(
    a: &Csr,
    b: &[f64],
    x0: Option<&[f64]>,
    preconditioner: &dyn Preconditioner,
    options: &PcgOptions,
    control: PcgControl<'_>,
) -> Result<PcgSolution, SolveError> {
    check_system(a, b)?;
    pcg_operator(&|x: &[f64], y: &mut [f64]| spmv(a, x, y), b, x0, preconditioner, options, control)
}

/// [`pcg_with`] on a symmetric operator y = A x given as a function (e.g. a
/// matrix in another storage), which the caller has validated: `b` is only
/// checked to be finite.
pub(crate) fn pcg_operator(
    a: &dyn Fn(&[f64], &mut [f64]),
    b: &[f64],
    x0: Option<&[f64]>,
    preconditioner: &dyn Preconditioner,
    options: &PcgOptions,
    control: PcgControl<'_>,
) -> Result<PcgSolution, SolveError> {
    if b.iter().any(|v| !v.is_finite()) {
        return Err(SolveError::NonFinite("right-hand side"));
    }
    let n = b.len();
    let PcgControl { fixed, mut monitor, monitor_every, product_correction: correction } = control;
    if correction.is_some_and(|c| c.len() != n) {
        return Err(SolveError::DimensionMismatch(format!(
            "a product correction of length {}, expected {n}",
            correction.map_or(0, <[f64]>::len)
        )));
    }
    if let Some(mask) = fixed {
        if mask.len() != n {
            return Err(SolveError::DimensionMismatch(format!("the fixed-entry mask has length {}, expected {n}", mask.len())));
        }
        if options.constant_nullspace && mask.iter().any(|&f| f) {
            return Err(SolveError::DimensionMismatch("a constant nullspace cannot be combined with fixed entries".into()));
        }
    }
    let monitor_every = monitor_every.max(1);
    let mut b = b.to_vec();
    if options.constant_nullspace {
        // A right-hand side that is constant up to round-off (e.g. x·a_v on
        // a piece lying in a plane x = c) projects to noise: that is zero.
        let before = dot(&b, &b).sqrt();
        remove_mean(&mut b);
        if dot(&b, &b).sqrt() <= 8.0 * f64::EPSILON * (n as f64).sqrt() * before {
            b.fill(0.0);
        }
    }
    let mut x = match x0 {
        Some(x0) if x0.len() != n => {
            return Err(SolveError::DimensionMismatch(format!("the initial guess has length {}, expected {n}", x0.len())))
        }
        Some(x0) if x0.iter().any(|v| !v.is_finite()) => return Err(SolveError::NonFinite("initial guess")),
        Some(x0) => x0.to_vec(),
        None => vec![0.0; n],
    };
    if options.constant_nullspace {
        remove_mean(&mut x);
    }
    let mut r = vec![0.0; n];
    // The effective right-hand side b_F − A_FB x_B sets the scale of the tolerance.
    if let Some(mask) = fixed {
        let boundary: Vec<f64> = x.iter().zip(mask).map(|(x, &f)| if f { *x } else { 0.0 }).collect();
        a(&boundary, &mut r);
        r.iter_mut().zip(&b).for_each(|(r, b)| *r = b - *r);
        zero_fixed(&mut r, mask);
    } else {
        r.copy_from_slice(&b);
    }
    let b_norm = dot(&r, &r).sqrt();
    // A zero (effective) right-hand side has the solution zero on the free
    // entries: return it instead of iterating towards a relative residual
    // that has no scale.
    if b_norm == 0.0 {
        let fixed_value = |i: usize| fixed.is_some_and(|mask| mask[i]);
        let x = (0..n).map(|i| if fixed_value(i) { x[i] } else { 0.0 }).collect();
        return Ok(PcgSolution { x, iterations: 0, residual: 0.0 });
    }
    let threshold = (options.tolerance * b_norm).max(options.absolute_tolerance);
    let max_iterations = options.max_iterations.unwrap_or((10 * n).max(1000));
    a(&x, &mut r);
    r.iter_mut().zip(&b).for_each(|(r, b)| *r = b - *r);
    if let Some(mask) = fixed {
        zero_fixed(&mut r, mask);
    }
    let relative = |norm: f64| norm / b_norm;
    // The residual recomputed from x: the recurrence's r drifts from b − A x
    // on ill-conditioned or inconsistent systems, and a solve must not report
    // a convergence it did not reach.
    let true_residual = |x: &[f64], work: &mut [f64]| -> f64 {
        a(x, work);
        let mut rr = 0.0;
        for i in 0..n {
            if !fixed.is_some_and(|mask| mask[i]) {
                let d = b[i] - work[i];
                rr += d * d;
            }
        }
        rr.sqrt()
    };
    let finish = |x: Vec<f64>, iterations: usize, claimed: f64, work: &mut [f64]| -> Result<PcgSolution, SolveError> {
        let actual = true_residual(&x, work);
        let allowed = 10.0 * threshold.max(f64::EPSILON * b_norm);
        if actual > allowed {
            return Err(SolveError::Inaccurate { actual: relative(actual), claimed, tolerance: options.tolerance });
        }
        Ok(PcgSolution { x, iterations, residual: relative(actual) })
    };
    let mut r_norm = dot(&r, &r).sqrt();
    if let Some(monitor) = monitor.as_mut() {
        if !monitor(Progress { iteration: 0, residual: relative(r_norm) }) {
            return Err(SolveError::Cancelled { iterations: 0, residual: relative(r_norm) });
        }
    }
    if r_norm <= threshold {
        let claimed = relative(r_norm);
        return finish(x, 0, claimed, &mut r);
    }
    let mut z = vec![0.0; n];
    // B z from the preconditioner, when it gives it (see `product_correction`).
    let mut product = vec![0.0; if correction.is_some() { n } else { 0 }];
    // With a constant nullspace z loses its mean μ after the preconditioner,
    // and B z loses μ B1 = μ (A1 + c), multiplied out once when first needed.
    let mut ones_image: Option<Vec<f64>> = None;
    let mut precondition = |r: &[f64], z: &mut [f64], product: &mut [f64]| {
        let have_product = match correction {
            Some(_) => preconditioner.apply_with_product(r, z, product, fixed),
            None => {
                preconditioner.apply_masked(r, z, fixed);
                false
            }
        };
        if options.constant_nullspace {
            let mean = remove_mean(z);
            if let (true, Some(c)) = (have_product, correction) {
                let image = ones_image.get_or_insert_with(|| {
                    let mut image = vec![0.0; n];
                    a(&vec![1.0; n], &mut image);
                    image.iter_mut().zip(c).for_each(|(v, c)| *v += c);
                    image
                });
                product.iter_mut().zip(image.iter()).for_each(|(p, v)| *p -= mean * v);
            }
        }
        have_product
    };
    let mut have_product = precondition(&r, &mut z, &mut product);
    let mut p = z.clone();
    let mut q = vec![0.0; n];
    if let (true, Some(c)) = (have_product, correction) {
        for i in 0..n {
            q[i] = product[i] - c[i] * z[i];
        }
    }
    let mut rz = dot(&r, &z);
    for iteration in 1..=max_iterations {
        // q = A p, from the preconditioner's product when it gave one.
        if !have_product {
            a(&p, &mut q);
        }
        // p is zero on fixed entries (so is every z), so pᵗq is the free
        // part's and x keeps its fixed values; r must stay zero there.
        let curvature = dot(&p, &q);
        if !(curvature > 0.0) {
            return Err(SolveError::NotPositiveDefinite { iteration, curvature });
        }
        let alpha = rz / curvature;
        let mut rr = 0.0;
        match fixed {
            Some(mask) => {
                for i in 0..n {
                    x[i] += alpha * p[i];
                    if !mask[i] {
                        r[i] -= alpha * q[i];
                        rr += r[i] * r[i];
                    }
                }
            }
            None => {
                for i in 0..n {
                    x[i] += alpha * p[i];
                    r[i] -= alpha * q[i];
                    rr += r[i] * r[i];
                }
            }
        }
        r_norm = rr.sqrt();
        if r_norm <= threshold {
            if options.constant_nullspace {
                remove_mean(&mut x);
            }
            let claimed = relative(r_norm);
            return finish(x, iteration, claimed, &mut q);
        }
        if iteration % monitor_every == 0 {
            if let Some(monitor) = monitor.as_mut() {
                if !monitor(Progress { iteration, residual: relative(r_norm) }) {
                    return Err(SolveError::Cancelled { iterations: iteration, residual: relative(r_norm) });
                }
            }
        }
        have_product = precondition(&r, &mut z, &mut product);
        let rz_next = dot(&r, &z);
        let beta = rz_next / rz;
        rz = rz_next;
        match (have_product, correction) {
            (true, Some(c)) => {
                for i in 0..n {
                    p[i] = z[i] + beta * p[i];
                    q[i] = product[i] - c[i] * z[i] + beta * q[i];
                }
            }
            _ => {
                for i in 0..n {
                    p[i] = z[i] + beta * p[i];
                }
            }
        }
    }
    Err(SolveError::NotConverged { iterations: max_iterations, residual: relative(r_norm), tolerance: options.tolerance })
}
