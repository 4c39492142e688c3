//! Geodesic distance by the heat method (Crane, Weischedel, Wardetzky 2013) on
//! polygons (§7.2, Discussion): one heat step (M + t L) u = δ, the normalized
//! face gradients X_f = −G_f u / |G_f u|, and a Poisson solve L φ = Gᵗ A X with
//! φ = 0 at the sources.

use crate::dec;
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use crate::solve::{AmgOptions, PcgOptions, PreconditionerKind, PreparedSolve, PreparedSolver, SparseCholesky};
use crate::sparse::{diagonal, mul_transpose_vec, mul_vec, Csr};
use nalgebra::Vector3;

/// Options of [`geodesic_distance`].
#[derive(Debug, Clone, PartialEq)]
pub struct GeodesicOptions {
    /// The shortest heat time, t = `time_factor` · h², h the mean edge length
    /// of the component (the length scale of Crane et al. 2013, §3.2.4).
    /// Default 0.5.
    pub time_factor: f64,
    /// Double the heat time while the heat of a query is negative on more
    /// than [`NEGATIVE_HEAT_AREA`] of the component's area, at most
    /// [`MAX_HEAT_LENGTHENINGS`] times. The polygon Laplacian is not an
    /// M-matrix, so (M + t L)⁻¹ δ oscillates in the far field below some
    /// time, which grows with the mesh's extent in edge lengths, and where
    /// the heat is negative its normalized gradient points the wrong way. It
    /// also doubles while the heat is below [`HEAT_FLOOR`] anywhere: the heat
    /// falls by a constant factor per edge ring (about e⁻¹·³ at the default
    /// time), so on meshes some 500 edges across it leaves the range of
    /// floating point far from the sources. A solver's time only grows: a
    /// query that lengthens it answers later queries with the longer time.
    /// Default true.
    pub adapt_time: bool,
    /// Stabilization weight λ of the Laplacian (Eq. 13). Default 1/3, not the
    /// paper's λ = 1 (the most accurate for Poisson problems, Fig. 4): the
    /// entry of the Laplacian between opposite corners of a square is λ − 1/2,
    /// so for λ > 1/2 it is positive and short-time heat turns negative, and at
    /// λ = 1/3 a grid of squares gets the isotropic nine-point stencil. On the
    /// shared meshes this gives the most accurate distances.
    pub lambda: f64,
    /// Relative residual of the iterative solves (the Poisson step of
    /// components too large to factor it, and steps whose factorization met
    /// a pivot at rounding level). Default 1e-10.
    pub tolerance: f64,
}

impl Default for GeodesicOptions {
    fn default() -> Self {
        Self { time_factor: 0.5, adapt_time: true, lambda: 1.0 / 3.0, tolerance: 1e-10 }
    }
}

/// How many times a solver may double its heat time (up to 64 times the
/// shortest time).
pub const MAX_HEAT_LENGTHENINGS: u32 = 6;

/// The share of a component's area (vertex areas) on which a query's heat
/// may be negative before [`GeodesicOptions::adapt_time`] doubles the time:
/// 0.5%. A few wrongly turned gradients far from the sources cost less
/// accuracy than the smoothing of a doubled time. Measured from vertex 0
/// against exact polyhedral geodesics (mean, 99th percentile and largest
/// error, of the largest distance): wingnut, negative on 0.2% of its area at
/// time factor 2, has errors 0.0164, 0.034, 0.041 there and 0.0196, 0.056,
/// 0.067 at 4; the mountain (0.3% at 2) 0.0024, 0.012, 0.020 against
/// 0.0040, 0.016, 0.020. Where more is negative the distance is worse than
/// at the doubled time: Blub at time factor 1 (1.4%) 0.0086, 0.135, 0.165
/// against 0.0060, 0.020, 0.026 at 2; the scan-like mesh at 2 (1.0%)
/// 0.0045, 0.047, 0.100 against 0.0032, 0.012, 0.013 at 4.
pub const NEGATIVE_HEAT_AREA: f64 = 0.005;

/// Heat this small anywhere lengthens the time ([`GeodesicOptions::adapt_time`]):
/// 10⁻²⁸⁰, some 28 orders of magnitude above the smallest normal number, below
/// which values lose their digits and then become zero, where the distance
/// has no direction. Measured at the default time: on a strip of 700 × 4
/// squares the distance is off by up to 136 edge lengths at the far end
/// (0.75 at the time doubled twice); on a 399k-vertex cube sphere
/// 1.2% of the heat is below 10⁻³⁰⁰, and the mean error against the
/// great-circle distance, from two sources, is 0.0055 and 0.0084 (0.0033 and
/// 0.0050 at the doubled time).
pub const HEAT_FLOOR: f64 = 1e-280;

