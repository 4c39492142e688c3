//! Deformation gradients and Poisson shape editing on polygon meshes (§6.1,
//! Fig. 6, Fig. 9).
//!
//! The deformation gradient of face f from the rest embedding X to a pose Y
//! is the 3×3 matrix G_f Y_f (Eq. 7's gradient, built on the rest shape,
//! applied to each coordinate of Y): row r holds ∂Y/∂x_r, so for an affine
//! pose y = A x + t it is the tangent projector times Aᵗ. Poisson editing
//! minimizes Eq. 21,
//! Σ_f a_f ‖G_f (Y_f − X_f J_f)‖² + λ ‖P_f D_f (Y_f − X_f J_f)‖²,
//! whose normal equations are L Y = Σ_f L_f X_f J_f with the polygon
//! Laplacian L (Eq. 14): the stabilization is already inside L_f.
//!
//! Commentary: targets J_f built from deformation gradients alone lose the
//! rest polygons' heights (nᵗ G_f = 0), so [`full_jacobians`] completes them
//! with the normal map n_f ↦ n_f(Y); with J_f = I the rest shape comes back
//! exactly, which is the point of Fig. 6. The editor factors L once per set
//! of fixed vertices ([`PinnedCholesky`], up to [`DIRECT_EDITING_VERTICES`]),
//! so a drag frame is three pairs of triangular solves; beyond, or when
//! asked, warm-started multigrid CG.

use crate::dec;
use crate::error::{Error, Result};
use crate::local::Face;
use crate::mesh::PolyMesh;
use crate::solve::AmgOptions;
use crate::solve::{LinearSolver, PcgOptions, PinnedCholesky, PreconditionerKind, PreparedSolve, PreparedSolver};
use nalgebra::{DMatrix, Matrix3, Vector3};

fn face_points(positions: &[Vector3<f64>], face: &[u32]) -> Vec<Vector3<f64>> {
    face.iter().map(|&v| positions[v as usize]).collect()
}

fn check_pose(mesh: &PolyMesh, pose: &[Vector3<f64>], what: &str) -> Result<()> {
    if pose.len() != mesh.vertex_count() {
        return Err(Error::InvalidArgument(format!("{what} has {} points, the mesh {} vertices", pose.len(), mesh.vertex_count())));
    }
    if let Some(v) = pose.iter().position(|p| !p.iter().all(|c| c.is_finite())) {
        return Err(Error::InvalidArgument(format!("{what}: point {v} is not finite")));
    }
    Ok(())
}

/// Eq. 7 applied to a pose: G_f Y_f per face (3×3, row r = ∂Y/∂x_r), with
/// G_f built on the mesh's (rest) positions.
pub fn deformation_gradients(mesh: &PolyMesh, pose: &[Vector3<f64>]) -> Result<Vec<Matrix3<f64>>> {
    check_pose(mesh, pose, "the pose")?;
    mesh.faces()
        .map(|face| {
            let rest = Face::new(face_points(mesh.positions(), face))?;
            let y = DMatrix::from_fn(face.len(), 3, |i, c| pose[face[i] as usize][c]);
            let g = rest.gradient() * y;
            Ok(Matrix3::from_fn(|r, c| g[(r, c)]))
        })
        .collect()
}

/// Deformation gradients completed with the normal map: J_f = G_f Y_f +
/// n_f n_f(Y)ᵗ, so that x ↦ xᵗ J_f takes the rest normal to the posed one and
/// J_f = I for Y = X. The targets [`poisson_editing`] expects.
pub fn full_jacobians(mesh: &PolyMesh, pose: &[Vector3<f64>]) -> Result<Vec<Matrix3<f64>>> {
    let gradients = deformation_gradients(mesh, pose)?;
    Ok(mesh
        .faces()
        .zip(gradients)
        .map(|(face, g)| {
            let n = Face::new(face_points(mesh.positions(), face)).map(|f| f.normal()).unwrap_or_else(|_| Vector3::zeros());
            let posed = Face::new(face_points(pose, face)).map(|f| f.normal()).unwrap_or_else(|_| Vector3::zeros());
            g + n * posed.transpose()
        })
        .collect())
}

/// What the stabilization term of Eq. 21 compares the pose against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Stabilization {
    /// λ ‖P_f D_f (Y_f − X_f J_f)‖²: the paper's choice; keeps the rest heights.
    #[default]
    RestPoints,
    /// λ ‖P_f D_f Y_f‖² only (Fig. 6, centre): penalizes the heights, so
    /// polygons flatten.
    Flatten,
}

