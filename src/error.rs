//! Typed errors. Every fallible function of the crate returns [`enum@Error`] (or one
//! of the more specific enums it wraps); each message names the problem and,
//! where there is one, the offending element or line.

use thiserror::Error;

/// A problem with the data given to build a [`crate::PolyMesh`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MeshError {
    /// The mesh has no faces at all.
    #[error("the mesh has no faces")]
    NoFaces,
    /// The flat position array does not hold whole xyz triples.
    #[error("positions has length {0}, which is not a multiple of 3")]
    PositionsLength(usize),
    /// The face sizes do not add up to the number of face vertex ids given.
    #[error("face sizes add up to {expected} vertex ids, but {actual} were given")]
    FaceVerticesLength {
        /// Σ face sizes.
        expected: usize,
        /// Length of the face vertex array.
        actual: usize,
    },
    /// A face with fewer than three vertices.
    #[error("face {face} has {size} vertices; a face needs at least 3")]
    FaceTooSmall {
        /// Face index.
        face: usize,
        /// Its number of vertices.
        size: usize,
    },
    /// A face refers to a vertex that does not exist.
    #[error("face {face} refers to vertex {vertex}, but only {count} vertices exist")]
    VertexOutOfRange {
        /// Face index.
        face: usize,
        /// The vertex id it uses.
        vertex: usize,
        /// Number of vertices.
        count: usize,
    },
    /// A face lists the same vertex twice.
    #[error("face {face} repeats vertex {vertex}")]
    RepeatedVertex {
        /// Face index.
        face: usize,
        /// The repeated vertex id.
        vertex: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("vertex {vertex} has a non-finite coordinate ({value})")]
    NonFiniteCoordinate {
        /// Vertex index.
        vertex: usize,
        /// The offending value.
        value: f64,
    },
    /// More vertices or corners than 32-bit indices can address.
    #[error("the mesh is too large: {0} exceeds the 32-bit index range")]
    TooLarge(usize),
}

/// What went wrong on one line of an OBJ file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ObjErrorKind {
    /// A token that should be a number is not one.
    #[error("cannot read '{0}' as a number")]
    BadNumber(String),
    /// A `v` record with fewer than three coordinates.
    #[error("vertex has {0} coordinates; 3 are needed")]
    TooFewCoordinates(usize),
    /// NaN or infinity as a coordinate.
    #[error("vertex coordinate '{0}' is not finite")]
    NonFiniteCoordinate(String),
    /// A face corner that is not `v`, `v/vt`, `v//vn` or `v/vt/vn`.
    #[error("cannot read face corner '{0}' (expected v, v/vt, v//vn or v/vt/vn)")]
    BadCorner(String),
    /// Index 0 (OBJ indices start at 1).
    #[error("face refers to vertex 0, but OBJ indices start at 1")]
    ZeroIndex,
    /// A face index past the vertices defined so far.
    #[error("face refers to vertex {index}, but only {count} vertices are defined")]
    IndexOutOfRange {
        /// The index as written in the file.
        index: i64,
        /// Vertices defined before this line.
        count: usize,
    },
    /// A face with fewer than three corners.
    #[error("face has {0} vertices; at least 3 are needed")]
    FaceTooSmall(usize),
    /// A face lists a vertex twice.
    #[error("face repeats vertex {0}")]
    RepeatedVertex(usize),
}

/// An OBJ parse error: the 1-based line number and the problem.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("line {line}: {kind}")]
pub struct ObjError {
    /// 1-based line number (of the first physical line of a continued record).
    pub line: usize,
    /// What is wrong.
    pub kind: ObjErrorKind,
}