/// A factored heat step is negative where any value is below zero: its far
/// field, however small, is what orients the distant faces. An iterative heat
/// step is accurate only to its tolerance, so there heat below −10 ·
/// tolerance · max u counts.
const ITERATIVE_NEGATIVE_HEAT: f64 = 10.0;

/// The mean length of the face edges (each face's edges counted once per
/// face), 0 for a mesh without faces.
pub fn mean_edge_length(mesh: &PolyMesh) -> f64 {
    let x = mesh.positions();
    let (mut total, mut count) = (0.0, 0usize);
    for face in mesh.faces() {
        for (i, &a) in face.iter().enumerate() {
            let b = face[(i + 1) % face.len()];
            total += (x[a as usize] - x[b as usize]).norm();
            count += 1;
        }
    }
    if count == 0 {
        0.0
    } else {
        total / count as f64
    }
}

/// Approximate geodesic distance from the `sources` to every vertex. Each
/// face-connected component is solved by itself (its own heat time): `+∞` on
/// components without a source, `NaN` at vertices in no face. For several
/// queries on one mesh, keep a [`GeodesicSolver`].
pub fn geodesic_distance(mesh: &PolyMesh, sources: &[usize], options: &GeodesicOptions) -> Result<Vec<f64>> {
    GeodesicSolver::new(mesh, options)?.distance(mesh, sources)
}

/// Components of at most this many vertices factor their Poisson step too
/// (a second sparse Cholesky factor, from the heat step's analysis; each has
/// about 75 entries per vertex); larger ones solve it by multigrid CG, to
/// [`GeodesicOptions::tolerance`], which is accurate: the Poisson solution
/// is of the size of the distance everywhere.
pub const DIRECT_GEODESIC_VERTICES: usize = 150_000;

/// Components of at most this many vertices factor their heat step (sparse
/// Cholesky of M + t L); larger ones solve it by IC(0) CG.
///
/// The heat step must be factored for the distance to be accurate far from
/// the sources. There the heat is smaller than its peak by many orders of
/// magnitude (at the default time, about e⁻¹·³ per edge ring), and the
/// normalized gradient X = −∇u/|∇u| takes its direction from those values
/// however small they are. A factored solve resolves them; an iterative
/// solve stops at a residual relative to the peak, below which its far
/// field is noise, and its distance turns the wrong way there. Measured against the
/// great-circle distance on a 173k-vertex cube sphere, from two sources:
/// mean error 0.0234 and 0.0527 with the heat step by CG, 0.0056 and 0.0090
/// with the factored step. So CG solves the heat step only beyond this
/// size, where the factor's time and memory grow large (natively, a first
/// query takes 5.5 s and 0.85 GB on a 399k-vertex cube sphere, 28 s and
/// 2.2 GB on a 999k one), and its distance is that less accurate.
pub const DIRECT_GEODESIC_HEAT_VERTICES: usize = 500_000;

/// On a factored component, queries with at most this many sources solve
/// the Poisson step on the pinned Laplacian's factor, one more pair of
/// triangular solves per source; more sources refactor the Laplacian with
/// them held (on the same analysis), which costs about as much as that many
/// solves (measured natively, a refactorization takes 7–11 solves' time
/// from 3k to 112k vertices). Both are exact.
pub const PINNED_POISSON_SOURCES: usize = 10;

/// The heat method prepared for repeated queries on one mesh, per
/// face-connected component, on its first query: a component of at most
/// [`DIRECT_GEODESIC_VERTICES`] keeps sparse Cholesky factors of the heat
/// operator M + t L and of the pinned Laplacian (one symbolic analysis for
/// both), so a query costs a few triangular solves, a gradient and a
/// divergence. A component of up to [`DIRECT_GEODESIC_HEAT_VERTICES`] keeps
/// the factor of its heat operator and a multigrid hierarchy for its
/// Poisson step; a larger one, IC(0) and multigrid.
pub struct GeodesicSolver {
    options: GeodesicOptions,
    components: crate::mesh::Components,
    parts: Vec<Option<PartSolver>>,
    /// (vertices, faces) of the mesh it was built for.
    counts: (usize, usize),
}

