//! Smoothest n-direction fields (Knöppel, Crane, Pinkall, Schröder 2013) with
//! the polygonal vector Laplacian of §5.3 and n-th powers of the connection
//! (§5.4), and their singularities (Fig. 5, Fig. 12).
//!
//! A field is represented per vertex by u_v ∈ ℝ² in the frame T_v: the n-th
//! power of any of its n unit directions. Globally smoothest fields are the
//! smallest eigenvector of L^∇ u = σ M u; with constraints, constrained
//! vertices take the given direction exactly and the rest minimizes uᵗ L^∇ u.
//!
//! Commentary: a kept [`DirectionFieldSolver`] is an editor's, whose hard
//! constraints change by a stroke at a time. Its first constrained solve
//! runs multigrid CG, as a single call should; from the second on (the
//! solver is being edited with) a component of [`AUTO_FACTORED_FIELD_VERTICES`]
//! is solved with a sparse Cholesky factor of L^∇ with the constrained
//! vertices pinned ([`PinnedCholesky`]), made once: a stroke drawn or undone
//! is a border of a few dozen vertices on that factor, two triangular
//! solves and a small dense system, where warm-started CG needs a few dozen
//! V-cycles.

use crate::dec;
use crate::error::{Error, Result};
use crate::mesh::{Components, PolyMesh};
use crate::solve::{
    pcg_with, smallest_eigenpairs_with, smallest_hermitian_eigenpair, smallest_hermitian_eigenpair_corrected, AmgOptions, EigenOptions,
    LinearSolver, PcgControl, PcgOptions, PinnedCholesky, PreparedSolve, PreparedSolver,
};
use crate::sparse::{diagonal, hermitian_from_lower};
use crate::vector::{minimal_rotation, rotation_angle, vector_laplacian_complex, Connection};
use nalgebra::{Vector2, Vector3};
use std::f64::consts::{PI, TAU};

/// Options of [`smoothest_direction_field`].
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionFieldOptions {
    /// n: 1 for vector fields, 2 for line fields, 4 for cross fields, 6 … (1 to 12).
    pub degree: u32,
    /// Stabilization weight λ of the vector Laplacian (Eq. 20). Default 1.
    pub lambda: f64,
    /// Directions (world space; projected to the tangent plane) at vertices.
    pub constraints: Vec<(usize, Vector3<f64>)>,
    /// `None`: constraints are met exactly. `Some(w)`: soft alignment, minimizing
    /// uᵗ L^∇ u + w Σ_c a_c |u_c − ĉ|².
    pub alignment_weight: Option<f64>,
    /// Convergence tolerance: the relative residual of the linear solve
    /// with constraints (default [`LINEAR_TOLERANCE`]), the relative
    /// eigen-residual of the smallest eigenvector without (default
    /// [`EIGEN_TOLERANCE`]; that solve also stops once the energy changed by
    /// at most min(1e-8, tolerance) relative in each of four iterations and
    /// the residual stopped growing, see [`EigenOptions::energy_tolerance`]). `None`
    /// takes the default of the path. A factored solve is exact and ignores it.
    pub tolerance: Option<f64>,
    /// How hard constraints are solved: `Direct` by a sparse Cholesky factor
    /// of L^∇ with the constrained vertices pinned, kept for the next solves;
    /// `Multigrid` by warm-started multigrid CG; `Auto` (default) by CG for a
    /// solver's first constrained solve and by the factor from its second on,
    /// for components of [`AUTO_FACTORED_FIELD_VERTICES`] vertices (see the
    /// module notes), by CG otherwise. Soft constraints and the unconstrained
    /// field always use multigrid.
    pub solver: LinearSolver,
}