/// Options of [`poisson_editing`].
#[derive(Debug, Clone, PartialEq)]
pub struct EditingOptions {
    /// λ of Eq. 21. Default 1.
    pub lambda: f64,
    /// Default [`Stabilization::RestPoints`].
    pub stabilization: Stabilization,
    /// Relative residual of the three solves on the multigrid path. Default 1e-10.
    pub tolerance: f64,
    /// `Auto` (default) factors L up to [`DIRECT_EDITING_VERTICES`] vertices.
    pub solver: LinearSolver,
}

impl Default for EditingOptions {
    fn default() -> Self {
        Self { lambda: 1.0, stabilization: Stabilization::RestPoints, tolerance: 1e-10, solver: LinearSolver::Auto }
    }
}

/// Largest mesh (vertices) whose Laplacian [`LinearSolver::Auto`] factors
/// for editing, as for interpolation
/// ([`super::interpolation::DIRECT_INTERPOLATION_VERTICES`]): a drag frame is
/// then three pairs of triangular solves instead of three warm-started CG
/// solves; a few fixed vertices added or removed, a border on that factor
/// ([`crate::solve::PinnedCholesky::solve`]); more, one refactorization.
pub const DIRECT_EDITING_VERTICES: usize = 150_000;

/// The prepared CG solver of the editor's L on a mesh of `components`
/// face-connected components: several components pinned one vertex each can
/// leave a coarse aggregate without energy, so they get incomplete Cholesky,
/// which has no levels.
fn multigrid(l: crate::sparse::Csr, components: usize) -> Result<PreparedSolver> {
    let kind = if components == 1 { PreconditionerKind::Amg } else { PreconditionerKind::IncompleteCholesky };
    Ok(PreparedSolver::new(l, kind, &AmgOptions::default())?)
}

/// The editor's solves of L: a factor pinned at the fixed vertices, or
/// CG holding them by masking.
enum EditorSolver {
    Direct(Box<PinnedCholesky>),
    Multigrid(Box<PreparedSolver>),
}

/// Minimizes Eq. 21 for per-face targets J_f: L Y = Σ_f L_f X_f J_f, with the
/// `fixed` vertices held at their positions. A face-connected component
/// without fixed vertices keeps its rest centroid (area-weighted), which
/// fixes its translation; vertices in no face stay where they are. One-shot
/// form of [`PoissonEditor`].
pub fn poisson_editing(
    mesh: &PolyMesh,
    jacobians: &[Matrix3<f64>],
    fixed: &[(usize, Vector3<f64>)],
    options: &EditingOptions,
) -> Result<Vec<Vector3<f64>>> {
    PoissonEditor::new(mesh, options)?.solve(mesh, jacobians, fixed)
}

/// Eq. 21 prepared for interactive editing: the Laplacian (factored per
/// set of fixed vertices, or its multigrid hierarchy) and each face's
/// right-hand-side block are built once for the rest shape; every
/// [`PoissonEditor::solve`] then assembles Σ_f B_f X_f J_f and solves for
/// the three coordinates (warm-started from the previous result on the
/// multigrid path).
pub struct PoissonEditor {
    options: EditingOptions,
    /// Per face, B_f X_f (n_f × 3): L_f X_f, or a_f G_fᵗG_f X_f when flattening.
    rest_blocks: Vec<DMatrix<f64>>,
    solver: EditorSolver,
    vertex_areas: Vec<f64>,
    /// Face-connected component of each vertex (topology labels).
    labels: Vec<u32>,
    label_count: usize,
    /// Vertices without stiffness (in no face, or only in faces collapsed to
    /// a point), held at their rest positions.
    held: Vec<bool>,
    previous: Option<[Vec<f64>; 3]>,
}