/// What one connected component keeps between queries.
struct PartSolver {
    operators: Operators,
    /// The factor the component's coordinates were divided by for its
    /// operators ([`PolyMesh::at_safe_scale`]): the distance scales with it.
    scale: f64,
    /// The shortest heat time, `time_factor` · h².
    shortest_time: f64,
    /// How many times the heat time was doubled.
    lengthenings: u32,
    solves: PartSolves,
}

/// A component's operators.
struct Operators {
    laplacian: Csr,
    masses: Vec<f64>,
    gradient: Csr,
    face_areas: Vec<f64>,
}

/// How a component's two linear systems are solved.
struct PartSolves {
    heat: HeatStep,
    poisson: PoissonStep,
}

/// The heat step's solver.
enum HeatStep {
    /// The factor of M + t L.
    Factored(Box<SparseCholesky>),
    /// Too large to factor, or pivots at rounding level: IC(0) CG.
    Iterative(Box<PreparedSolver>),
}

/// The Poisson step's solver.
enum PoissonStep {
    /// The pinned Laplacian's factor.
    Factored(Box<PinnedPoisson>),
    /// Too large to factor, or pivots at rounding level: multigrid CG.
    Iterative(Box<PreparedSolver>),
}

/// The factor of the pinned Laplacian P = L + L_pp e_p e_pᵀ (p the vertex
/// of the largest L_pp; positive definite on a connected mesh), and L
/// written on the pattern P was analysed for when that is not L's own (the
/// heat operator's, when its sum dropped entries that cancelled); `None`
/// when the component's Laplacian has the factor's pattern, as it does
/// when all its vertices are in faces: no second copy of L is kept.
struct PinnedPoisson {
    factor: SparseCholesky,
    on_factor_pattern: Option<Csr>,
}

impl PinnedPoisson {
    /// L on the factor's pattern: the component's own `laplacian` unless it had to be written on another.
    fn laplacian<'a>(&'a self, laplacian: &'a Csr) -> &'a Csr {
        self.on_factor_pattern.as_ref().unwrap_or(laplacian)
    }

    /// L φ = b with φ = 0 at the sources, on a refactorization of L with
    /// the sources' rows and columns reduced to their diagonal (L_FF on the
    /// free vertices F, positive definite when there is a source) on P's
    /// analysis, whose pattern holds it. The sources' rows are decoupled
    /// from the rest: whatever b says there changes only their own values,
    /// set to 0 after.
    /// `laplacian` is the component's L.
    fn solve_held(&self, laplacian: &Csr, b: &[f64], sources: &[usize]) -> std::result::Result<Vec<f64>, crate::error::SolveError> {
        let mut matrix = self.laplacian(laplacian).clone();
        let mut held = vec![false; matrix.rows()];
        for &s in sources {
            held[s] = true;
        }
        for (i, mut row) in matrix.outer_iterator_mut().enumerate() {
            for (j, value) in row.iter_mut() {
                if i != j && (held[i] || held[j]) {
                    *value = 0.0;
                }
            }
        }
        let mut phi = self.factor.refactored(&matrix)?.solve(b)?;
        for &s in sources {
            phi[s] = 0.0;
        }
        Ok(phi)
    }
}

impl GeodesicSolver {
    /// Checks the mesh and the options; operators are built on first use.
    pub fn new(mesh: &PolyMesh, options: &GeodesicOptions) -> Result<Self> {
        mesh.require_solvable("the geodesic distance", 1)?;
        if !(options.time_factor > 0.0 && options.time_factor.is_finite()) {
            return Err(Error::InvalidArgument(format!("time factor must be positive, got {}", options.time_factor)));
        }
        dec::check_lambda(options.lambda)?;
        let components = mesh.components();
        let parts = (0..components.len()).map(|_| None).collect();
        Ok(Self { options: options.clone(), components, parts, counts: (mesh.vertex_count(), mesh.face_count()) })
    }

    /// The options it was prepared with.
    pub fn options(&self) -> &GeodesicOptions {
        &self.options
    }

    /// How many components answer their queries from factors (of both steps).
    pub fn factored_components(&self) -> usize {
        let both = |s: &PartSolves| matches!((&s.heat, &s.poisson), (HeatStep::Factored(_), PoissonStep::Factored(_)));
        self.parts.iter().flatten().filter(|p| both(&p.solves)).count()
    }