/// Components (vertices) whose hard-constrained re-solves
/// [`LinearSolver::Auto`] factors. The upper end is the other factored
/// applications' limit, beyond which a factor of L^∇ (about 60 complex
/// entries per vertex) would crowd the memory. Below the lower end,
/// warm-started CG re-solves a stroke in a few milliseconds (in wasm,
/// 11–19 ms on Blub's 7k vertices, 13 ms on a 10k cube sphere) and the
/// factor would save less per stroke than its one-time cost over a session
/// of a few strokes (Blub: 32 ms to factor, 5 ms a stroke after); above it
/// the factor pays after a few strokes (the mountain's 25.6k: 105 ms, then
/// 15 ms a stroke against CG's 26 ms) or after one (the 112k scan-like
/// mesh: 1.25 s, then 79 ms against 431 ms).
pub const AUTO_FACTORED_FIELD_VERTICES: std::ops::RangeInclusive<usize> = 20_000..=150_000;

/// Largest component whose unconstrained (eigen-) solve keeps the
/// multigrid's block sweeps over strongly coupled aggregates. On a small
/// mesh with elongated faces they pay: wingnut (3k vertices, a quarter of
/// them in blocks) takes 19 LOBPCG iterations instead of 25 (from a generic
/// start vector 31 instead of 41), and the whole field, reading the OBJ
/// included, 8% fewer instructions. On the 112k-vertex scan-like mesh (30%
/// in blocks) they save none, 57 either way (from a generic start 54
/// against 58, for about the same instruction count), and its V-cycle no
/// longer fits in cache, where the blocks' scattered reads cost more than
/// their instructions (6% more time, measured from a generic start). The
/// mountain (25.6k) is even: 26 iterations either way.
const EIGEN_BLOCK_SWEEP_VERTICES: usize = 50_000;

/// Default relative residual of the constrained (linear) solve.
pub const LINEAR_TOLERANCE: f64 = 1e-9;

/// Relative change of the smoothest field's energy per eigen-solver
/// iteration below which the unconstrained solve counts it as settled (at
/// most its tolerance; see [`EigenOptions::energy_tolerance`]).
const ENERGY_TOLERANCE: f64 = 1e-8;

/// Block vectors of the unconstrained eigen-solve beyond the one wanted. The
/// real form of the complex operator pairs every eigenvalue (u and i·u), so
/// a block of two spans the pair; a larger block converges in about as many
/// iterations on these spectra while its Rayleigh–Ritz and
/// orthogonalization work grows with the square of the block (measured: 2–2.5×
/// slower with four extra vectors, on cube spheres, tori and scans).
const EXTRA_BLOCK_VECTORS: usize = 1;

/// Default relative eigen-residual of the unconstrained solve: the field's
/// energy is then within ~1e-10 of the minimum, and clustered spectra
/// (symmetric meshes) converge slowly below it.
pub const EIGEN_TOLERANCE: f64 = 1e-5;

impl Default for DirectionFieldOptions {
    fn default() -> Self {
        Self { degree: 1, lambda: 1.0, constraints: Vec::new(), alignment_weight: None, tolerance: None, solver: LinearSolver::Auto }
    }
}

/// A face around which the field turns: index = winding / degree (in turns).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singularity {
    /// Face id.
    pub face: usize,
    /// Integer winding of the n-th power representation around the face.
    pub winding: i32,
    /// The index winding / n (a multiple of 1/n).
    pub index: f64,
}

/// A computed n-direction field.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectionField {
    /// n.
    pub degree: u32,
    /// One unit world-space representative direction per vertex: of the n
    /// directions of the solved field, the first in the vertex frame, or at
    /// a constrained vertex the one nearest the constraint (with hard
    /// constraints that is the given direction, projected and normalized).
    pub directions: Vec<Vector3<f64>>,
    /// The n-th power representation u_v in T_v (the solved unknowns).
    pub power: Vec<Vector2<f64>>,
    /// Faces with non-zero index.
    pub singularities: Vec<Singularity>,
    /// Iterations of the solve (CG with constraints, LOBPCG without; 0 for a factored solve).
    pub iterations: usize,
}

