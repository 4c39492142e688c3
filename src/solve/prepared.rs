//! A matrix with its preconditioner built once, for interactive work: many
//! right-hand sides, warm starts from the previous solution, and changing
//! sets of fixed values (constraints) without rebuilding anything.
//!
//! Commentary: fixed values are handled by masking the full-size system
//! (see [`PcgControl::fixed`]) instead of assembling the free–free block, so
//! the preconditioner of the full matrix keeps serving when constraints move.
//! The masked preconditioner P_F M⁻¹ P_F is symmetric and positive definite
//! on the free entries whenever M⁻¹ is, so CG stays valid. A hierarchy built
//! without the constraints, only masked, costs CG a few iterations for a few
//! scattered fixed entries and several times as many for a whole fixed
//! boundary. So small changes of the fixed set refit the multigrid
//! ([`Preconditioner::fit_fixed`]: smoothing without the fixed unknowns and
//! Galerkin coarse operators of the pinned matrix, a sparse update), and a
//! large change rebuilds it for the pinned matrix. A hierarchy built for a
//! pinned matrix has no couplings of its pinned entries, so freeing any of
//! them (an undone stroke) rebuilds it too.

use super::pcg::pcg_operator;
use super::{build_preconditioner, Amg, AmgOptions, PcgControl, PcgOptions, PcgSolution, Preconditioner, PreconditionerKind, Progress};
use crate::error::SolveError;
use crate::sparse::{
    as_complex, as_complex_mut, diagonal, exact_hermitian, hermitian_spmv, lower_triangle, spmv, Complex, ComplexCsr, Csr,
};

/// A symmetric positive (semi-)definite matrix, its preconditioner and the
/// last solution (the next solve's initial guess).
///
/// The preconditioner approximates a *basis* matrix: A itself, or A plus a
/// small shift given to [`PreparedSolver::with_basis`] (which keeps a
/// multigrid hierarchy away from the kernel of a singular A). When a solve
/// fixes many more entries than the preconditioner was built for (more than
/// one in fifty), it is rebuilt for the basis with those rows and columns
/// pinned (replaced by their diagonal), which is what a reduced system would
/// get; so is it when a solve frees an entry it was built with pinned. Other
/// edits refit it ([`Preconditioner::fit_fixed`]).
///
/// A 2×2-block matrix (AMG block size 2) that is exactly the real form of a
/// Hermitian complex one (every block αI + βJ, as the vector Laplacian) is
/// multiplied in that form, from its lower triangle: the same products,
/// reading an eighth of the indices and half the values.
pub struct PreparedSolver {
    /// A, formed from `complex` on first use by a solver built from a complex matrix.
    a: std::sync::OnceLock<Csr>,
    /// Rows of A (real unknowns).
    rows: usize,
    /// Lower triangle of the complex form of `a`, when it has one.
    complex: Option<ComplexCsr>,
    /// The matrix the preconditioner approximates; `None` for A + diag(c),
    /// c the `correction`, formed only when a rebuild with pinned entries needs it.
    basis: Option<Csr>,
    kind: PreconditionerKind,
    amg: AmgOptions,
    preconditioner: PreparedPreconditioner,
    pinned: Vec<bool>,
    /// The fixed set the preconditioner was last fitted to ([`Preconditioner::fit_fixed`]).
    fitted: Vec<bool>,
    builds: usize,
    last: Option<Vec<f64>>,
    /// c with basis = A + diag(c), when the two differ only on the diagonal
    /// (then CG takes A p from the multigrid's last sweep, see
    /// [`PcgControl::product_correction`]).
    correction: Option<Vec<f64>>,
}

impl std::fmt::Debug for PreparedSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PreparedSolver")
            .field("rows", &self.rows)
            .field("kind", &self.kind)
            .field("builds", &self.builds)
            .field("warm", &self.last.is_some())
            .finish()
    }
}