    /// How many components solve their heat step by a factor (see
    /// [`DIRECT_GEODESIC_HEAT_VERTICES`]).
    pub fn factored_heat_steps(&self) -> usize {
        self.parts.iter().flatten().filter(|p| matches!(p.solves.heat, HeatStep::Factored(_))).count()
    }

    /// The time factor each component's heat step uses now (t / h²), `None`
    /// for a component not queried yet: `time_factor` · 2^k after k
    /// lengthenings.
    pub fn time_factors(&self) -> Vec<Option<f64>> {
        self.parts.iter().map(|p| p.as_ref().map(|p| self.options.time_factor * doubling(p.lengthenings))).collect()
    }

    /// The distance from `sources` on `mesh` (the mesh it was built for), as [`geodesic_distance`].
    pub fn distance(&mut self, mesh: &PolyMesh, sources: &[usize]) -> Result<Vec<f64>> {
        let nv = mesh.vertex_count();
        if self.counts != (nv, mesh.face_count()) {
            return Err(Error::InvalidArgument("this geodesic solver was built for another mesh".into()));
        }
        if sources.is_empty() {
            return Err(Error::InvalidArgument("geodesic distance needs at least one source vertex".into()));
        }
        if let Some(&s) = sources.iter().find(|&&s| s >= nv) {
            return Err(Error::InvalidArgument(format!("source vertex {s} does not exist (the mesh has {nv} vertices)")));
        }
        let (per_part, outside) = self.components.distribute(sources.iter().map(|&s| (s, ())));
        if let Some(&(s, ())) = outside.first() {
            return Err(Error::InvalidArgument(format!("source vertex {s} belongs to no face, so no distance can start there")));
        }
        let mut values = Vec::with_capacity(per_part.len());
        for (p, given) in per_part.iter().enumerate() {
            let part = self.components.parts()[p].mesh(mesh);
            if given.is_empty() {
                values.push(vec![f64::INFINITY; part.vertex_count()]);
                continue;
            }
            if self.parts[p].is_none() {
                self.parts[p] = Some(PartSolver::new(part, &self.options)?);
            }
            let solver = self.parts[p].as_mut().ok_or_else(|| Error::InvalidArgument("internal: no part solver".into()))?;
            let mut local: Vec<usize> = given.iter().map(|&(s, ())| s).collect();
            local.sort_unstable();
            local.dedup();
            match solver.distance(&local, &self.options) {
                Ok(mut distance) => {
                    distance.iter_mut().for_each(|d| *d *= solver.scale);
                    values.push(distance)
                }
                Err(e) => {
                    // Whatever the failed query left half-changed is rebuilt by the next one.
                    self.parts[p] = None;
                    return Err(e);
                }
            }
        }
        Ok(self.components.scatter_vertices(&values, f64::NAN))
    }
}

impl PartSolver {
    fn new(mesh: &PolyMesh, options: &GeodesicOptions) -> Result<Self> {
        let (mesh, scale) = mesh.at_safe_scale()?;
        let mesh = mesh.as_ref();
        let (laplacian, frames) = dec::laplacian_and_frames(mesh, options.lambda)?;
        let h = mean_edge_length(mesh);
        let shortest_time = options.time_factor * h * h;
        let gradient = dec::gradient_from_frames(mesh, &frames);
        let masses = dec::vertex_areas_from_frames(mesh, &frames);
        let face_areas = frames.iter().map(|frame| frame.area).collect();
        let operators = Operators { laplacian, masses, gradient, face_areas };
        let solves = operators.prepared(shortest_time)?;
        Ok(Self { operators, scale, shortest_time, lengthenings: 0, solves })
    }