fn unit_tangent(connection: &Connection, v: usize, d: &Vector3<f64>) -> Result<Vector2<f64>> {
    let local = connection.vertex_frames[v].transpose() * d;
    if !d.iter().all(|c| c.is_finite()) || local.norm() <= 1e-12 * d.norm().max(f64::MIN_POSITIVE) || local.norm() == 0.0 {
        return Err(Error::InvalidArgument(format!("the constraint direction at vertex {v} is not finite or is normal to the surface")));
    }
    Ok(local.normalize())
}

/// The n-th power representation of a unit direction u (angle × n), as solved for.
pub fn power_of(u: &Vector2<f64>, n: u32) -> Vector2<f64> {
    let angle = u.y.atan2(u.x) * n as f64;
    Vector2::new(angle.cos(), angle.sin())
}

/// The unit direction of angle arg(u) / n in the frame (the first of the n
/// directions whose n-th power is u), or (1, 0) for u = 0. For n a power of
/// two it takes principal square roots instead of atan2, cos and sin, which
/// dominate an interactive re-solve's time outside CG.
fn root_of(u: &Vector2<f64>, n: u32) -> Vector2<f64> {
    let length = crate::numeric::length_2d(u.x, u.y);
    if !(length > 0.0) {
        return Vector2::new(1.0, 0.0);
    }
    if !n.is_power_of_two() {
        let theta = u.y.atan2(u.x) / n as f64;
        return Vector2::new(theta.cos(), theta.sin());
    }
    let mut root = u / length;
    for _ in 0..n.trailing_zeros() {
        root = principal_sqrt(&root);
    }
    root
}

/// Of the n directions whose n-th power is along u, the one nearest the
/// unit vector `near`.
fn nearest_root(u: &Vector2<f64>, n: u32, near: &Vector2<f64>) -> Vector2<f64> {
    let first = root_of(u, n);
    let step = TAU / n as f64;
    (0..n)
        .map(|k| {
            let (s, c) = (k as f64 * step).sin_cos();
            Vector2::new(c * first.x - s * first.y, s * first.x + c * first.y)
        })
        .max_by(|a, b| a.dot(near).total_cmp(&b.dot(near)))
        .unwrap_or(first)
}

/// √(c + i s) for c² + s² = 1, argument in (−π/2, π/2] as atan2's half:
/// each part from the one that does not cancel.
fn principal_sqrt(unit: &Vector2<f64>) -> Vector2<f64> {
    let (c, s) = (unit.x, unit.y);
    if c >= 0.0 {
        let re = ((1.0 + c) / 2.0).sqrt();
        Vector2::new(re, s / (2.0 * re))
    } else {
        let im = ((1.0 - c) / 2.0).sqrt().copysign(s);
        Vector2::new(s / (2.0 * im), im)
    }
}

/// Computes the smoothest n-direction field, optionally through constraints.
/// For repeated solves on one mesh (an editor), keep a [`DirectionFieldSolver`].
pub fn smoothest_direction_field(mesh: &PolyMesh, options: &DirectionFieldOptions) -> Result<DirectionField> {
    DirectionFieldSolver::new(mesh, options.degree, options.lambda)?.solve(mesh, options)
}

/// Everything about a smoothest-field problem that does not depend on the
/// constraints, per face-connected component: the connection, the
/// n-direction vector Laplacian L^∇ (Eq. 20 with R^n), the lumped mass, and
/// a 2×2-block multigrid hierarchy of L^∇ + s M that preconditions the CG
/// and LOBPCG solves (hard constraints by masking, soft ones with the
/// penalty added, none by LOBPCG). The last solution warm-starts the next,
/// so re-solving after a constraint edit costs a few V-cycles; or, with
/// [`DirectionFieldOptions::solver`] (Auto from the second constrained solve
/// on components of [`AUTO_FACTORED_FIELD_VERTICES`]), hard constraints are
/// solved on a kept factor of L^∇ (see the module notes).
///
/// Each component is solved by itself: through its constraints when it has
/// some, else as the smoothest field of that component (the smallest
/// eigenvector). Vertices in no face get `NaN` directions and powers.
#[derive(Debug)]
pub struct DirectionFieldSolver {
    degree: u32,
    lambda: f64,
    vertex_count: usize,
    components: Components,
    parts: Vec<ComponentSolver>,
}

