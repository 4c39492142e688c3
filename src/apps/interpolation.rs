//! Scalar and vector Poisson interpolation (the paper's grooming example,
//! Fig. 1): values or tangent vectors given at some vertices, extended to the
//! whole mesh as the minimizers of the Dirichlet energy (Eq. 15) and of the
//! vector Dirichlet energy (Eq. 20).
//!
//! Commentary: an interpolator keeps, per face-connected component, the
//! Laplacian (L, or L^∇) prepared for solves with held values, built when
//! the component first gets a value. Up to [`DIRECT_INTERPOLATION_VERTICES`]
//! it is factored with the given vertices pinned ([`PinnedCholesky`]): new
//! values at the same vertices (a value being dragged) cost two triangular
//! solves; a few vertices added or removed, a border on that factor
//! ([`PinnedCholesky::solve`]); more, one numeric refactorization. Beyond, or when asked,
//! or when the factorization finds L not definite on the free vertices,
//! multigrid-preconditioned CG holds the values by masking
//! ([`PreparedSolver`]), warm-started from the previous result, and new
//! vertices refit the hierarchy. The one-call functions build an
//! interpolator and use it once.

use crate::dec;
use crate::error::{Error, Result};
use crate::mesh::{Components, PolyMesh};
use crate::solve::{AmgOptions, LinearSolver, PcgOptions, PinnedCholesky, PreconditionerKind, PreparedSolve, PreparedSolver};
use crate::vector::{vector_laplacian_complex, Connection};
use nalgebra::{Vector2, Vector3};

/// Harmonic interpolation of `(vertex, value)` pairs: L u = 0 elsewhere, per
/// face-connected component. `NaN` on components without a given value
/// (nothing to interpolate there) and at vertices in no face (except where
/// a value is given). A vertex given twice takes its last value.
pub fn interpolate_scalars(mesh: &PolyMesh, values: &[(usize, f64)], lambda: f64) -> Result<Vec<f64>> {
    ScalarInterpolator::new(mesh, lambda, LinearSolver::Auto)?.interpolate(mesh, values)
}

/// Vector Poisson interpolation of tangent vectors `(vertex, world vector)`
/// (projected to the tangent planes): L^∇ u = 0 elsewhere, per face-connected
/// component. Returns world vectors; `NaN` on components without a given
/// vector and at vertices in no face. A vertex given twice takes its last vector.
pub fn interpolate_vectors(mesh: &PolyMesh, vectors: &[(usize, Vector3<f64>)], lambda: f64) -> Result<Vec<Vector3<f64>>> {
    VectorInterpolator::new(mesh, lambda, LinearSolver::Auto)?.interpolate(mesh, vectors)
}

/// Largest component (vertices) that [`LinearSolver::Auto`] factors. Both
/// paths give the interpolant to the same digits; the factor answers new
/// values in two triangular solves where warm-started CG needs dozens of
/// cycles, and its first call is faster too, up to meshes whose factor
/// (about 60 entries per vertex for L, twice that memory for L^∇) would
/// crowd the memory. The limit is the geodesic distance's.
pub const DIRECT_INTERPOLATION_VERTICES: usize = 150_000;

/// Relative residual of the multigrid path's solves.
const TOLERANCE: f64 = 1e-10;

/// A component's operator prepared for solves with held values.
#[derive(Debug)]
enum Prepared {
    Direct(Box<PinnedCholesky>),
    Multigrid(Box<PreparedSolver>),
}

impl Prepared {
    /// The solution of A x = 0 with the `Some` entries of `fixed` held.
    fn solve(&mut self, fixed: &[Option<f64>]) -> Result<Vec<f64>> {
        let zeros = vec![0.0; fixed.len()];
        Ok(match self {
            Prepared::Direct(factor) => factor.solve(&zeros, fixed)?,
            Prepared::Multigrid(solver) => {
                // Warm-started from the previous result.
                let options = PcgOptions { tolerance: TOLERANCE, ..PcgOptions::default() };
                solver.solve_with(&zeros, &options, PreparedSolve { fixed: Some(fixed), ..PreparedSolve::default() })?.x
            }
        })
    }