    /// Heat step (M + t L) u = δ (t lengthened while u is negative on more
    /// than [`NEGATIVE_HEAT_AREA`] of the area, when adapting), normalized
    /// face gradients X = −∇u/|∇u|, then L φ = Gᵗ A X with φ = 0 at the sources.
    fn distance(&mut self, sources: &[usize], options: &GeodesicOptions) -> Result<Vec<f64>> {
        let nv = self.operators.masses.len();
        let pcg = PcgOptions { tolerance: options.tolerance, ..PcgOptions::default() };
        let mut delta = vec![0.0; nv];
        for &s in sources {
            delta[s] = 1.0;
        }
        let area: f64 = self.operators.masses.iter().sum();
        // Each query starts cold: the previous source's solution is no better a guess than zero.
        let cold = || PreparedSolve { cold: true, ..Default::default() };
        let u = loop {
            let (u, negative) = match &mut self.solves.heat {
                HeatStep::Factored(heat) => (heat.solve(&delta)?, 0.0),
                HeatStep::Iterative(heat) => (heat.solve_with(&delta, &pcg, cold())?.x, ITERATIVE_NEGATIVE_HEAT * options.tolerance),
            };
            let largest = u.iter().fold(0.0f64, |m, &x| m.max(x));
            let masses = &self.operators.masses;
            let negative_area: f64 = u.iter().zip(masses).filter(|&(&x, _)| x < -negative * largest).map(|(_, &a)| a).sum();
            let underflowing = u.iter().any(|x| x.abs() < HEAT_FLOOR);
            let settled = negative_area <= NEGATIVE_HEAT_AREA * area && !underflowing;
            if !options.adapt_time || self.lengthenings >= MAX_HEAT_LENGTHENINGS || settled {
                break u;
            }
            let lengthenings = self.lengthenings + 1;
            let heat = self.operators.heat(self.shortest_time * doubling(lengthenings));
            let refactored = match &mut self.solves.heat {
                HeatStep::Factored(factor) => match factor.refactor(&heat) {
                    // A sum that cancelled to a different pattern: analyse it anew.
                    Err(crate::error::SolveError::DimensionMismatch(_)) => SparseCholesky::new(&heat).map(|f| **factor = f),
                    other => other,
                },
                HeatStep::Iterative(solver) => heat_solver(heat.clone()).map(|p| **solver = p),
            };
            // A pivot at rounding level: the heat step goes on iteratively, as it would have from the start.
            if refactored.is_err() {
                self.solves.heat = HeatStep::Iterative(Box::new(heat_solver(heat)?));
            }
            self.lengthenings = lengthenings;
        };
        let ops = &self.operators;
        let b = ops.divergence_of_normalized_gradient(&u);
        let mut fixed = vec![None; nv];
        for &s in sources {
            fixed[s] = Some(0.0);
        }
        match &mut self.solves.poisson {
            PoissonStep::Factored(poisson) if sources.len() <= PINNED_POISSON_SOURCES => factored_poisson(&poisson.factor, &b, sources),
            PoissonStep::Factored(poisson) => match poisson.solve_held(&ops.laplacian, &b, sources) {
                Ok(phi) => Ok(phi),
                // A refactorization with the sources held that met pivots at rounding level.
                Err(_) => Ok(super::poisson::solve_with_fixed(&ops.laplacian, &b, &fixed, PreconditionerKind::Amg, &pcg)?.x),
            },
            PoissonStep::Iterative(poisson) => Ok(poisson.solve_with(&b, &pcg, PreparedSolve { fixed: Some(&fixed), ..cold() })?.x),
        }
    }
}

impl Operators {
    /// M + t L, on L's pattern when L stores every diagonal entry (it does
    /// for every vertex of a face), so that the heat operators of all times
    /// and the pinned Laplacian share one analysis; else the general sum.
    fn heat(&self, time: f64) -> Csr {
        let mut heat = &self.laplacian * time;
        for (v, &mass) in self.masses.iter().enumerate() {
            match heat.get_mut(v, v) {
                Some(entry) => *entry += mass,
                None => return &diagonal(&self.masses) + &(&self.laplacian * time),
            }
        }
        heat
    }

    /// The solves of a component at heat time `time`: the heat step
    /// factored up to [`DIRECT_GEODESIC_HEAT_VERTICES`], the Poisson step up
    /// to [`DIRECT_GEODESIC_VERTICES`], preconditioners beyond and where a
    /// factorization meets pivots at rounding level (nearly degenerate meshes).
    fn prepared(&self, time: f64) -> Result<PartSolves> {
        let heat = self.heat(time);
        let n = heat.rows();
        let factor = if n <= DIRECT_GEODESIC_HEAT_VERTICES { SparseCholesky::new(&heat).ok() } else { None };
        let poisson_factor = factor.as_ref().filter(|_| n <= DIRECT_GEODESIC_VERTICES).and_then(|f| self.factored_poisson(f, &heat).ok());
        let poisson = match poisson_factor {
            Some(factor) => PoissonStep::Factored(Box::new(factor)),
            None => PoissonStep::Iterative(Box::new(PreparedSolver::new(
                self.laplacian.clone(),
                PreconditionerKind::Amg,
                &AmgOptions::default(),
            )?)),
        };
        let heat = match factor {
            Some(factor) => HeatStep::Factored(Box::new(factor)),
            None => HeatStep::Iterative(Box::new(heat_solver(heat)?)),
        };
        Ok(PartSolves { heat, poisson })
    }

