//! Smoothed-aggregation algebraic multigrid (SA-AMG) as a V-cycle
//! preconditioner for scalar Laplacian-type matrices (L, L + εM, M + tL,
//! Dirichlet-reduced L).
//!
//! References: Vaněk, Mandel & Brezina, *Algebraic multigrid by smoothed
//! aggregation for second and fourth order elliptic problems*, Computing 56,
//! 1996; Stüben, *A review of algebraic multigrid*, J. Comput. Appl. Math.
//! 128, 2001.
//!
//! Commentary: strength of connection |a_ij| ≥ θ √(a_ii a_jj); greedy
//! aggregation in three passes; piecewise-constant tentative prolongator
//! smoothed by one damped Jacobi step, ω = 4 / (3 ρ(D⁻¹A)); Galerkin coarse
//! operators PᵗAP; one forward Gauss–Seidel sweep before and one backward
//! sweep after the coarse correction, so the V-cycle is symmetric (as CG
//! needs); a dense Cholesky factorization (ours) on the coarsest level, with a
//! tiny diagonal regularization so that singular (closed-mesh) Laplacians work.
//!
//! For the vector Laplacian (block size 2) the near-kernel is not the constant
//! vector but the locally parallel fields, whose coordinates rotate from one
//! vertex frame to the next. Off-diagonal 2×2 blocks are −w R_ij with R_ij
//! the discrete transport (Eq. 16, or its n-th power), so each block's
//! closest rotation recovers the connection from the matrix alone. Aggregates
//! are formed on the vertex graph (block strength by Frobenius norms), and
//! the tentative prolongator maps an aggregate's two coarse unknowns to each
//! member by the transport composed along a breadth-first tree from the
//! aggregate's root: a parallel field on the aggregate. Coarse operators keep
//! the 2×2 structure, so the construction recurses.
//!
//! When every 2×2 block has the form αI + βJ (the vector Laplacian, whose
//! energy is unchanged when all vectors turn by one angle in their frames),
//! the hierarchy is built and cycled on the complex form of the matrix
//! ([`crate::sparse::complex_form`]): one complex entry and one index per
//! block instead of four reals and four indices, and point Gauss–Seidel on
//! the complex matrix is block Gauss–Seidel on the real one. The tentative
//! prolongator's rotations are then unit complex numbers and every coarse
//! operator stays complex Hermitian. The iterations are those of the real
//! block hierarchy, at about half the memory traffic per V-cycle.

mod aggregation;
mod blocks;
mod cycle;
mod dense;
mod modes;

use super::Preconditioner;
use crate::error::SolveError;
use crate::sparse::{adjoint, as_complex, as_complex_mut, complex_form, diagonal_of, galerkin, multiply, spmv, ComplexCsr, Csr, Scalar};
use cycle::{Hierarchy, Level};
use sprs::CsMatI;

/// Options of [`Amg::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct AmgOptions {
    /// Strength threshold θ. Default 0.08.
    pub strength_threshold: f64,
    /// Stop coarsening below this many (real) unknowns; a complex hierarchy
    /// stops at half as many complex ones. Default 200: the coarsest level is
    /// factored densely (m³/3 multiply-adds) and solved by two dense
    /// triangular solves per cycle, which at 300–400 unknowns cost more than
    /// the finest level of a 3k-vertex mesh (Poisson on Spot: 15.0 → 4.7 ms
    /// native from 400 to 200, one more iteration).
    pub max_coarse: usize,
    /// At most this many levels. Default 25.
    pub max_levels: usize,
    /// Unknowns per mesh vertex: 1 for scalar operators, 2 for the 2V×2V
    /// vector Laplacian in vertex frames (unknowns 2v, 2v+1). Default 1.
    pub block_size: usize,
}

impl Default for AmgOptions {
    fn default() -> Self {
        Self { strength_threshold: 0.08, max_coarse: 200, max_levels: 25, block_size: 1 }
    }
}

impl AmgOptions {
    /// The options for the 2V×2V vector Laplacian (block size 2). Its
    /// strength threshold is higher, 0.25: at 0.08 the quad stabilization's
    /// diagonal couplings count as strong and aggregates straddle them, which
    /// triples the iterations; a level whose aggregates then hold fewer than
    /// three nodes on average is aggregated again at θ/4 (triangle meshes,
    /// whose cotangent weights leave most edges weak at 0.25, and coarse
    /// levels).
    pub fn vector() -> Self {
        Self { block_size: 2, strength_threshold: 0.25, ..Self::default() }
    }
}

/// Relative defect ([`complex_form`]) below which a 2×2-block matrix is
/// treated as complex: rounding, not structure.
const COMPLEX_DEFECT: f64 = 1e-12;

