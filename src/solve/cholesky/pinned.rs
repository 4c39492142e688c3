//! Direct solves of A x = b with some entries of x held at given values
//! (Dirichlet conditions), for sequences of solves in which the values
//! change more often than the set of held entries: new values cost two
//! triangular solves; a set that differs from the factored one by a few
//! nodes is solved with a border on that factor ([`super::bordered`]), and
//! one that differs by more, one numeric refactorization on the same
//! symbolic analysis.
//!
//! Commentary: the held rows and columns of A are replaced by the
//! identity's, keeping every stored entry ([`crate::sparse::with_identity_rows`]),
//! so that the pinned matrix has one pattern for every set; it is
//! blockdiag(A_FF, I) up to a permutation, definite whenever A_FF is (a
//! connected Laplacian with at least one held vertex). The right-hand side
//! becomes b_F − A_FC x_C on the free entries and x_C on the held ones.

use super::bordered::{Border, BorderedSystem, Key, Node};
use super::{square, Factor, Numeric, SparseCholesky};
use crate::error::SolveError;
use crate::sparse::{as_complex, as_complex_mut, real_form, spmv, with_identity_rows, Complex, ComplexCsr, Csr};

/// A sparse Cholesky factorization of a symmetric positive semi-definite
/// matrix A for solves with held entries; see the module notes.
#[derive(Debug, Clone)]
pub struct PinnedCholesky {
    a: Stored,
    /// The factor of A pinned at `held`, once a solve has needed it.
    factor: Option<SparseCholesky>,
    held: Vec<bool>,
    factorizations: usize,
    /// The kept border of the factor (real or complex), once a solve has needed one.
    real_border: Option<Border<f64>>,
    complex_border: Option<Border<Complex>>,
}

/// The matrix a [`PinnedCholesky`] keeps: real, or complex Hermitian and
/// solved in the interleaved (re, im) unknowns of its real form.
#[derive(Debug, Clone)]
pub(super) enum Stored {
    Real(Csr),
    Hermitian(ComplexCsr),
}

impl Stored {
    /// Real unknowns.
    pub(super) fn rows(&self) -> usize {
        match self {
            Stored::Real(a) => a.rows(),
            Stored::Hermitian(a) => 2 * a.rows(),
        }
    }

    /// A x, over real (interleaved) vectors.
    pub(super) fn multiply(&self, x: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; x.len()];
        match self {
            Stored::Real(a) => spmv(a, x, &mut y),
            Stored::Hermitian(a) => spmv(a, as_complex(x), as_complex_mut(&mut y)),
        }
        y
    }
}

impl PinnedCholesky {
    /// Keeps `a` (square; symmetric and finite, checked by the first
    /// factorization); nothing is factored before the first solve.
    pub fn new(a: Csr) -> Result<Self, SolveError> {
        square(a.rows(), a.cols())?;
        Ok(Self::keeping(Stored::Real(a)))
    }

    /// Keeps the complex Hermitian `a` (both triangles, exactly conjugate,
    /// checked by the first factorization), for solves with the real form's
    /// interleaved (re, im) unknowns, as [`PinnedCholesky::new`] of that
    /// real form would do; a held set that holds both unknowns of every
    /// held node is factored in complex form without building the real one.
    pub fn hermitian(a: ComplexCsr) -> Result<Self, SolveError> {
        square(a.rows(), a.cols())?;
        Ok(Self::keeping(Stored::Hermitian(a)))
    }

    fn keeping(a: Stored) -> Self {
        let n = a.rows();
        Self { a, factor: None, held: vec![false; n], factorizations: 0, real_border: None, complex_border: None }
    }

    /// The matrix A (unpinned), when it was given in real form.
    pub fn matrix(&self) -> Option<&Csr> {
        match &self.a {
            Stored::Real(a) => Some(a),
            Stored::Hermitian(_) => None,
        }
    }

    /// A copy of the matrix A (unpinned) given in real form, for a solver
    /// that takes over from the factor; an error for one given in complex form.
    pub(crate) fn real_matrix(&self) -> Result<Csr, SolveError> {
        self.matrix().cloned().ok_or_else(|| SolveError::DimensionMismatch("this factor was given a complex matrix, not a real one".into()))
    }

    /// Number of rows (real unknowns).
    pub fn rows(&self) -> usize {
        self.a.rows()
    }

    /// Whether the factor is of the complex form of the pinned matrix (a real
    /// form of a Hermitian matrix pinned at both unknowns of its nodes, see
    /// [`SparseCholesky`]); false before the first solve.
    pub fn is_complex(&self) -> bool {
        self.factor.as_ref().is_some_and(SparseCholesky::is_complex)
    }