    /// The factor of the pinned Laplacian on the analysis of the heat
    /// operator's factor `heat` (of `heat_matrix`): M + t L has L's pattern
    /// ([`Operators::heat`]); the general sum's pattern holds L's nonzero
    /// entries, and L is written on it; a second analysis only if it does
    /// not fit. L is pinned at its largest diagonal entry, doubled.
    fn factored_poisson(&self, heat: &SparseCholesky, heat_matrix: &Csr) -> std::result::Result<PinnedPoisson, crate::error::SolveError> {
        let shared = on_pattern(heat_matrix, &self.laplacian);
        let shares_pattern = shared.is_some();
        // L itself (borrowed) unless it had to be written on the heat operator's pattern.
        let on_factor_pattern = match shared {
            Some(std::borrow::Cow::Owned(written)) => Some(written),
            _ => None,
        };
        let laplacian = on_factor_pattern.as_ref().unwrap_or(&self.laplacian);
        let mut pinned_laplacian = laplacian.clone();
        let p = pinned_vertex(laplacian);
        if let Some(entry) = pinned_laplacian.get_mut(p, p) {
            *entry *= 2.0;
        }
        let factor = if shares_pattern { heat.refactored(&pinned_laplacian)? } else { SparseCholesky::new(&pinned_laplacian)? };
        Ok(PinnedPoisson { factor, on_factor_pattern })
    }

    /// Gᵗ A X for the normalized face gradients X = −∇u/|∇u| (zero where ∇u vanishes).
    fn divergence_of_normalized_gradient(&self, u: &[f64]) -> Vec<f64> {
        let grad = mul_vec(&self.gradient, u);
        let mut weighted = vec![0.0; grad.len()];
        for (f, &area) in self.face_areas.iter().enumerate() {
            let v = Vector3::new(grad[3 * f], grad[3 * f + 1], grad[3 * f + 2]);
            // Far from the sources the heat, and its gradient, can be below
            // 1e-154, whose square underflows: v is scaled to its largest
            // component before it is normalized.
            let largest = v.amax();
            if largest > 0.0 && largest.is_finite() {
                let v = v / largest;
                weighted[3 * f..3 * f + 3].copy_from_slice((-v / v.norm() * area).as_slice());
            }
        }
        // The divergence Gᵗ, applied as G's transpose.
        mul_transpose_vec(&self.gradient, &weighted)
    }
}

/// The vertex at whose diagonal entry the Laplacian is pinned: the largest.
fn pinned_vertex(laplacian: &Csr) -> usize {
    let diagonal = crate::sparse::diagonal_of(laplacian);
    (0..diagonal.len()).max_by(|&a, &b| diagonal[a].total_cmp(&diagonal[b])).unwrap_or(0)
}

/// 2^k: the heat time after k doublings, in units of the shortest.
fn doubling(k: u32) -> f64 {
    f64::from(1u32 << k)
}

/// The iterative heat step: IC(0)-preconditioned CG on M + t L, which is well conditioned.
fn heat_solver(heat: Csr) -> std::result::Result<PreparedSolver, crate::error::SolveError> {
    PreparedSolver::new(heat, PreconditionerKind::IncompleteCholesky, &AmgOptions::default())
}