/// Coarsening stops at a level (above `max_coarse` unknowns) whose rows hold
/// more than this many entries on average; the default hierarchies of mesh
/// matrices stay below 60.
const MAX_COARSE_ROW_ENTRIES: usize = 200;

/// The two kinds of hierarchy.
#[derive(Debug, Clone)]
enum Cycle {
    /// Scalar or real 2×2-block levels.
    Real(Hierarchy<f64>),
    /// Complex levels of a matrix of αI + βJ blocks, cycled on interleaved (re, im) vectors.
    Complex(Hierarchy<crate::sparse::Complex>),
}

/// The multigrid hierarchy; `apply` runs one symmetric V-cycle.
#[derive(Debug, Clone)]
pub struct Amg {
    cycle: Cycle,
}

/// Largest eigenvalue of D⁻¹A by power iteration (an estimate, from above for safety).
fn spectral_radius<T: Scalar>(a: &CsMatI<T, u32>, diag: &[f64]) -> f64 {
    let n = a.rows();
    let mut x: Vec<T> = (0..n).map(|i| T::from_real(((i * 7 + 3) % 11) as f64 / 11.0 + 0.5)).collect();
    let mut y = vec![T::default(); n];
    let norm = |v: &[T]| v.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    let mut rho = 1.0;
    for _ in 0..10 {
        spmv(a, &x, &mut y);
        y.iter_mut().zip(diag).for_each(|(y, d)| *y = *y * (1.0 / d));
        let (ynorm, xnorm) = (norm(&y), norm(&x));
        if ynorm == 0.0 || xnorm == 0.0 {
            break;
        }
        rho = ynorm / xnorm;
        x.iter_mut().zip(&y).for_each(|(x, y)| *x = *y * (1.0 / ynorm));
    }
    1.1 * rho
}

/// Coarsens `a` level by level: `tentative` gives each level's tentative
/// prolongator (or `None` to stop) from its matrix, its diagonal and
/// whether it is the finest level; it is smoothed by one damped Jacobi step.
/// `options.max_coarse` counts real unknowns, `unknowns_per_row` of them in
/// each row (2 on a complex hierarchy: the dense coarsest factorization costs
/// as much as that of the real form).
fn build<T: Scalar>(
    a: CsMatI<T, u32>,
    options: &AmgOptions,
    unknowns_per_row: usize,
    tentative: impl Fn(&CsMatI<T, u32>, &[f64], bool) -> Option<CsMatI<T, u32>>,
) -> Result<Hierarchy<T>, SolveError> {
    let mut levels = Vec::new();
    let mut current = a;
    let coarse_rows = options.max_coarse / unknowns_per_row;
    while current.rows() > coarse_rows && levels.len() + 1 < options.max_levels {
        let diag = diagonal_of(&current);
        if let Some(i) = diag.iter().position(|d| !(*d > 0.0)) {
            return Err(SolveError::Preconditioner(format!("AMG needs a positive diagonal; row {i} has {}", diag[i])));
        }
        let Some(p0) = tentative(&current, &diag, levels.is_empty()) else { break };
        // P = (I − ω D⁻¹ A) P₀. The pattern of A P₀ contains P₀'s (a_ii ≠ 0),
        // so P₀ is added in place.
        let omega = 4.0 / 3.0 / spectral_radius(&current, &diag);
        let mut p = multiply(&current, &p0);
        let row_starts: Vec<u32> = p.indptr().raw_storage().to_vec();
        let columns = p.indices().to_vec();
        let values = p.data_mut();
        for (row, d) in diag.iter().enumerate() {
            let (start, end) = (row_starts[row] as usize, row_starts[row + 1] as usize);
            let s = -omega / d;
            values[start..end].iter_mut().for_each(|v| *v = *v * s);
            let Some(tentative_row) = p0.outer_view(row) else { continue };
            for (j, &v) in tentative_row.iter() {
                let k = start + columns[start..end].partition_point(|&c| (c as usize) < j);
                debug_assert!(columns[k] as usize == j, "A P0 lacks an entry of P0");
                values[k] += v;
            }
        }
        let r = adjoint(&p);
        let coarse = galerkin(&r, &current, &p);
        let blocks = if levels.is_empty() { block_smoother(&current, &diag, &p0) } else { None };
        levels.push(Level::new(&current, &diag, p, r, blocks));
        current = coarse;
        // Aggregates too small for the matrix (a strength threshold too high
        // for anisotropic elements) make every Galerkin product denser, and
        // the next one would cost the square of a nearly dense level: stop,
        // and smooth this level instead.
        if current.rows() > coarse_rows && current.nnz() > MAX_COARSE_ROW_ENTRIES * current.rows() {
            break;
        }
    }
    Hierarchy::new(levels, current)
}