    /// Numeric factorizations done so far: one for the first solve, and one
    /// per change of the held set that a border on the factor would not
    /// have solved for fewer multiply-adds.
    pub fn factorizations(&self) -> usize {
        self.factorizations
    }

    /// Solves A x = `b` on the entries that `fixed` leaves `None`, with the
    /// others held at their values (which x returns exactly). A held set that
    /// differs from the factored one is solved with a border on that factor
    /// when that costs fewer multiply-adds than factoring again (counted
    /// from the factor's structure: the border's new forward substitutions,
    /// their products and its dense LU), else factored. After a failure (a
    /// non-finite value, a matrix not definite on the free entries) the next
    /// solve factors again.
    pub fn solve(&mut self, b: &[f64], fixed: &[Option<f64>]) -> Result<Vec<f64>, SolveError> {
        let n = self.rows();
        if b.len() != n || fixed.len() != n {
            return Err(SolveError::DimensionMismatch(format!(
                "a {n}×{n} matrix with a right-hand side of length {} and {} fixed-value slots",
                b.len(),
                fixed.len()
            )));
        }
        if b.iter().any(|v| !v.is_finite()) {
            return Err(SolveError::NonFinite("right-hand side"));
        }
        if let Some(i) = fixed.iter().position(|v| v.is_some_and(|v| !v.is_finite())) {
            return Err(SolveError::DimensionMismatch(format!("the fixed value of entry {i} is not finite")));
        }
        let held: Vec<bool> = fixed.iter().map(Option::is_some).collect();
        if self.factor.is_some() && held != self.held {
            if let Some(x) = self.bordered(b, fixed, &held) {
                return Ok(x);
            }
        }
        if self.factor.is_none() || held != self.held {
            self.factor_held(held)?;
        }
        let factor = self.factor.as_ref().ok_or_else(|| SolveError::Preconditioner("internal: no factor".into()))?;
        // b_F − A_FC x_C, and x_C on the held rows (their identity rows).
        let values: Vec<f64> = fixed.iter().map(|v| v.unwrap_or(0.0)).collect();
        let product = self.a.multiply(&values);
        let rhs: Vec<f64> = (0..n).map(|i| fixed[i].unwrap_or(b[i] - product[i])).collect();
        let mut x = factor.solve(&rhs)?;
        x.iter_mut().zip(fixed).for_each(|(x, v)| *x = v.unwrap_or(*x));
        Ok(x)
    }

    /// The solution with the factor of the base held set and a border for
    /// `held` (see [`super::bordered`]), or `None` when the factor should be
    /// made again: the border costs more, its system is singular, or a
    /// complex factor meets a set that holds one unknown of a node.
    fn bordered(&mut self, b: &[f64], fixed: &[Option<f64>], held: &[bool]) -> Option<Vec<f64>> {
        let (a, base) = (&self.a, &self.held);
        match &self.factor.as_ref()?.factor {
            Factor::Real(numeric) => {
                let border = self.real_border.get_or_insert_with(|| Border::new(numeric));
                bordered_with(a, numeric, border, base, b, fixed, held)
            }
            Factor::Complex(numeric) => {
                let border = self.complex_border.get_or_insert_with(|| Border::new(numeric));
                bordered_with(a, numeric, border, base, b, fixed, held)
            }
        }
    }

    /// Factors A pinned at `held`: a refactorization on the last analysis
    /// when there is one, else an analysis; on failure nothing is kept.
    /// A Hermitian matrix held at one unknown of a node is factored in real form.
    fn factor_held(&mut self, held: Vec<bool>) -> Result<(), SolveError> {
        (self.real_border, self.complex_border) = (None, None);
        let previous = self.factor.take();
        let result = match &self.a {
            Stored::Real(a) => refactored_or_new(previous, &with_identity_rows(a, &held), SparseCholesky::refactor, SparseCholesky::new),
            Stored::Hermitian(a) => match node_mask(&held, 2) {
                Some(nodes) => refactored_or_new(
                    previous,
                    &with_identity_rows(a, &nodes),
                    SparseCholesky::refactor_hermitian,
                    SparseCholesky::hermitian,
                ),
                None => {
                    refactored_or_new(previous, &with_identity_rows(&real_form(a), &held), SparseCholesky::refactor, SparseCholesky::new)
                }
            },
        };
        self.factorizations += 1;
        self.factor = Some(result?);
        self.held = held;
        Ok(())
    }
}