/// A failure of an iterative solver.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolveError {
    /// The iteration cap was reached before the tolerance.
    #[error(
        "conjugate gradient did not converge: relative residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e})"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// Relative residual reached.
        residual: f64,
        /// Requested tolerance.
        tolerance: f64,
    },
    /// The eigen-solver reached its iteration cap.
    #[error(
        "the eigen-solver did not converge: relative residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e})"
    )]
    EigenNotConverged {
        /// Iterations done.
        iterations: usize,
        /// Largest relative eigen-residual reached.
        residual: f64,
        /// Requested tolerance.
        tolerance: f64,
    },
    /// The progress callback asked to stop.
    #[error("the solve was cancelled by its progress callback after {iterations} iterations (relative residual {residual:.3e})")]
    Cancelled {
        /// Iterations done.
        iterations: usize,
        /// Relative residual reached.
        residual: f64,
    },
    /// A direction of non-positive curvature pᵗAp ≤ 0 was met.
    #[error("the matrix is not positive definite (pᵗAp = {curvature:.3e} at iteration {iteration}); if it is the singular Laplacian of a closed mesh, enable the constant nullspace")]
    NotPositiveDefinite {
        /// Iteration at which it was detected.
        iteration: usize,
        /// The value of pᵗAp.
        curvature: f64,
    },
    /// A sparse Cholesky factorization met a pivot that is not positive.
    #[error("the matrix is not positive definite: the Cholesky factorization met the pivot {pivot:.3e} at row {column}; a singular Laplacian needs a fixed value or a shift")]
    Factorization {
        /// The row (of the matrix as given) whose pivot failed.
        column: usize,
        /// The pivot's value.
        pivot: f64,
    },
    /// The matrix is not square, or sizes of matrix and vectors disagree.
    #[error("dimension mismatch: {0}")]
    DimensionMismatch(String),
    /// NaN or infinity in the matrix or the right-hand side.
    #[error("non-finite value in the {0}")]
    NonFinite(&'static str),
    /// A preconditioner could not be built.
    #[error("preconditioner failed: {0}")]
    Preconditioner(String),
    /// A row holds more entries than the solvers accept (a polygon with
    /// that many vertices couples all of them densely).
    #[error("row {row} of the matrix has {entries} entries, more than the {limit} the solvers accept; a polygon with that many vertices makes its rows dense: split such faces")]
    DenseRow {
        /// The row.
        row: usize,
        /// Its stored entries.
        entries: usize,
        /// The limit, [`crate::solve::MAX_ROW_ENTRIES`].
        limit: usize,
    },
    /// The matrix's structure is malformed (see [`crate::sparse::csr_from_raw`]).
    #[error("invalid CSR matrix: {0}")]
    InvalidMatrix(String),
    /// A solver for symmetric matrices was given a non-symmetric one.
    #[error("the matrix is not symmetric: entry ({row}, {col}) is {value} but ({col}, {row}) is {transposed}{hint}")]
    NotSymmetric {
        /// Row of the first mismatching entry.
        row: usize,
        /// Its column.
        col: usize,
        /// a_row,col.
        value: f64,
        /// a_col,row.
        transposed: f64,
        /// What to do instead, when the pattern says why (e.g. rows replaced by identity rows).
        hint: String,
    },
    /// CG reported convergence but the true residual ‖b − Ax‖ / ‖b‖,
    /// recomputed from x, misses the tolerance by more than a factor of 10
    /// (the recurrence drifted: an ill-conditioned or inconsistent system).
    #[error("the solve is inaccurate: the true relative residual is {actual:.3e}, the tolerance {tolerance:.1e} (conjugate gradient's recurrence claimed {claimed:.3e}); the system may be inconsistent or too ill-conditioned")]
    Inaccurate {
        /// The true relative residual.
        actual: f64,
        /// The recurrence's value.
        claimed: f64,
        /// Requested tolerance.
        tolerance: f64,
    },
}

/// The crate's error type.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    /// Invalid mesh data.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// Malformed OBJ text.
    #[error(transparent)]
    Obj(#[from] ObjError),
    /// A solver failed.
    #[error(transparent)]
    Solve(#[from] SolveError),
    /// An argument has the wrong length or value.
    #[error("invalid argument: {0}")]
    InvalidArgument(String),
    /// The operator cannot work on this mesh (e.g. isolated vertices, wrong topology).
    #[error("unsupported mesh: {0}")]
    UnsupportedMesh(String),
}

/// Shorthand for results of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;