/// The transport walk of a level ([`aggregation::Walk`]).
fn walk(finest: bool) -> aggregation::Walk {
    if finest {
        aggregation::Walk::Neighbourhood
    } else {
        aggregation::Walk::Members
    }
}

/// The finest level's block smoother ([`blocks`]) over the aggregates of
/// the tentative prolongator `p0`, when each of its rows holds at most one
/// entry (scalar and complex hierarchies; the real 2×2-block one is left to
/// point smoothing).
fn block_smoother<T: Scalar>(a: &CsMatI<T, u32>, diag: &[f64], p0: &CsMatI<T, u32>) -> Option<blocks::BlockSmoother<T>> {
    let aggregate: Option<Vec<u32>> = p0
        .outer_iterator()
        .map(|row| match row.indices() {
            [] => Some(u32::MAX),
            [g] => Some(*g),
            _ => None,
        })
        .collect();
    blocks::BlockSmoother::new(a, diag, &aggregate?, p0.cols())
}

impl Amg {
    /// Builds the hierarchy of a symmetric matrix with positive diagonal.
    pub fn new(a: &Csr, options: &AmgOptions) -> Result<Self, SolveError> {
        if a.rows() != a.cols() {
            return Err(SolveError::DimensionMismatch(format!("AMG needs a square matrix, got {}x{}", a.rows(), a.cols())));
        }
        super::check_row_lengths(a)?;
        if !(options.block_size == 1 || options.block_size == 2 && a.rows() % 2 == 0) {
            return Err(SolveError::DimensionMismatch(format!(
                "AMG block size must be 1, or 2 for a matrix of even size; got {} for {} rows",
                options.block_size,
                a.rows()
            )));
        }
        let theta = options.strength_threshold;
        let cycle = if options.block_size == 1 {
            Cycle::Real(build(a.clone(), options, 1, |m, d, _| aggregation::constant_prolongator(m, d, theta))?)
        } else {
            match complex_form(a) {
                (complex, defect) if defect <= COMPLEX_DEFECT => Cycle::Complex(build(complex, options, 2, |m, _, finest| {
                    aggregation::complex_transport_prolongator(m, theta, walk(finest))
                })?),
                _ => Cycle::Real(build(a.clone(), options, 1, |m, _, finest| {
                    aggregation::real_transport_prolongator(m, theta, walk(finest))
                })?),
            }
        };
        Ok(Self { cycle })
    }

    /// Builds the hierarchy of a complex Hermitian matrix with positive real
    /// diagonal (the complex form of a 2×2-block matrix, as
    /// [`Amg::new`] would find it; `options.block_size` is not read). It
    /// preconditions the real form: vectors are interleaved (re, im) pairs.
    pub(crate) fn from_complex(a: ComplexCsr, options: &AmgOptions) -> Result<Self, SolveError> {
        if a.rows() != a.cols() {
            return Err(SolveError::DimensionMismatch(format!("AMG needs a square matrix, got {}x{}", a.rows(), a.cols())));
        }
        let theta = options.strength_threshold;
        Ok(Self {
            cycle: Cycle::Complex(build(a, options, 2, |m, _, finest| aggregation::complex_transport_prolongator(m, theta, walk(finest)))?),
        })
    }

    /// Number of levels (including the coarsest).
    pub fn level_count(&self) -> usize {
        self.level_sizes().len()
    }

    /// Unknowns per level, finest first (real unknowns: two per complex one).
    pub fn level_sizes(&self) -> Vec<usize> {
        match &self.cycle {
            Cycle::Real(h) => h.level_sizes(),
            Cycle::Complex(h) => h.level_sizes().into_iter().map(|n| 2 * n).collect(),
        }
    }

    /// Stored entries of every level's matrix, finest first (a complex
    /// hierarchy stores one per 2×2 block). Their sum over the first is the
    /// operator complexity.
    pub fn level_entries(&self) -> Vec<usize> {
        match &self.cycle {
            Cycle::Real(h) => h.level_entries(),
            Cycle::Complex(h) => h.level_entries(),
        }
    }

    /// Whether the coarsest level is smoothed (symmetric Gauss–Seidel) rather
    /// than factored densely: when coarsening stopped above the dense limit
    /// of 1000 unknowns, as on weakly coupled, diagonally dominant matrices.
    pub fn coarsest_is_smoothed(&self) -> bool {
        match &self.cycle {
            Cycle::Real(h) => h.coarsest_is_smoothed(),
            Cycle::Complex(h) => h.coarsest_is_smoothed(),
        }
    }

    /// Rows (nodes of a complex hierarchy) of the finest level that are
    /// smoothed by exact solves on their strongly coupled aggregate (see
    /// `blocks`): none where no face is elongated.
    pub fn block_smoothed_rows(&self) -> usize {
        match &self.cycle {
            Cycle::Real(h) => h.block_smoothed_rows(),
            Cycle::Complex(h) => h.block_smoothed_rows(),
        }
    }