    /// Numeric factorizations so far (0 on the multigrid path).
    fn factorizations(&self) -> usize {
        match self {
            Prepared::Direct(factor) => factor.factorizations(),
            Prepared::Multigrid(_) => 0,
        }
    }
}

/// [`interpolate_scalars`] prepared for repeated calls on one mesh: the
/// Laplacian of Eq. 15 and its multigrid hierarchy are kept per component,
/// and each call warm-starts from the previous result.
#[derive(Debug)]
pub struct ScalarInterpolator {
    setup: Setup,
    /// Per component, its prepared Laplacian once it has had a value.
    parts: Vec<Option<Prepared>>,
}

impl ScalarInterpolator {
    /// An interpolator for `mesh` with stabilization λ (Eq. 13) whose
    /// components are solved by `solver` (`Auto` factors up to
    /// [`DIRECT_INTERPOLATION_VERTICES`]); the operators are built by the
    /// first call that gives a component a value.
    pub fn new(mesh: &PolyMesh, lambda: f64, solver: LinearSolver) -> Result<Self> {
        let setup = Setup::new(mesh, lambda, solver, "scalar interpolation", 1)?;
        let parts = setup.components.parts().iter().map(|_| None).collect();
        Ok(Self { setup, parts })
    }

    /// The linear solver it was built with.
    pub fn solver(&self) -> LinearSolver {
        self.setup.solver
    }

    /// Numeric factorizations so far, over all components: on the direct
    /// path one per component, and one per later set of given vertices that
    /// a border on its factor would not solve more cheaply; none on the
    /// multigrid path (new values alone factor nothing).
    pub fn factorizations(&self) -> usize {
        self.parts.iter().flatten().map(Prepared::factorizations).sum()
    }

    /// The stabilization λ.
    pub fn lambda(&self) -> f64 {
        self.setup.lambda
    }

    /// The harmonic interpolant of `values` on `mesh` (the mesh this
    /// interpolator was built for), as [`interpolate_scalars`] returns it.
    pub fn interpolate(&mut self, mesh: &PolyMesh, values: &[(usize, f64)]) -> Result<Vec<f64>> {
        self.setup.check(mesh)?;
        if values.is_empty() {
            return Err(Error::InvalidArgument("interpolation needs at least one given value".into()));
        }
        let n = self.setup.vertex_count;
        if let Some(&(v, _)) = values.iter().find(|(v, x)| *v >= n || !x.is_finite()) {
            return Err(match v >= n {
                true => Error::InvalidArgument(format!("value at vertex {v}: the mesh has {n} vertices")),
                false => Error::InvalidArgument(format!("value at vertex {v} is not finite")),
            });
        }
        let Setup { lambda, solver, ref components, .. } = self.setup;
        let (per_part, isolated) = components.distribute(values.iter().copied());
        let mut solved = Vec::with_capacity(per_part.len());
        for ((slot, component), given) in self.parts.iter_mut().zip(components.parts()).zip(&per_part) {
            let part = component.mesh(mesh);
            if given.is_empty() {
                solved.push(vec![f64::NAN; part.vertex_count()]);
                continue;
            }
            let prepared = match slot {
                Some(prepared) => prepared,
                None => {
                    // The interpolant does not depend on the scale; extreme ones are assembled at unit scale.
                    let laplacian = dec::laplacian(&part.at_safe_scale()?.0, lambda)?;
                    slot.insert(match solver.factors(part.vertex_count(), DIRECT_INTERPOLATION_VERTICES) {
                        true => Prepared::Direct(Box::new(PinnedCholesky::new(laplacian)?)),
                        false => scalar_multigrid(laplacian)?,
                    })
                }
            };
            let mut fixed = vec![None; part.vertex_count()];
            for &(v, x) in given {
                fixed[v] = Some(x);
            }
            let u = match prepared.solve(&fixed) {
                Err(error) if falls_back(solver, &error) => {
                    // The factor's own L, not assembled again.
                    let Prepared::Direct(factor) = prepared else { return Err(error) };
                    *prepared = scalar_multigrid(factor.real_matrix()?)?;
                    prepared.solve(&fixed)?
                }
                result => result?,
            };
            solved.push(u);
        }
        let mut u = components.scatter_vertices(&solved, f64::NAN);
        for (v, x) in isolated {
            u[v] = x;
        }
        Ok(u)
    }
}