impl PoissonEditor {
    /// Prepares Eq. 21 on the rest shape `mesh` (the same mesh must be passed to [`PoissonEditor::solve`]).
    pub fn new(mesh: &PolyMesh, options: &EditingOptions) -> Result<Self> {
        mesh.require_solvable("Poisson editing", 1)?;
        let lambda = options.lambda;
        // Vertices without stiffness (in no face, or only in faces collapsed
        // to a point) have empty rows: they are always held in place, and a
        // unit diagonal keeps the hierarchy well defined.
        let mut l = dec::laplacian(mesh, lambda)?;
        let diagonal = crate::sparse::diagonal_of(&l);
        let scale = diagonal.iter().fold(0.0f64, |a, &b| a.max(b));
        let held: Vec<bool> = diagonal.iter().map(|&d| !(d > 1e-12 * scale)).collect();
        if held.iter().any(|&h| h) {
            l = &l + &crate::sparse::diagonal(&held.iter().map(|&h| if h { 1.0 } else { 0.0 }).collect::<Vec<_>>());
        }
        let mut rest_blocks = Vec::with_capacity(mesh.face_count());
        let mut scratch = crate::local::Scratch::default();
        for face in mesh.faces() {
            let points = face_points(mesh.positions(), face);
            let n = face.len();
            let rest = Face::new(points.clone())?;
            let block = match options.stabilization {
                // The O(n_f²) kernel: the dense reference is O(n_f³) per face.
                Stabilization::RestPoints => {
                    let mut values = vec![0.0; n * n];
                    crate::local::laplacian_block(&points, lambda, &mut scratch, &mut values);
                    DMatrix::from_row_slice(n, n, &values)
                }
                Stabilization::Flatten => {
                    let g = rest.gradient();
                    g.transpose() * g * rest.area()
                }
            };
            let x = DMatrix::from_fn(face.len(), 3, |i, c| mesh.positions()[face[i] as usize][c]);
            rest_blocks.push(block * x);
        }
        let solver = match options.solver.factors(mesh.vertex_count(), DIRECT_EDITING_VERTICES) {
            true => EditorSolver::Direct(Box::new(PinnedCholesky::new(l)?)),
            false => EditorSolver::Multigrid(Box::new(multigrid(l, mesh.topology().component_count())?)),
        };
        Ok(Self {
            options: options.clone(),
            rest_blocks,
            solver,
            vertex_areas: dec::vertex_areas(mesh),
            labels: mesh.topology().vertex_components().to_vec(),
            label_count: mesh.topology().component_count(),
            held,
            previous: None,
        })
    }

    /// The options it was prepared with.
    pub fn options(&self) -> &EditingOptions {
        &self.options
    }

    /// Numeric factorizations so far: on the direct path one, and one per
    /// later set of fixed vertices that a border on the factor would not
    /// solve more cheaply; none on the multigrid path.
    pub fn factorizations(&self) -> usize {
        match &self.solver {
            EditorSolver::Direct(factor) => factor.factorizations(),
            EditorSolver::Multigrid(_) => 0,
        }
    }