    /// Turns the block sweeps of [`Amg::block_smoothed_rows`] on or off (on
    /// when built), e.g. off for a solve whose iterations hardly depend on
    /// them, on the same hierarchy.
    pub fn set_block_smoothing(&mut self, enabled: bool) {
        match &mut self.cycle {
            Cycle::Real(h) => h.set_block_smoothing(enabled),
            Cycle::Complex(h) => h.set_block_smoothing(enabled),
        }
    }

    /// Whether the hierarchy runs on the complex form of a 2×2-block matrix.
    pub fn is_complex(&self) -> bool {
        matches!(self.cycle, Cycle::Complex(_))
    }
}

impl Preconditioner for Amg {
    /// The smallest modes of a complex hierarchy's coarsest level, prolongated (see `modes`).
    fn eigen_start(&self, mass: &[f64], count: usize) -> Vec<Vec<f64>> {
        let Cycle::Complex(h) = &self.cycle else { return Vec::new() };
        let modes = modes::coarse_modes(&h.prolongators(), h.coarsest(), mass, count);
        modes.into_iter().map(|x| x.into_iter().flat_map(|z| [z.re, z.im]).collect()).collect()
    }

    fn apply(&self, r: &[f64], z: &mut [f64]) {
        match &self.cycle {
            Cycle::Real(h) => h.apply(r, z, None),
            Cycle::Complex(h) => h.apply(as_complex(r), as_complex_mut(z), None),
        }
    }

    /// The V-cycle with the finest level's Gauss–Seidel sweeps skipping the
    /// fixed unknowns (on a complex hierarchy, the vertices whose two
    /// unknowns are both fixed): smoothing on A_FF itself, and the coarse
    /// correction kept off the fixed entries. The masked V-cycle of
    /// [`Preconditioner::apply_fixed`]'s default smooths with the couplings to
    /// fixed entries still in, and CG then pays a few iterations to undo the
    /// low-rank difference; smoothing A_FF converges as a hierarchy rebuilt
    /// for A_FF does.
    fn apply_fixed(&self, r: &[f64], z: &mut [f64], fixed: &[bool]) {
        match &self.cycle {
            Cycle::Real(h) => h.apply(r, z, Some(cycle::Fixed { mask: fixed, stride: 1 })),
            Cycle::Complex(h) => h.apply(as_complex(r), as_complex_mut(z), Some(cycle::Fixed { mask: fixed, stride: 2 })),
        }
        // A vertex with only one of its two unknowns fixed was smoothed as free.
        super::precond::zero_fixed(z, fixed);
    }

    /// The V-cycle of [`Preconditioner::apply_fixed`] with the product of z
    /// and the finest matrix from its last sweep (see `cycle`). On a complex
    /// hierarchy a vertex with only one of its unknowns fixed is smoothed as
    /// free and zeroed afterwards, which the sweep's product would not see:
    /// such masks get no product.
    fn apply_with_product(&self, r: &[f64], z: &mut [f64], product: &mut [f64], fixed: Option<&[bool]>) -> bool {
        let done = match &self.cycle {
            Cycle::Real(h) => h.apply_with_product(r, z, product, fixed.map(|mask| cycle::Fixed { mask, stride: 1 })),
            Cycle::Complex(_) if fixed.is_some_and(|mask| mask.chunks_exact(2).any(|pair| pair[0] != pair[1])) => false,
            Cycle::Complex(h) => {
                let fixed = fixed.map(|mask| cycle::Fixed { mask, stride: 2 });
                h.apply_with_product(as_complex(r), as_complex_mut(z), as_complex_mut(product), fixed)
            }
        };
        if !done {
            self.apply_masked(r, z, fixed);
        }
        done
    }

    /// Makes the coarse operators the Galerkin products of the pinned
    /// finest level (see the `cycle` notes): a low-rank update per fixed
    /// vertex instead of a rebuild. With it the re-solve after a constraint
    /// edit converges as with a hierarchy built for the constrained matrix.
    fn fit_fixed(&mut self, fixed: &[bool]) -> Result<(), SolveError> {
        match &mut self.cycle {
            Cycle::Real(h) => h.pin(fixed),
            Cycle::Complex(h) => {
                if fixed.len() % 2 != 0 {
                    return Err(SolveError::DimensionMismatch(format!(
                        "a fixed-entry mask of odd length {} for a complex hierarchy",
                        fixed.len()
                    )));
                }
                let nodes: Vec<bool> = fixed.chunks_exact(2).map(|pair| pair[0] && pair[1]).collect();
                h.pin(&nodes)
            }
        }
    }
}