impl DirectionFieldSolver {
    /// Builds the connection, L^∇ and the hierarchy for degree n and stabilization λ.
    pub fn new(mesh: &PolyMesh, degree: u32, lambda: f64) -> Result<Self> {
        mesh.require_solvable("the direction field", 2)?;
        if !(1..=12).contains(&degree) {
            return Err(Error::InvalidArgument(format!("degree must be between 1 and 12, got {degree}")));
        }
        dec::check_lambda(lambda)?;
        let components = mesh.components();
        let parts = components.parts().iter().map(|c| ComponentSolver::new(c.mesh(mesh), degree, lambda)).collect::<Result<_>>()?;
        Ok(Self { degree, lambda, vertex_count: mesh.vertex_count(), components, parts })
    }

    /// The degree n.
    pub fn degree(&self) -> u32 {
        self.degree
    }

    /// The stabilization λ.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// The unknowns the next constrained solve starts from (interleaved u_v
    /// in the vertex frames, `NaN` at vertices in no face): the last field
    /// of any path, `None` before the first.
    pub fn last_field(&self) -> Option<Vec<f64>> {
        let per_part: Option<Vec<Vec<[f64; 2]>>> =
            self.parts.iter().map(|p| p.solver.last_solution().map(|x| x.chunks_exact(2).map(|c| [c[0], c[1]]).collect())).collect();
        Some(self.components.scatter_vertices(&per_part?, [f64::NAN; 2]).into_iter().flatten().collect())
    }

    /// Solves for the field through `options.constraints` (whose degree and λ
    /// must be this solver's). A constrained solve (hard or soft) starts from
    /// the previous field of any path; the unconstrained eigen-solve starts
    /// afresh.
    pub fn solve(&mut self, mesh: &PolyMesh, options: &DirectionFieldOptions) -> Result<DirectionField> {
        if mesh.vertex_count() != self.vertex_count {
            return Err(Error::InvalidArgument(format!(
                "this direction-field solver was built for {} vertices, not {}",
                self.vertex_count,
                mesh.vertex_count()
            )));
        }
        if options.degree != self.degree || options.lambda != self.lambda {
            return Err(Error::InvalidArgument(format!(
                "this solver is for degree {} and λ = {}, not degree {} and λ = {}",
                self.degree, self.lambda, options.degree, options.lambda
            )));
        }
        if let Some(weight) = options.alignment_weight.filter(|w| !(*w > 0.0 && w.is_finite())) {
            return Err(Error::InvalidArgument(format!("alignment weight must be a positive number, got {weight}")));
        }
        if let Some(t) = options.tolerance.filter(|t| !(*t > 0.0 && *t < 1.0)) {
            return Err(Error::InvalidArgument(format!("tolerance must be in (0, 1), got {t}")));
        }
        let nv = self.vertex_count;
        if let Some(&(v, _)) = options.constraints.iter().find(|(v, _)| *v >= nv) {
            return Err(Error::InvalidArgument(format!("constraint vertex {v} does not exist (the mesh has {nv} vertices)")));
        }
        let (per_part, outside) = self.components.distribute(options.constraints.iter().copied());
        if let Some(&(v, _)) = outside.first() {
            return Err(Error::InvalidArgument(format!("constraint vertex {v} belongs to no face, so it has no tangent plane")));
        }
        let mut fields = Vec::with_capacity(self.parts.len());
        for ((part, component), constraints) in self.parts.iter_mut().zip(self.components.parts()).zip(per_part) {
            let local = DirectionFieldOptions { constraints, ..options.clone() };
            fields.push(part.solve(component.mesh(mesh), &local)?);
        }
        let directions =
            self.components.scatter_vertices(&fields.iter().map(|f| f.directions.clone()).collect::<Vec<_>>(), Vector3::repeat(f64::NAN));
        let power =
            self.components.scatter_vertices(&fields.iter().map(|f| f.power.clone()).collect::<Vec<_>>(), Vector2::repeat(f64::NAN));
        let mut singularities: Vec<Singularity> = fields
            .iter()
            .zip(self.components.parts())
            .flat_map(|(field, c)| field.singularities.iter().map(|s| Singularity { face: c.faces[s.face] as usize, ..*s }))
            .collect();
        singularities.sort_by_key(|s| s.face);
        let iterations = fields.iter().map(|f| f.iterations).sum();
        Ok(DirectionField { degree: self.degree, directions, power, singularities, iterations })
    }
}