/// Options of one [`PreparedSolver::solve_with`] call.
#[derive(Default)]
pub struct PreparedSolve<'a> {
    /// `Some(value)` entries are held at their value (constraints).
    pub fixed: Option<&'a [Option<f64>]>,
    /// Start from this vector instead of the previous solution.
    pub initial_guess: Option<&'a [f64]>,
    /// Start from zero even when a previous solution exists.
    pub cold: bool,
    /// Progress callback and its period, as in [`PcgControl`].
    pub monitor: Option<&'a mut dyn FnMut(Progress) -> bool>,
    /// Iterations between monitor calls.
    pub monitor_every: usize,
}

/// A prepared solver's preconditioner: multigrid kept as itself (its block
/// smoothing can be switched), any other kind behind the trait.
enum PreparedPreconditioner {
    Multigrid(Box<Amg>),
    Other(Box<dyn Preconditioner>),
}

impl PreparedPreconditioner {
    fn new(kind: PreconditionerKind, a: &Csr, amg: &AmgOptions) -> Result<Self, SolveError> {
        Ok(match kind {
            PreconditionerKind::Amg => PreparedPreconditioner::Multigrid(Box::new(Amg::new(a, amg)?)),
            other => PreparedPreconditioner::Other(build_preconditioner(other, a, amg)?),
        })
    }

    fn get(&self) -> &dyn Preconditioner {
        match self {
            PreparedPreconditioner::Multigrid(amg) => amg.as_ref(),
            PreparedPreconditioner::Other(other) => other.as_ref(),
        }
    }

    fn get_mut(&mut self) -> &mut dyn Preconditioner {
        match self {
            PreparedPreconditioner::Multigrid(amg) => amg.as_mut(),
            PreparedPreconditioner::Other(other) => other.as_mut(),
        }
    }
}

/// `m` with the rows and columns of `pinned` entries replaced by their diagonal.
fn pin(m: &Csr, pinned: &[bool]) -> Csr {
    let mut indptr = vec![0u32];
    let (mut indices, mut values) = (Vec::with_capacity(m.nnz()), Vec::with_capacity(m.nnz()));
    for (i, row) in m.outer_iterator().enumerate() {
        for (j, &v) in row.iter() {
            if (!pinned[i] && !pinned[j]) || (i == j) {
                indices.push(j as u32);
                values.push(v);
            }
        }
        indptr.push(indices.len() as u32);
    }
    crate::sparse::csr_from_parts((m.rows(), m.cols()), indptr, indices, values)
}

/// `a` (complex) with `shift[2v]` added to the real part of its diagonal
/// entry v, or `None` when a diagonal entry is not stored.
fn shifted_diagonal(mut a: ComplexCsr, shift: &[f64]) -> Option<ComplexCsr> {
    for v in 0..a.rows() {
        *a.get_mut(v, v)? += Complex::new(shift[2 * v], 0.0);
    }
    Some(a)
}

/// A diagonal shift of the right length with finite entries.
fn check_shift(shift: &[f64], unknowns: usize) -> Result<(), SolveError> {
    if shift.len() != unknowns {
        return Err(SolveError::DimensionMismatch(format!("a diagonal shift of length {} for {unknowns} unknowns", shift.len())));
    }
    if shift.iter().any(|v| !v.is_finite()) {
        return Err(SolveError::NonFinite("diagonal shift"));
    }
    Ok(())
}

/// [`exact_hermitian`] of `a` for a block-size-2 system.
fn block_complex_form(a: &Csr, amg: &AmgOptions) -> Option<ComplexCsr> {
    (amg.block_size == 2).then(|| exact_hermitian(a)).flatten()
}

/// Checks the system matrix of a prepared solver and returns its exact
/// complex form ([`exact_hermitian`]) when it is a block-size-2 system that
/// has one; any other matrix must be symmetric (the exact real form of a
/// Hermitian matrix is).
fn checked_complex_form(a: &Csr, amg: &AmgOptions) -> Result<Option<ComplexCsr>, SolveError> {
    super::check_system(a, &vec![0.0; a.rows()])?;
    let complex = block_complex_form(a, amg);
    if complex.is_none() {
        super::check_symmetric(a)?;
    }
    Ok(complex)
}

