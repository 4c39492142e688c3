//! Geodesic distance by the heat method (Crane, Weischedel, Wardetzky 2013) on
//! polygons (§7.2, Discussion): one heat step (M + t L) u = δ, the normalized
//! face gradients X_f = −G_f u / |G_f u|, and a Poisson solve L φ = Gᵗ A X with
//! φ = 0 at the sources.

use crate::dec;
use crate::error::{Error, Result};
use crate::mesh::PolyMesh;
use crate::solve::{AmgOptions, PcgOptions, PreconditionerKind, PreparedSolve, PreparedSolver};
use crate::sparse::{diagonal, mul_vec, Csr};
use nalgebra::Vector3;

/// Options of [`geodesic_distance`].
#[derive(Debug, Clone, PartialEq)]
pub struct GeodesicOptions {
    /// The heat time is t = `time_factor` · h², h the longest polygon diagonal
    /// of the mesh (the longest distance between two vertices of one face, so
    /// that heat reaches across every face; §7.2). Default 1.
    pub time_factor: f64,
    /// Stabilization weight λ. Default 1.
    pub lambda: f64,
    /// Relative residual of the solves. Default 1e-10.
    pub tolerance: f64,
}

impl Default for GeodesicOptions {
    fn default() -> Self {
        Self { time_factor: 1.0, lambda: 1.0, tolerance: 1e-10 }
    }
}

/// The longest distance between two vertices of a face, over all faces.
pub fn longest_diagonal(mesh: &PolyMesh) -> f64 {
    let x = mesh.positions();
    mesh.faces()
        .map(|face| {
            let mut longest = 0.0f64;
            for (i, &a) in face.iter().enumerate() {
                for &b in &face[i + 1..] {
                    longest = longest.max((x[a as usize] - x[b as usize]).norm());
                }
            }
            longest
        })
        .fold(0.0, f64::max)
}

/// Approximate geodesic distance from the `sources` to every vertex. Each
/// face-connected component is solved by itself (its own heat time): `+∞` on
/// components without a source, `NaN` at vertices in no face. For several
/// queries on one mesh, keep a [`GeodesicSolver`].
pub fn geodesic_distance(mesh: &PolyMesh, sources: &[usize], options: &GeodesicOptions) -> Result<Vec<f64>> {
    GeodesicSolver::new(mesh, options)?.distance(mesh, sources)
}

/// The heat method prepared for repeated queries on one mesh: per
/// face-connected component, the heat operator M + t L with its incomplete
/// Cholesky factor, the Laplacian with its multigrid hierarchy, and the
/// gradient, built on the first query that reaches the component and kept.
/// A later query costs the two preconditioned solves and a divergence.
pub struct GeodesicSolver {
    options: GeodesicOptions,
    components: crate::mesh::Components,
    parts: Vec<Option<PartSolver>>,
    /// (vertices, faces) of the mesh it was built for.
    counts: (usize, usize),
}

/// The prepared operators of one connected component.
struct PartSolver {
    heat: PreparedSolver,
    poisson: PreparedSolver,
    gradient: Csr,
    divergence: Csr,
    face_areas: Vec<f64>,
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
            let local: Vec<usize> = given.iter().map(|&(s, ())| s).collect();
            values.push(solver.distance(&local, self.options.tolerance)?);
        }
        Ok(self.components.scatter_vertices(&values, f64::NAN))
    }
}

impl PartSolver {
    fn new(mesh: &PolyMesh, options: &GeodesicOptions) -> Result<Self> {
        let l = dec::laplacian(mesh, options.lambda)?;
        let h = longest_diagonal(mesh);
        let t = options.time_factor * h * h;
        let heat = &diagonal(&dec::vertex_areas(mesh)) + &(&l * t);
        let gradient = dec::gradient(mesh);
        let divergence = gradient.transpose_view().to_csr();
        Ok(Self {
            // The heat step is well conditioned; the Poisson step is where multigrid pays off.
            heat: PreparedSolver::new(heat, PreconditionerKind::IncompleteCholesky, &AmgOptions::default())?,
            poisson: PreparedSolver::new(l, PreconditionerKind::Amg, &AmgOptions::default())?,
            gradient,
            divergence,
            face_areas: dec::face_areas(mesh),
        })
    }

    /// Heat step (M + t L) u = δ, normalized face gradients X = −∇u/|∇u|,
    /// then L φ = Gᵗ A X with φ = 0 at the sources.
    fn distance(&mut self, sources: &[usize], tolerance: f64) -> Result<Vec<f64>> {
        let nv = self.heat.matrix().rows();
        let pcg = PcgOptions { tolerance, ..PcgOptions::default() };
        let mut delta = vec![0.0; nv];
        for &s in sources {
            delta[s] = 1.0;
        }
        // Each query starts cold: the previous source's solution is no better a guess than zero.
        let cold = || PreparedSolve { cold: true, ..Default::default() };
        let u = self.heat.solve_with(&delta, &pcg, cold())?.x;
        let grad = mul_vec(&self.gradient, &u);
        let mut weighted = vec![0.0; grad.len()];
        for (f, &area) in self.face_areas.iter().enumerate() {
            let v = Vector3::new(grad[3 * f], grad[3 * f + 1], grad[3 * f + 2]);
            let norm = v.norm();
            if norm > 0.0 {
                weighted[3 * f..3 * f + 3].copy_from_slice((-v / norm * area).as_slice());
            }
        }
        let b = mul_vec(&self.divergence, &weighted);
        let mut fixed = vec![None; nv];
        for &s in sources {
            fixed[s] = Some(0.0);
        }
        Ok(self.poisson.solve_with(&b, &pcg, PreparedSolve { fixed: Some(&fixed), ..cold() })?.x)
    }
}