/// [`DirectionFieldSolver`] on one connected mesh without isolated vertices.
#[derive(Debug)]
struct ComponentSolver {
    degree: u32,
    vertex_count: usize,
    connection: Connection,
    areas: Vec<f64>,
    mass: Vec<f64>,
    solver: PreparedSolver,
    /// L^∇ factored with the hard-constrained vertices pinned, once a solve has used it.
    factor: Option<Box<PinnedCholesky>>,
    /// Hard-constrained solves so far (the second one factors, see the module notes).
    hard_solves: usize,
    /// Whether the factorization found L^∇ not definite on the free vertices (Auto then stays with CG).
    indefinite: bool,
    transport: EdgeTransport,
    /// The component at unit mean edge length when its own scale is so
    /// extreme that areas and their products would under- or overflow.
    rescaled: Option<PolyMesh>,
}

impl ComponentSolver {
    fn new(mesh: &PolyMesh, degree: u32, lambda: f64) -> Result<Self> {
        let rescaled = match mesh.at_safe_scale()?.0 {
            std::borrow::Cow::Owned(scaled) => Some(scaled),
            std::borrow::Cow::Borrowed(_) => None,
        };
        let mesh = rescaled.as_ref().unwrap_or(mesh);
        let connection = Connection::levi_civita(mesh)?;
        // The complex form: the solver forms the real one only if a soft
        // constraint or a rebuild for pinned entries needs it.
        let laplacian = vector_laplacian_complex(mesh, &connection, lambda, degree as i32)?;
        let areas = dec::vertex_areas(mesh);
        let mass: Vec<f64> = areas.iter().flat_map(|&a| [a, a]).collect();
        // The multigrid is built on L^∇ + sM, s regularizing the kernel (see `kernel_shift`).
        let shift = crate::vector::kernel_shift(&laplacian, &areas);
        let basis_shift: Vec<f64> = mass.iter().map(|m| shift * m).collect();
        let solver = PreparedSolver::shifted_hermitian(laplacian, &basis_shift, &AmgOptions::vector())?;
        let transport = EdgeTransport::new(mesh, &connection);
        Ok(Self {
            degree,
            vertex_count: mesh.vertex_count(),
            connection,
            areas,
            mass,
            solver,
            factor: None,
            hard_solves: 0,
            indefinite: false,
            transport,
            rescaled,
        })
    }

    /// Whether this hard-constrained solve (counted) uses the factor.
    fn factors(&mut self, solver: LinearSolver) -> bool {
        self.hard_solves += 1;
        match solver {
            LinearSolver::Direct => true,
            LinearSolver::Multigrid => false,
            LinearSolver::Auto => {
                !self.indefinite
                    && AUTO_FACTORED_FIELD_VERTICES.contains(&self.vertex_count)
                    && (self.factor.is_some() || self.hard_solves >= 2)
            }
        }
    }