/// [`interpolate_vectors`] prepared for repeated calls on one mesh: the
/// connection, the vector Laplacian of Eq. 20 (complex form) and its
/// multigrid hierarchy are kept per component, and each call warm-starts
/// from the previous result.
#[derive(Debug)]
pub struct VectorInterpolator {
    setup: Setup,
    /// Per component, its connection and prepared L^∇ once it has had a vector.
    parts: Vec<Option<(Connection, Prepared)>>,
}

impl VectorInterpolator {
    /// An interpolator for `mesh` with stabilization λ (Eq. 20) whose
    /// components are solved by `solver` (`Auto` factors up to
    /// [`DIRECT_INTERPOLATION_VERTICES`]); the operators are built by the
    /// first call that gives a component a vector.
    pub fn new(mesh: &PolyMesh, lambda: f64, solver: LinearSolver) -> Result<Self> {
        let setup = Setup::new(mesh, lambda, solver, "vector interpolation", 2)?;
        let parts = setup.components.parts().iter().map(|_| None).collect();
        Ok(Self { setup, parts })
    }

    /// The linear solver it was built with.
    pub fn solver(&self) -> LinearSolver {
        self.setup.solver
    }

    /// Numeric factorizations so far, as [`ScalarInterpolator::factorizations`] counts them.
    pub fn factorizations(&self) -> usize {
        self.parts.iter().flatten().map(|(_, prepared)| prepared.factorizations()).sum()
    }

    /// The stabilization λ.
    pub fn lambda(&self) -> f64 {
        self.setup.lambda
    }

    /// The vector Poisson interpolant of `vectors` on `mesh` (the mesh this
    /// interpolator was built for), as [`interpolate_vectors`] returns it.
    pub fn interpolate(&mut self, mesh: &PolyMesh, vectors: &[(usize, Vector3<f64>)]) -> Result<Vec<Vector3<f64>>> {
        self.setup.check(mesh)?;
        if vectors.is_empty() {
            return Err(Error::InvalidArgument("interpolation needs at least one given vector".into()));
        }
        let nv = self.setup.vertex_count;
        if let Some(&(v, _)) = vectors.iter().find(|(v, d)| *v >= nv || !d.iter().all(|c| c.is_finite())) {
            return Err(Error::InvalidArgument(format!("vector at vertex {v} is out of range or not finite")));
        }
        let Setup { lambda, solver, ref components, .. } = self.setup;
        let (per_part, outside) = components.distribute(vectors.iter().copied());
        if let Some(&(v, _)) = outside.first() {
            return Err(Error::InvalidArgument(format!("vector at vertex {v}: it belongs to no face, so it has no tangent plane")));
        }
        let nan = Vector3::repeat(f64::NAN);
        let mut solved = Vec::with_capacity(per_part.len());
        for ((slot, component), given) in self.parts.iter_mut().zip(components.parts()).zip(&per_part) {
            let part = component.mesh(mesh);
            if given.is_empty() {
                solved.push(vec![nan; part.vertex_count()]);
                continue;
            }
            // The interpolant does not depend on the scale; extreme ones are assembled at unit scale.
            let (connection, prepared) = match slot {
                Some(prepared) => prepared,
                None => slot.insert(prepare_vector_laplacian(&part.at_safe_scale()?.0, lambda, solver)?),
            };
            let mut fixed = vec![None; 2 * part.vertex_count()];
            for &(v, d) in given {
                let local = connection.vertex_frames[v].transpose() * d;
                fixed[2 * v] = Some(local.x);
                fixed[2 * v + 1] = Some(local.y);
            }
            let x = match prepared.solve(&fixed) {
                Err(error) if falls_back(solver, &error) => {
                    // The kept connection, not built again.
                    *prepared = vector_multigrid(&part.at_safe_scale()?.0, connection, lambda)?;
                    prepared.solve(&fixed)?
                }
                result => result?,
            };
            let local: Vec<Vector2<f64>> = x.chunks_exact(2).map(|c| Vector2::new(c[0], c[1])).collect();
            solved.push(connection.to_world(&local));
        }
        Ok(components.scatter_vertices(&solved, nan))
    }
}