    /// Solves Eq. 21 for `jacobians` (one per face) with `fixed` vertices, warm-started.
    pub fn solve(&mut self, mesh: &PolyMesh, jacobians: &[Matrix3<f64>], fixed: &[(usize, Vector3<f64>)]) -> Result<Vec<Vector3<f64>>> {
        if jacobians.len() != mesh.face_count() || self.rest_blocks.len() != mesh.face_count() {
            return Err(Error::InvalidArgument(format!("{} Jacobians for {} faces", jacobians.len(), mesh.face_count())));
        }
        if let Some(f) = jacobians.iter().position(|j| !j.iter().all(|c| c.is_finite())) {
            return Err(Error::InvalidArgument(format!("the Jacobian of face {f} is not finite")));
        }
        let nv = mesh.vertex_count();
        let mut fixed_slots = vec![None; nv];
        for &(v, p) in fixed {
            if v >= nv || !p.iter().all(|c| c.is_finite()) {
                return Err(Error::InvalidArgument(format!("fixed vertex {v} does not exist or its position is not finite")));
            }
            fixed_slots[v] = Some(p);
        }
        // One connected mesh without fixed vertices: the translation is the
        // constant kernel, projected out. Otherwise vertices in no face stay
        // put, and every other component without a fixed vertex is pinned at
        // one vertex and re-centred afterwards.
        let closed = fixed.is_empty() && self.label_count == 1 && !self.held.iter().any(|&h| h);
        let mut floating = Vec::new();
        if closed && matches!(self.solver, EditorSolver::Direct(_)) {
            // A factor needs a definite matrix: one vertex held at rest fixes
            // the translation, which the centroid below replaces. L's range
            // holds the right-hand side (every L_f and G_fᵗG_f annihilates
            // constants), so the rest of the solution is the same.
            fixed_slots[0] = Some(mesh.positions()[0]);
        } else if !closed {
            let mut anchored = vec![false; self.label_count];
            for (v, slot) in fixed_slots.iter_mut().enumerate() {
                if self.held[v] && slot.is_none() {
                    *slot = Some(mesh.positions()[v]);
                }
                if slot.is_some() {
                    anchored[self.labels[v] as usize] = true;
                }
            }
            for (v, slot) in fixed_slots.iter_mut().enumerate() {
                let label = self.labels[v] as usize;
                if !anchored[label] {
                    anchored[label] = true;
                    *slot = Some(mesh.positions()[v]);
                    floating.push(label as u32);
                }
            }
        }
        let mut rhs = vec![[0.0; 3]; nv];
        for ((face, bx), j) in mesh.faces().zip(&self.rest_blocks).zip(jacobians) {
            for (i, &v) in face.iter().enumerate() {
                for c in 0..3 {
                    rhs[v as usize][c] += (0..3).map(|k| bx[(i, k)] * j[(k, c)]).sum::<f64>();
                }
            }
        }
        let pcg = PcgOptions { tolerance: self.options.tolerance, constant_nullspace: closed, ..PcgOptions::default() };
        let mut columns: [Vec<f64>; 3] = Default::default();
        for (c, column) in columns.iter_mut().enumerate() {
            let b: Vec<f64> = rhs.iter().map(|r| r[c]).collect();
            let slots: Vec<Option<f64>> = fixed_slots.iter().map(|p| p.map(|p: Vector3<f64>| p[c])).collect();
            if let EditorSolver::Direct(factor) = &mut self.solver {
                // The first column factors for a new fixed set, the others reuse it.
                match factor.solve(&b, &slots) {
                    Ok(x) => {
                        *column = x;
                        continue;
                    }
                    // `Auto` leaves a matrix that is not definite on the free
                    // vertices (λ = 0 on quads: hourglass modes) to CG, which
                    // finds one of its many minimizers.
                    Err(error) if c == 0 && self.options.solver.falls_back_on(&error) => {
                        self.solver = EditorSolver::Multigrid(Box::new(multigrid(factor.real_matrix()?, self.label_count)?));
                    }
                    Err(error) => return Err(error.into()),
                }
            }
            let EditorSolver::Multigrid(solver) = &mut self.solver else {
                return Err(Error::InvalidArgument("internal: the editor's factor neither solved nor failed".into()));
            };
            let guess = self.previous.as_ref().map(|p| &p[c][..]);
            let request = PreparedSolve {
                fixed: (!closed).then_some(&slots[..]),
                initial_guess: guess,
                cold: guess.is_none(),
                ..PreparedSolve::default()
            };
            *column = solver.solve_with(&b, &pcg, request)?.x;
        }
        let mut out: Vec<Vector3<f64>> = (0..nv).map(|v| Vector3::new(columns[0][v], columns[1][v], columns[2][v])).collect();
        self.previous = Some(columns);
        // The closed solve returns zero mean, a pinned one an arbitrary
        // translation: put the area-weighted rest centroid back.
        let centroid = |p: &[Vector3<f64>], keep: &dyn Fn(usize) -> bool| {
            let (mut sum, mut total) = (Vector3::zeros(), 0.0);
            for (_, (p, a)) in p.iter().zip(&self.vertex_areas).enumerate().filter(|(v, _)| keep(*v)) {
                sum += p * *a;
                total += a;
            }
            if total > 0.0 {
                sum / total
            } else {
                Vector3::zeros()
            }
        };
        if closed {
            let shift = centroid(mesh.positions(), &|_| true) - centroid(&out, &|_| true);
            out.iter_mut().for_each(|p| *p += shift);
        }
        for &label in &floating {
            let inside = |v: usize| self.labels[v] == label;
            let shift = centroid(mesh.positions(), &inside) - centroid(&out, &inside);
            out.iter_mut().enumerate().filter(|(v, _)| inside(*v)).for_each(|(_, p)| *p += shift);
        }
        Ok(out)
    }
}

/// Poisson blending of poses (Fig. 9): per face J_f = I + Σ_k w_kf (J_kf − I)
/// with J_kf the completed deformation gradient of pose k ([`full_jacobians`])
/// and w_kf its falloff weight on face f, then [`poisson_editing`].
pub fn blend_poses(
    mesh: &PolyMesh,
    poses: &[&[Vector3<f64>]],
    face_weights: &[&[f64]],
    fixed: &[(usize, Vector3<f64>)],
    options: &EditingOptions,
) -> Result<Vec<Vector3<f64>>> {
    if poses.len() != face_weights.len() {
        return Err(Error::InvalidArgument(format!("{} poses but {} weight arrays", poses.len(), face_weights.len())));
    }
    let mut targets = vec![Matrix3::identity(); mesh.face_count()];
    for (k, (pose, weights)) in poses.iter().zip(face_weights).enumerate() {
        if weights.len() != mesh.face_count() || weights.iter().any(|w| !w.is_finite()) {
            return Err(Error::InvalidArgument(format!("pose {k}: expected one finite weight per face ({})", mesh.face_count())));
        }
        for ((t, j), w) in targets.iter_mut().zip(full_jacobians(mesh, pose)?).zip(weights.iter()) {
            *t += (j - Matrix3::identity()) * *w;
        }
    }
    poisson_editing(mesh, &targets, fixed, options)
}