    /// The solution through `fixed` by the kept factor (made on first use).
    fn factored(&mut self, rhs: &[f64], fixed: &[Option<f64>]) -> std::result::Result<Vec<f64>, crate::error::SolveError> {
        let factor = match &mut self.factor {
            Some(factor) => factor,
            None => {
                // The whole complex matrix from the lower triangle the CG solver keeps.
                let factor = match self.solver.hermitian_lower() {
                    Some(lower) => PinnedCholesky::hermitian(hermitian_from_lower(lower))?,
                    None => PinnedCholesky::new(self.solver.matrix().clone())?,
                };
                self.factor.insert(Box::new(factor))
            }
        };
        factor.solve(rhs, fixed)
    }

    fn solve(&mut self, mesh: &PolyMesh, options: &DirectionFieldOptions) -> Result<DirectionField> {
        let rescaled = self.rescaled.take();
        let result = self.solve_on(rescaled.as_ref().unwrap_or(mesh), options);
        self.rescaled = rescaled;
        result
    }

    fn solve_on(&mut self, mesh: &PolyMesh, options: &DirectionFieldOptions) -> Result<DirectionField> {
        let (n, nv) = (self.degree, self.vertex_count);
        let mut constrained: Vec<Option<Vector2<f64>>> = vec![None; nv];
        for &(v, d) in &options.constraints {
            constrained[v] = Some(unit_tangent(&self.connection, v, &d)?);
        }
        let soft = options.alignment_weight;
        let pcg = PcgOptions { tolerance: options.tolerance.unwrap_or(LINEAR_TOLERANCE), ..PcgOptions::default() };
        let (solution, iterations): (Vec<f64>, usize) = if options.constraints.is_empty() {
            let tolerance = options.tolerance.unwrap_or(EIGEN_TOLERANCE);
            // Any field of (nearly) the bottom eigenspace is as smooth: stop once the energy has settled.
            let energy_tolerance = Some(ENERGY_TOLERANCE.min(tolerance));
            let eigen = EigenOptions { tolerance, energy_tolerance, extra_vectors: EXTRA_BLOCK_VECTORS, ..EigenOptions::default() };
            self.solver.prepare_for(&vec![false; 2 * nv])?;
            // Block sweeps in the eigen-solve up to EIGEN_BLOCK_SWEEP_VERTICES
            // (see there); the constrained solves always keep them.
            self.solver.set_block_smoothing(nv <= EIGEN_BLOCK_SWEEP_VERTICES);
            // The complex form needs one complex vector where the real form's block needs two.
            let found = match self.solver.hermitian_lower() {
                // The multigrid is that of L^∇ + sM: its last sweep's product stands in for L^∇'s.
                Some(lower) => match self.solver.product_correction() {
                    Some(c) => smallest_hermitian_eigenpair_corrected(lower, &self.areas, &eigen, self.solver.preconditioner(), c),
                    None => smallest_hermitian_eigenpair(lower, &self.areas, &eigen, self.solver.preconditioner()),
                }
                .map(|pair| (pair.vector, pair.iterations)),
                None => smallest_eigenpairs_with(self.solver.matrix(), &self.mass, 1, &[], &eigen, Some(self.solver.preconditioner()))
                    .map(|eig| (eig.vectors.into_iter().next().unwrap_or_default(), eig.iterations)),
            };
            self.solver.set_block_smoothing(true);
            let (mut u, iterations) = found?;
            // ‖u‖_M = 1 from the eigen-solver; scaled to mean |u_v|² = 1, the
            // magnitude constraints have, so that it warm-starts the next solve.
            let total_area: f64 = self.areas.iter().sum();
            let scale = (total_area / u.iter().zip(&self.mass).map(|(x, m)| m * x * x).sum::<f64>()).sqrt();
            if scale.is_finite() {
                u.iter_mut().for_each(|x| *x *= scale);
            }
            (u, iterations)
        } else {
            let mut fixed = vec![None; 2 * nv];
            let mut rhs = vec![0.0; 2 * nv];
            let mut penalty = vec![0.0; 2 * nv];
            for (v, c) in constrained.iter().enumerate() {
                if let Some(c) = c {
                    let target = power_of(c, n);
                    for k in 0..2 {
                        match soft {
                            Some(weight) => {
                                penalty[2 * v + k] = weight * self.areas[v];
                                rhs[2 * v + k] = weight * self.areas[v] * target[k];
                            }
                            None => fixed[2 * v + k] = Some(target[k]),
                        }
                    }
                }
            }
            let hard_cg = |solver: &mut PreparedSolver| -> Result<(Vec<f64>, usize)> {
                let solution = solver.solve_with(&rhs, &pcg, PreparedSolve { fixed: Some(&fixed), ..PreparedSolve::default() })?;
                Ok((solution.x, solution.iterations))
            };
            if soft.is_none() && self.factors(options.solver) {
                match self.factored(&rhs, &fixed) {
                    Ok(x) => (x, 0),
                    // Not definite on the free vertices (λ = 0 on quads): Auto leaves the component to CG.
                    Err(error) if options.solver.falls_back_on(&error) => {
                        self.indefinite = true;
                        self.factor = None;
                        hard_cg(&mut self.solver)?
                    }
                    Err(error) => return Err(error.into()),
                }
            } else if soft.is_some() {
                // The penalty only stiffens a few rows: the unconstrained
                // hierarchy still preconditions L + W well.
                self.solver.prepare_for(&vec![false; 2 * nv])?;
                let a = self.solver.matrix() + &diagonal(&penalty);
                let x0 = self.solver.last_solution().map(<[f64]>::to_vec);
                let solution = pcg_with(&a, &rhs, x0.as_deref(), self.solver.preconditioner(), &pcg, PcgControl::default())?;
                (solution.x, solution.iterations)
            } else {
                hard_cg(&mut self.solver)?
            }
        };
        // Every path warm-starts the next constrained solve.
        self.solver.remember(solution.clone());
        let power: Vec<Vector2<f64>> = solution.chunks_exact(2).map(|c| Vector2::new(c[0], c[1])).collect();
        let directions = power
            .iter()
            .enumerate()
            .map(|(v, u)| {
                let local = match constrained[v] {
                    // Hard: the solved u_v is the constraint's power exactly.
                    Some(c) if soft.is_none() => c,
                    Some(c) => nearest_root(u, n, &c),
                    None => root_of(u, n),
                };
                self.connection.vertex_frames[v] * local
            })
            .collect();
        let singularities = self.transport.singularities(mesh, &power, n)?;
        Ok(DirectionField { degree: n, directions, power, singularities, iterations })
    }
}