/// Whether `solver` leaves the failure `error` to multigrid CG ([`LinearSolver::falls_back_on`]).
fn falls_back(solver: LinearSolver, error: &Error) -> bool {
    matches!(error, Error::Solve(inner) if solver.falls_back_on(inner))
}

/// The connection of a connected mesh and its vector Laplacian (degree 1),
/// factored, or prepared with the complex multigrid of L^∇ + s M,
/// s = 10⁻⁶ max_v L_vv / a_v (as the smoothest field's): the shift keeps the
/// hierarchy away from the parallel fields of flat and toroidal pieces,
/// which are L^∇'s kernel there.
fn prepare_vector_laplacian(mesh: &PolyMesh, lambda: f64, solver: LinearSolver) -> Result<(Connection, Prepared)> {
    let connection = Connection::levi_civita(mesh)?;
    if solver.factors(mesh.vertex_count(), DIRECT_INTERPOLATION_VERTICES) {
        let factor = PinnedCholesky::hermitian(vector_laplacian_complex(mesh, &connection, lambda, 1)?)?;
        return Ok((connection, Prepared::Direct(Box::new(factor))));
    }
    let multigrid = vector_multigrid(mesh, &connection, lambda)?;
    Ok((connection, multigrid))
}

/// L^∇ (degree 1) in complex form with the complex multigrid of L^∇ + s M
/// ([`crate::vector::kernel_shift`]).
fn vector_multigrid(mesh: &PolyMesh, connection: &Connection, lambda: f64) -> Result<Prepared> {
    let laplacian = vector_laplacian_complex(mesh, connection, lambda, 1)?;
    let areas = dec::vertex_areas(mesh);
    let s = crate::vector::kernel_shift(&laplacian, &areas);
    let shift: Vec<f64> = areas.iter().flat_map(|&a| [s * a; 2]).collect();
    let solver = PreparedSolver::shifted_hermitian(laplacian, &shift, &AmgOptions::vector())?;
    Ok(Prepared::Multigrid(Box::new(solver)))
}

/// L with multigrid-preconditioned CG that holds the given values by masking.
fn scalar_multigrid(laplacian: crate::sparse::Csr) -> Result<Prepared> {
    Ok(Prepared::Multigrid(Box::new(PreparedSolver::new(laplacian, PreconditionerKind::Amg, &AmgOptions::default())?)))
}

/// What both interpolators are built with: λ, the solver, the mesh's size and components.
#[derive(Debug)]
struct Setup {
    lambda: f64,
    solver: LinearSolver,
    vertex_count: usize,
    components: Components,
}

impl Setup {
    /// Checks that `operation`'s systems (`unknowns` per corner) fit the solvers and that λ is valid.
    fn new(mesh: &PolyMesh, lambda: f64, solver: LinearSolver, operation: &str, unknowns: usize) -> Result<Self> {
        mesh.require_solvable(operation, unknowns)?;
        dec::check_lambda(lambda)?;
        Ok(Self { lambda, solver, vertex_count: mesh.vertex_count(), components: mesh.components() })
    }

    /// Refuses a mesh other than the one the interpolator was built for (by its vertex count).
    fn check(&self, mesh: &PolyMesh) -> Result<()> {
        if mesh.vertex_count() != self.vertex_count {
            return Err(Error::InvalidArgument(format!(
                "this interpolator was built for {} vertices, not {}",
                self.vertex_count,
                mesh.vertex_count()
            )));
        }
        Ok(())
    }
}