/// L φ = b with φ = 0 at the k sources, from the factor of the pinned
/// Laplacian P = L + L_pp e_p e_pᵀ: for a compatible right-hand side
/// (Σ = 0), P⁻¹ v solves L φ = v with φ_p = 0. The solution is
/// P⁻¹ (b + Σ r_s e_s) + c 1, the reactions r (Σ r = 0) and the shift c
/// from the k + 1 conditions φ_s = 0; one source needs only the shift.
fn factored_poisson(laplacian: &SparseCholesky, b: &[f64], sources: &[usize]) -> Result<Vec<f64>> {
    let mut phi = laplacian.solve(b)?;
    let k = sources.len();
    let mut shift = -phi[sources[0]];
    if k > 1 {
        let responses: Vec<Vec<f64>> = sources
            .iter()
            .map(|&s| {
                let mut e = vec![0.0; b.len()];
                e[s] = 1.0;
                laplacian.solve(&e)
            })
            .collect::<std::result::Result<_, _>>()?;
        let mut system = nalgebra::DMatrix::<f64>::zeros(k + 1, k + 1);
        let mut rhs = nalgebra::DVector::<f64>::zeros(k + 1);
        for (j, &sj) in sources.iter().enumerate() {
            for (i, response) in responses.iter().enumerate() {
                system[(j, i)] = response[sj];
            }
            system[(j, k)] = 1.0;
            system[(k, j)] = 1.0;
            rhs[j] = -phi[sj];
        }
        let solution = system
            .lu()
            .solve(&rhs)
            .ok_or_else(|| Error::InvalidArgument("geodesic distance: the sources' conditions are singular (a repeated source?)".into()))?;
        for (i, response) in responses.iter().enumerate() {
            for (x, r) in phi.iter_mut().zip(response) {
                *x += solution[i] * r;
            }
        }
        shift = solution[k];
    }
    for x in &mut phi {
        *x += shift;
    }
    for &s in sources {
        phi[s] = 0.0;
    }
    Ok(phi)
}

/// The entries of `values` written on the pattern of `pattern` (zeros where
/// `values` has none), or None when `values` has a nonzero entry outside it
/// (sums such as M + t L drop the entries that cancel to zero); `values`
/// itself, borrowed, when it has that pattern already.
fn on_pattern<'a>(pattern: &Csr, values: &'a Csr) -> Option<std::borrow::Cow<'a, Csr>> {
    if pattern.indptr().raw_storage() == values.indptr().raw_storage() && pattern.indices() == values.indices() {
        return Some(std::borrow::Cow::Borrowed(values));
    }
    let indptr = pattern.indptr().raw_storage().to_vec();
    let indices = pattern.indices();
    let mut data = vec![0.0; pattern.nnz()];
    for (i, row) in values.outer_iterator().enumerate() {
        let (start, end) = (indptr[i] as usize, indptr[i + 1] as usize);
        for (j, &v) in row.iter().filter(|(_, &v)| v != 0.0) {
            let k = indices[start..end].binary_search(&(j as u32)).ok()?;
            data[start + k] = v;
        }
    }
    crate::sparse::csr_from_raw((pattern.rows(), pattern.cols()), indptr, indices.to_vec(), data).ok().map(std::borrow::Cow::Owned)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{cut_hole, torus, TorusTiling};

    /// The Poisson step with many sources, on the refactorization that holds
    /// them, is the solution the pinned factor gives through the sources'
    /// responses (the path of few sources, exact for any number): two exact
    /// methods that share nothing but L.
    #[test]
    fn many_sources_held_in_a_refactorization_solve_the_poisson_step_exactly() {
        let (mesh, _, _) = cut_hole(&torus(2.0, 0.7, 40, 18, TorusTiling::ShearedQuads), 100, 30);
        let options = GeodesicOptions::default();
        let part = PartSolver::new(&mesh, &options).unwrap();
        let (HeatStep::Factored(heat), PoissonStep::Factored(poisson)) = (&part.solves.heat, &part.solves.poisson) else {
            panic!("a small component factors both steps");
        };
        let nv = mesh.vertex_count();
        // The pinned vertex left free, where a held matrix that kept the pin would differ.
        let pinned = pinned_vertex(poisson.laplacian(&part.operators.laplacian));
        let sources: Vec<usize> = (0..40).map(|i| (i * 97 + 13) % nv).filter(|&s| s != pinned).collect();
        assert!(sources.len() > PINNED_POISSON_SOURCES);
        let mut delta = vec![0.0; nv];
        for &s in &sources {
            delta[s] = 1.0;
        }
        let b = part.operators.divergence_of_normalized_gradient(&heat.solve(&delta).unwrap());
        let held = poisson.solve_held(&part.operators.laplacian, &b, &sources).unwrap();
        let responses = factored_poisson(&poisson.factor, &b, &sources).unwrap();
        let largest = responses.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let gap = held.iter().zip(&responses).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) / largest;
        eprintln!("{} sources: held and pinned solutions differ by {gap:.1e} of the largest", sources.len());
        assert!(gap < 1e-11, "relative gap {gap}");
        assert!(sources.iter().all(|&s| held[s] == 0.0));
    }
}