/// The angle in (−π, π]. The multiple of 2π comes from rounding, not from
/// `rem_euclid` (a division loop in wasm's libm): the singularity search
/// wraps every corner of the mesh.
fn wrap(angle: f64) -> f64 {
    let a = angle - TAU * (angle / TAU).round_ties_even();
    if a <= -PI {
        a + TAU
    } else if a > PI {
        a - TAU
    } else {
        a
    }
}

/// Angle of the vertex-to-vertex transport T_wᵗ Q(n_v → n_w) T_v.
fn edge_transport_angle(connection: &Connection, v: usize, w: usize) -> f64 {
    let q = minimal_rotation(&connection.vertex_normals[v], &connection.vertex_normals[w]);
    rotation_angle(&(connection.vertex_frames[w].transpose() * q * connection.vertex_frames[v]))
}

/// Faces where the field (n-th power representation `power`) winds. The
/// winding counts the turning of u along the face's edges under the
/// vertex-to-vertex transport by minimal rotations of the normals, plus n
/// times that transport's holonomy Ω_f around the face (the signed area of
/// the face's spherical normal polygon), so that the indices sum to χ.
pub fn singularities(mesh: &PolyMesh, connection: &Connection, power: &[Vector2<f64>], degree: u32) -> Result<Vec<Singularity>> {
    EdgeTransport::new(mesh, connection).singularities(mesh, power, degree)
}