/// c with `basis` = `a` + diag(c), or `None` when they differ off the
/// diagonal (an entry stored in one and not the other must be zero).
fn diagonal_difference(a: &Csr, basis: &Csr) -> Option<Vec<f64>> {
    let mut c = vec![0.0; a.rows()];
    for (i, (row_a, row_b)) in a.outer_iterator().zip(basis.outer_iterator()).enumerate() {
        let nonzero_off = |(j, &v): (usize, &f64)| (j != i && v != 0.0).then_some((j, v));
        if !row_a.iter().filter_map(nonzero_off).eq(row_b.iter().filter_map(nonzero_off)) {
            return None;
        }
        c[i] = row_b.get(i).copied().unwrap_or(0.0) - row_a.get(i).copied().unwrap_or(0.0);
    }
    Some(c)
}

impl PreparedSolver {
    /// Builds the preconditioner of `a` (AMG with `amg` options, or another kind).
    pub fn new(a: Csr, kind: PreconditionerKind, amg: &AmgOptions) -> Result<Self, SolveError> {
        let basis = a.clone();
        Self::with_basis(a, basis, kind, amg)
    }

    /// Solves with `a` but builds the preconditioner from `basis` (same
    /// size; e.g. A + s M with a small s when A is singular).
    pub fn with_basis(a: Csr, basis: Csr, kind: PreconditionerKind, amg: &AmgOptions) -> Result<Self, SolveError> {
        let complex = checked_complex_form(&a, amg)?.map(|full| lower_triangle(&full));
        if basis.shape() != a.shape() {
            return Err(SolveError::DimensionMismatch(format!(
                "the preconditioner's matrix is {:?}, the system's {:?}",
                basis.shape(),
                a.shape()
            )));
        }
        let preconditioner = PreparedPreconditioner::new(kind, &basis, amg)?;
        let correction = diagonal_difference(&a, &basis);
        let rows = a.rows();
        Ok(Self::from_parts(Some(a), rows, complex, Some(basis), kind, amg, preconditioner, correction))
    }

    /// Solves with `a` and builds the preconditioner from A + diag(`shift`)
    /// (e.g. s M with a small s when A is singular), as
    /// [`PreparedSolver::with_basis`] would, without forming that sum: a
    /// complex multigrid is built from the complex form of `a` (found once,
    /// and kept for the products) with the shift on its diagonal.
    pub fn shifted(a: Csr, shift: &[f64], kind: PreconditionerKind, amg: &AmgOptions) -> Result<Self, SolveError> {
        let complex = checked_complex_form(&a, amg)?;
        check_shift(shift, a.rows())?;
        // The products read the lower triangle; the full form, shifted in place, becomes the multigrid's.
        let lower = complex.as_ref().map(lower_triangle);
        let paired = shift.chunks_exact(2).all(|pair| pair[0] == pair[1]);
        let complex_basis = complex.filter(|_| kind == PreconditionerKind::Amg && paired).and_then(|full| shifted_diagonal(full, shift));
        let (preconditioner, basis): (PreparedPreconditioner, Option<Csr>) = match complex_basis {
            Some(complex_basis) => (PreparedPreconditioner::Multigrid(Box::new(Amg::from_complex(complex_basis, amg)?)), None),
            None => {
                let basis = &a + &diagonal(shift);
                (PreparedPreconditioner::new(kind, &basis, amg)?, Some(basis))
            }
        };
        let rows = a.rows();
        Ok(Self::from_parts(Some(a), rows, lower, basis, kind, amg, preconditioner, Some(shift.to_vec())))
    }