/// `previous` refactored with `pinned` when it was analysed for its
/// pattern (and kind), else a new analysis.
fn refactored_or_new<M>(
    previous: Option<SparseCholesky>,
    pinned: &M,
    refactor: impl Fn(&mut SparseCholesky, &M) -> Result<(), SolveError>,
    new: impl Fn(&M) -> Result<SparseCholesky, SolveError>,
) -> Result<SparseCholesky, SolveError> {
    match previous {
        Some(mut factor) => match refactor(&mut factor, pinned) {
            Ok(()) => Ok(factor),
            Err(SolveError::DimensionMismatch(_)) => new(pinned),
            Err(error) => Err(error),
        },
        None => new(pinned),
    }
}

/// The held nodes of a mask over `width` unknowns per node, `None` when a
/// node is held at only some of them.
fn node_mask(held: &[bool], width: usize) -> Option<Vec<bool>> {
    held.chunks_exact(width).map(|node| node.iter().all(|&h| h == node[0]).then_some(node[0])).collect()
}

/// What a bordered solve reads off the two held sets, at node level (`width`
/// real unknowns per node): the keys, the base's held nodes, and b − A g,
/// g the values held in both sets.
struct Request {
    keys: Vec<Key>,
    base_nodes: Vec<bool>,
    /// The nodes freed, ascending (the freed keys' nodes).
    freed: Vec<usize>,
    kept: Vec<f64>,
    reduced: Vec<f64>,
    values: Vec<f64>,
}

impl Request {
    /// `None` when a node of either set is held at only some of its unknowns.
    #[inline(never)]
    fn new(a: &Stored, width: usize, base_held: &[bool], b: &[f64], fixed: &[Option<f64>], held: &[bool]) -> Option<Self> {
        let (base_nodes, nodes) = (node_mask(base_held, width)?, node_mask(held, width)?);
        // Freed nodes, then held ones, each ascending: the order of `Key`.
        let (mut freed, mut added) = (Vec::new(), Vec::new());
        for (v, (&before, &now)) in base_nodes.iter().zip(&nodes).enumerate() {
            match (before, now) {
                (true, false) => freed.push(v),
                (false, true) => added.push(Key::Held(v as u32)),
                _ => {}
            }
        }
        let keys = freed.iter().map(|&v| Key::Freed(v as u32)).chain(added).collect();
        let kept: Vec<f64> = (0..a.rows()).map(|i| if base_held[i] { fixed[i].unwrap_or(0.0) } else { 0.0 }).collect();
        let product = a.multiply(&kept);
        let reduced = b.iter().zip(&product).map(|(b, p)| b - p).collect();
        let values = fixed.iter().map(|v| v.unwrap_or(0.0)).collect();
        Some(Self { keys, base_nodes, freed, kept, reduced, values })
    }
}

/// [`PinnedCholesky::bordered`] for a factor with nodes `T`: the right-hand
/// sides of the module notes of [`super::bordered`] from the [`Request`].
fn bordered_with<T: Node>(
    a: &Stored,
    numeric: &Numeric<T>,
    border: &mut Border<T>,
    base_held: &[bool],
    b: &[f64],
    fixed: &[Option<f64>],
    held: &[bool],
) -> Option<Vec<f64>> {
    let request = Request::new(a, T::WIDTH, base_held, b, fixed, held)?;
    let Request { keys, base_nodes, freed, kept, reduced, values } = request;
    // c: b − A g on the base's free nodes, g on the nodes held in both sets
    // (any value on the freed ones, whose identity rows are decoupled).
    let c: Vec<T> = base_nodes.iter().enumerate().map(|(v, &base)| T::gather(if base { &kept } else { &reduced }, v)).collect();
    let border_values = keys
        .iter()
        .map(|&key| match key {
            Key::Freed(v) => T::gather(&reduced, v as usize),
            Key::Held(v) => T::gather(&values, v as usize),
        })
        .collect();
    let system = BorderedSystem { a, base_held: &base_nodes, keys, c, border_values };
    let (x_nodes, freed_values) = border.solve(numeric, system)?;
    let mut x = vec![0.0; a.rows()];
    for (v, z) in x_nodes.into_iter().enumerate() {
        z.scatter(&mut x, v);
    }
    for (&v, z) in freed.iter().zip(freed_values) {
        z.scatter(&mut x, v);
    }
    x.iter_mut().zip(fixed).for_each(|(x, v)| *x = v.unwrap_or(*x));
    Some(x)
}