/// The vertex-to-vertex transport angle along every corner's edge (face
/// order) and each face's holonomy: the trigonometry of [`singularities`]
/// that only depends on the mesh, kept by [`DirectionFieldSolver`].
#[derive(Debug, Clone)]
pub struct EdgeTransport {
    corner_angles: Vec<f64>,
    holonomy: Vec<f64>,
}

impl EdgeTransport {
    /// Computes the transport angles.
    pub fn new(mesh: &PolyMesh, connection: &Connection) -> Self {
        let mut corner_angles = Vec::with_capacity(mesh.corner_count());
        let mut holonomy = Vec::with_capacity(mesh.face_count());
        for face in mesh.faces() {
            let mut total = 0.0;
            for i in 0..face.len() {
                let rho = edge_transport_angle(connection, face[i] as usize, face[(i + 1) % face.len()] as usize);
                corner_angles.push(rho);
                total += rho;
            }
            holonomy.push(wrap(total));
        }
        Self { corner_angles, holonomy }
    }

    /// [`singularities`] with the precomputed transport.
    pub fn singularities(&self, mesh: &PolyMesh, power: &[Vector2<f64>], degree: u32) -> Result<Vec<Singularity>> {
        if power.len() != mesh.vertex_count() || degree == 0 || self.holonomy.len() != mesh.face_count() {
            return Err(Error::InvalidArgument(format!(
                "expected one vector per vertex ({}) and a degree ≥ 1, got {} and {degree}",
                mesh.vertex_count(),
                power.len()
            )));
        }
        let n = degree as f64;
        let angle: Vec<f64> = power.iter().map(|u| u.y.atan2(u.x)).collect();
        let mut out = Vec::new();
        let mut corner = 0;
        for (f, face) in mesh.faces().enumerate() {
            let mut turning = 0.0;
            for i in 0..face.len() {
                let (v, w) = (face[i] as usize, face[(i + 1) % face.len()] as usize);
                turning += wrap(angle[w] - angle[v] - n * self.corner_angles[corner]);
                corner += 1;
            }
            // A multiple of 2π up to rounding; round_ties_even is one wasm
            // instruction where round is a libm call.
            let winding = ((turning + n * self.holonomy[f]) / TAU).round_ties_even() as i32;
            if winding != 0 {
                out.push(Singularity { face: f, winding, index: winding as f64 / n });
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Angles on a fine grid plus the branch cut's neighbourhood.
    fn angles() -> impl Iterator<Item = f64> {
        let grid = (0..=4000).map(|k| -PI + TAU * k as f64 / 4000.0);
        let cut = [PI, -PI, PI - 1e-15, -PI + 1e-15, 0.0, -0.0, 1e-300, PI / 2.0, -PI / 2.0];
        grid.chain(cut)
    }

    #[test]
    fn roots_match_the_trigonometric_formula() {
        for n in 1..=12u32 {
            for theta in angles() {
                for length in [1e-200, 0.3, 1.0, 7e150] {
                    let u = Vector2::new(theta.cos(), theta.sin()) * length;
                    let expected = {
                        let t = u.y.atan2(u.x) / n as f64;
                        Vector2::new(t.cos(), t.sin())
                    };
                    let root = root_of(&u, n);
                    assert!((root - expected).norm() < 1e-14, "n = {n}, θ = {theta}: {root:?} against {expected:?}");
                }
            }
        }
        assert_eq!(root_of(&Vector2::zeros(), 4), Vector2::new(1.0, 0.0));
    }

    #[test]
    fn wrap_lands_in_the_half_open_interval() {
        for theta in angles() {
            for turns in -3..=3 {
                let a = wrap(theta + TAU * turns as f64);
                assert!(a > -PI && a <= PI, "{theta} + {turns} turns wrapped to {a}");
                let reference = (theta + PI).rem_euclid(TAU) - PI;
                let difference = (a - reference).abs();
                assert!(difference < 1e-14 || (difference - TAU).abs() < 1e-14, "{theta} + {turns} turns: {a} against {reference}");
            }
        }
    }
}