    /// [`PreparedSolver::shifted`] with multigrid for the real form of
    /// `full`, a complex Hermitian matrix (entry α + iβ for the block αI + βJ,
    /// [`crate::sparse::real_form`]), given in that form: the real form is
    /// only formed if a later call needs it ([`PreparedSolver::matrix`], a
    /// rebuild for pinned entries, a diagonal shift), so a solver that never
    /// needs it keeps a quarter of the entries. `shift` is the real form's
    /// (two equal entries per complex unknown for the complex multigrid).
    pub fn shifted_hermitian(full: ComplexCsr, shift: &[f64], amg: &AmgOptions) -> Result<Self, SolveError> {
        let n = full.rows();
        if full.cols() != n {
            return Err(SolveError::DimensionMismatch(format!("the matrix is {n}x{}, not square", full.cols())));
        }
        if full.data().iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(SolveError::NonFinite("matrix"));
        }
        super::pcg::check_complex_row_lengths(&full)?;
        check_shift(shift, 2 * n)?;
        let paired = shift.chunks_exact(2).all(|pair| pair[0] == pair[1]);
        if !(paired && crate::sparse::is_hermitian(&full)) {
            return Self::shifted(crate::sparse::real_form(&full), shift, PreconditionerKind::Amg, amg);
        }
        let lower = lower_triangle(&full);
        let Some(basis) = shifted_diagonal(full, shift) else {
            return Self::shifted(
                crate::sparse::real_form(&crate::sparse::hermitian_from_lower(&lower)),
                shift,
                PreconditionerKind::Amg,
                amg,
            );
        };
        let preconditioner = PreparedPreconditioner::Multigrid(Box::new(Amg::from_complex(basis, amg)?));
        Ok(Self::from_parts(None, 2 * n, Some(lower), None, PreconditionerKind::Amg, amg, preconditioner, Some(shift.to_vec())))
    }

    /// A, formed from the complex form on first use when the solver was built from it.
    fn real(&self) -> &Csr {
        self.a.get_or_init(|| match &self.complex {
            Some(lower) => crate::sparse::real_form(&crate::sparse::hermitian_from_lower(lower)),
            None => Csr::zero((self.rows, self.rows)),
        })
    }

    /// A solver not used yet, from its checked parts (`a` may be left to
    /// [`PreparedSolver::real`] when `complex` is given).
    #[allow(clippy::too_many_arguments)]
    fn from_parts(
        a: Option<Csr>,
        rows: usize,
        complex: Option<ComplexCsr>,
        basis: Option<Csr>,
        kind: PreconditionerKind,
        amg: &AmgOptions,
        preconditioner: PreparedPreconditioner,
        correction: Option<Vec<f64>>,
    ) -> Self {
        let n = rows;
        Self {
            a: a.map(std::sync::OnceLock::from).unwrap_or_default(),
            rows,
            complex,
            basis,
            kind,
            amg: amg.clone(),
            preconditioner,
            pinned: vec![false; n],
            fitted: vec![false; n],
            builds: 1,
            last: None,
            correction,
        }
    }

    /// y = A x.
    fn multiply(&self, x: &[f64], y: &mut [f64]) {
        match &self.complex {
            Some(lower) => hermitian_spmv(lower, as_complex(x), as_complex_mut(y)),
            None => spmv(self.real(), x, y),
        }
    }

    /// The matrix.
    pub fn matrix(&self) -> &Csr {
        self.real()
    }

    /// The lower triangle of the complex Hermitian form of the matrix, when
    /// it is exactly the real form of one (2×2 blocks αI + βJ, block size 2).
    pub fn hermitian_lower(&self) -> Option<&ComplexCsr> {
        self.complex.as_ref()
    }

    /// c with the preconditioner's matrix = A + diag(c), when the two differ
    /// only on the diagonal (a shifted multigrid): A z is then the
    /// multigrid's product B z less c∘z ([`Preconditioner::apply_with_product`]).
    pub(crate) fn product_correction(&self) -> Option<&[f64]> {
        self.correction.as_deref()
    }

    /// The preconditioner kind.
    pub fn kind(&self) -> PreconditionerKind {
        self.kind
    }

    /// The current preconditioner (built for the last pinned set), e.g. for
    /// the eigen-solver.
    pub fn preconditioner(&self) -> &dyn Preconditioner {
        self.preconditioner.get()
    }

    /// Turns the multigrid's block sweeps on or off
    /// ([`Amg::set_block_smoothing`]; other preconditioners have none), e.g.
    /// off for an eigen-solve whose iterations hardly depend on them.
    pub fn set_block_smoothing(&mut self, enabled: bool) {
        if let PreparedPreconditioner::Multigrid(amg) = &mut self.preconditioner {
            amg.set_block_smoothing(enabled);
        }
    }

    /// How many times the preconditioner was built (1 + rebuilds for new constraint sets).
    pub fn builds(&self) -> usize {
        self.builds
    }

    /// The last solution, if any.
    pub fn last_solution(&self) -> Option<&[f64]> {
        self.last.as_deref()
    }

    /// Adds `shift` to the diagonal of the system matrix (A ← A + diag(shift),
    /// e.g. a new time step t in M + tL after scaling, or soft-constraint
    /// weights) and keeps the preconditioner: it was built for a nearby
    /// matrix and stays symmetric positive definite, so CG still converges,
    /// needing a few more iterations the further the shift moves A. Call
    /// [`PreparedSolver::rebuild`] when it has moved far.
    pub fn shift_diagonal(&mut self, shift: &[f64]) -> Result<(), SolveError> {
        check_shift(shift, self.rows)?;
        let shifted = self.real() + &crate::sparse::diagonal(shift);
        self.a = std::sync::OnceLock::from(shifted);
        // basis = A + diag(c) before, so A + diag(shift) + diag(c − shift) now.
        if let Some(correction) = &mut self.correction {
            correction.iter_mut().zip(shift).for_each(|(c, s)| *c -= s);
        }
        self.complex = block_complex_form(self.real(), &self.amg).map(|full| lower_triangle(&full));
        Ok(())
    }

    /// Rebuilds the preconditioner for the current matrix (after large shifts).
    pub fn rebuild(&mut self) -> Result<(), SolveError> {
        self.basis = Some(self.real().clone());
        self.correction = Some(vec![0.0; self.rows]);
        self.build_pinned(self.pinned.clone())
    }

    /// Builds the preconditioner for the basis with the entries of `pinned`
    /// pinned, and takes that set as its own (kept as it was on failure).
    fn build_pinned(&mut self, pinned: Vec<bool>) -> Result<(), SolveError> {
        let pinned_basis = pin(self.basis(), &pinned);
        self.preconditioner = PreparedPreconditioner::new(self.kind, &pinned_basis, &self.amg)?;
        self.pinned = pinned;
        self.fitted.fill(false);
        self.builds += 1;
        Ok(())
    }

    /// The matrix the preconditioner approximates, formed on first use.
    fn basis(&mut self) -> &Csr {
        let basis = match self.basis.take() {
            Some(basis) => basis,
            None => match &self.correction {
                Some(c) => self.real() + &diagonal(c),
                None => self.real().clone(),
            },
        };
        self.basis.insert(basis)
    }

    /// Makes `x` the last solution, the next solve's initial guess (e.g. a
    /// solution found by another method with this matrix).
    pub fn remember(&mut self, x: Vec<f64>) {
        if x.len() == self.rows && x.iter().all(|v| v.is_finite()) {
            self.last = Some(x);
        }
    }

    /// Forgets the last solution: the next solve starts from zero.
    pub fn reset(&mut self) {
        self.last = None;
    }

    /// Makes the preconditioner fit solves that fix the entries of `mask`:
    /// rebuilds it for the basis with `mask` pinned when the mask fixes more
    /// than n/50 entries the preconditioner was not built with pinned, or
    /// frees any entry it was built with pinned (such a preconditioner has
    /// lost that entry's couplings: wingnut's field after a stroke is undone
    /// took 52–57 iterations instead of 9–12); otherwise it refits (see the
    /// type's notes).
    pub fn prepare_for(&mut self, mask: &[bool]) -> Result<(), SolveError> {
        if mask.len() != self.rows {
            return Err(SolveError::DimensionMismatch(format!("a mask of length {} for {} unknowns", mask.len(), self.rows)));
        }
        let added = mask.iter().zip(&self.pinned).filter(|&(&m, &p)| m && !p).count();
        let freed = mask.iter().zip(&self.pinned).any(|(&m, &p)| p && !m);
        if freed || added > self.rows / 50 {
            self.build_pinned(mask.to_vec())?;
        }
        if mask != self.fitted.as_slice() {
            self.preconditioner.get_mut().fit_fixed(mask)?;
            self.fitted.copy_from_slice(mask);
        }
        Ok(())
    }

    /// Solves A x = b, warm-starting from the previous solution.
    pub fn solve(&mut self, b: &[f64], options: &PcgOptions) -> Result<PcgSolution, SolveError> {
        self.solve_with(b, options, PreparedSolve::default())
    }

    /// Solves A x = b with optional fixed values, initial guess and monitor.
    pub fn solve_with(&mut self, b: &[f64], options: &PcgOptions, request: PreparedSolve<'_>) -> Result<PcgSolution, SolveError> {
        let n = self.rows;
        let PreparedSolve { fixed, initial_guess, cold, monitor, monitor_every } = request;
        if let Some(fixed) = fixed {
            if fixed.len() != n {
                return Err(SolveError::DimensionMismatch(format!("{} fixed-value slots for a {n}×{n} matrix", fixed.len())));
            }
            if let Some(i) = fixed.iter().position(|v| v.is_some_and(|v| !v.is_finite())) {
                return Err(SolveError::DimensionMismatch(format!("the fixed value of entry {i} is not finite")));
            }
        }
        let mut x0: Vec<f64> = match (initial_guess, &self.last, cold) {
            (Some(x0), _, _) => x0.to_vec(),
            (None, Some(last), false) => last.clone(),
            _ => vec![0.0; n],
        };
        if x0.len() != n {
            return Err(SolveError::DimensionMismatch(format!("the initial guess has length {}, expected {n}", x0.len())));
        }
        let mask: Vec<bool> = match fixed {
            Some(fixed) => fixed.iter().map(Option::is_some).collect(),
            None => vec![false; n],
        };
        self.prepare_for(&mask)?;
        if let Some(fixed) = fixed {
            x0.iter_mut().zip(fixed).for_each(|(x, f)| {
                if let Some(v) = f {
                    *x = *v;
                }
            });
        }
        let monitor = monitor.map(|m| -> &mut dyn FnMut(Progress) -> bool { m });
        // The preconditioner's matrix is the basis with the rows and columns
        // of `pinned` left out: on the free entries it is the basis itself,
        // as `prepare_for` keeps every pinned entry fixed.
        debug_assert!(self.pinned.iter().zip(&mask).all(|(&pinned, &fixed)| !pinned || fixed));
        let product_correction = self.correction.as_deref();
        let control = PcgControl { fixed: fixed.is_some().then_some(&mask[..]), monitor, monitor_every, product_correction };
        // The matrix was checked when it was set; b is checked for finiteness by CG.
        if b.len() != n {
            return Err(SolveError::DimensionMismatch(format!("the matrix has {n} rows but the right-hand side has length {}", b.len())));
        }
        let solution =
            pcg_operator(&|x: &[f64], y: &mut [f64]| self.multiply(x, y), b, Some(&x0), self.preconditioner.get(), options, control)?;
        self.last = Some(solution.x.clone());
        Ok(solution)
    }
}
