// Type declarations of the polyddg package, hand-written (the generated ones are vaguer). Their doc
// comments are the API reference: the documentation site is generated from this file.

/**
 * Discrete differential operators on polygonal meshes, after de Goes, Butts and Desbrun,
 * *Discrete Differential Operators on Polygonal Meshes* (ACM TOG 39(4), 2020), in WebAssembly.
 *
 * `await init()` once, then build a {@link Mesh} and call its operators. Every typed array going
 * in is copied into WebAssembly memory once and every array coming out is a fresh JavaScript copy
 * that survives `free()`. Errors are thrown as `Error` with a message that names the problem;
 * after an error everything keeps working.
 *
 * Meshes as they come: every operation works on every mesh that loads. Per-vertex and per-face
 * outputs are `NaN` exactly where a value is undefined (each method says where), and
 * {@link Mesh.diagnostics} counts what was skipped.
 *
 * @packageDocumentation
 * @module polyddg
 */

/** A sparse matrix in compressed sparse row form (row pointers, sorted column indices, values). */
export interface Csr {
  /** Number of rows. */
  rows: number;
  /** Number of columns. */
  cols: number;
  /** Row pointers, length rows + 1, starting at 0 and non-decreasing. */
  indptr: Uint32Array;
  /** Column index of each stored entry, strictly increasing within each row. */
  indices: Uint32Array;
  /** The stored entries, finite. */
  values: Float64Array;
}

/** How many elements have one kind of problem, with a few of them. */
export interface ElementIssue {
  /** Number of elements with the problem. */
  count: number;
  /** Up to 8 element indices. */
  examples: Uint32Array;
}

/** Counts, topology and problems of a mesh, from {@link Mesh.diagnostics}. */
export interface Diagnostics {
  /** Number of vertices V. */
  vertexCount: number;
  /** Number of faces F. */
  faceCount: number;
  /** Number of edges E. */
  edgeCount: number;
  /** [degree, number of faces] pairs, by degree. */
  faceDegrees: [number, number][];
  /** Edges with one incident face. */
  boundaryEdges: number;
  /** Closed loops of boundary edges. */
  boundaryLoops: number;
  /** Connected components, a vertex in no face counting as one. */
  components: number;
  /** V − E + F. */
  eulerCharacteristic: number;
  /** A connected manifold with one boundary loop and genus 0: what the parameterizations accept. */
  isDisk: boolean;
  /** A closed connected manifold of genus 0; a disk once a hole is cut ({@link Mesh.cutHole}). */
  isSphere: boolean;
  /** Edges shared by more than two faces. */
  nonManifoldEdges: ElementIssue;
  /** Edges whose two faces traverse them in the same direction. */
  inconsistentlyOrientedEdges: ElementIssue;
  /** Vertices whose faces form more than one fan. */
  nonManifoldVertices: ElementIssue;
  /** Vertices in no face. */
  isolatedVertices: ElementIssue;
  /** Faces with a_f ≤ 10⁻¹² · (mean edge length)² (§4.4). */
  degenerateFaces: ElementIssue;
  /** Faces whose vertices leave their best-fit plane. */
  nonPlanarFaces: ElementIssue;
  /** Vertices whose faces' vector areas cancel or vanish: they get a fallback normal (their largest face's, or the least-squares plane of their neighbours). */
  verticesWithoutNormal: ElementIssue;
  /** Vertices whose faces all have zero area: mean and principal curvatures are NaN there. */
  verticesWithoutArea: ElementIssue;
  /** Face-connected components (vertices in no face not counted); applications solve each by itself. */
  faceComponents: number;
  /** Largest vertex height over a face's plane, relative to its mean edge length. */
  maxNonPlanarity: number;
  /** True when no edge or vertex is non-manifold. */
  isManifold: boolean;
  /** One sentence per problem found (empty for a clean, consistently oriented manifold). */
  problems: string[];
}

/** Progress of a running solve, passed to `onProgress`. */
export interface SolveProgress {
  /** Iterations done so far (0 at the first call). */
  iteration: number;
  /** Current relative residual. */
  residual: number;
}

/** Progress reporting shared by every solve. */
export interface ProgressOptions {
  /** Called at the start and every `progressEvery` iterations; return `false` to cancel (the solve then throws). */
  onProgress?: (progress: SolveProgress) => boolean | void;
  /** Iterations between `onProgress` calls. Default 10. */
  progressEvery?: number;
}

/** The preconditioners of conjugate gradient: smoothed-aggregation multigrid, incomplete Cholesky IC(0), Jacobi, or none. */
export type PreconditionerName = "amg" | "ic0" | "jacobi" | "none";

/** Options of {@link solveSymmetric}. */
export interface SolveOptions extends ProgressOptions {
  /** Relative residual ‖b − Ax‖ / ‖b‖ to reach. Default 1e-10. */
  tolerance?: number;
  /** Absolute residual that also counts as converged. Default 0. */
  absoluteTolerance?: number;
  /** Iteration cap. Default max(1000, 10 n). */
  maxIterations?: number;
  /** Default "amg" (smoothed-aggregation multigrid; iteration counts that barely grow with n). */
  preconditioner?: PreconditionerName;
  /** Treat constants as the kernel (the Laplacian of a closed connected mesh): the mean of the right-hand side is removed. Default false. */
  constantNullspace?: boolean;
  /** Start from this vector (n values). */
  initialGuess?: Float64Array | number[];
}

/** The solution of a linear solve and how it went. */
export interface SolveResult {
  /** The solution, n values. */
  x: Float64Array;
  /** Conjugate-gradient iterations. */
  iterations: number;
  /** The true relative residual ‖b − Ax‖ / ‖b‖, recomputed from x (over the free entries when some are fixed). */
  residual: number;
  /** Milliseconds building the preconditioner (for a prepared solver: rebuilding it for a new fixed set, usually 0). */
  setupMs: number;
  /** Milliseconds in conjugate gradient. */
  solveMs: number;
}

/** Options of {@link prepareSolver}. */
export interface PrepareOptions {
  /** Default "amg". */
  preconditioner?: PreconditionerName;
  /** 1 for scalar operators; 2 for a 2V×2V vector Laplacian (unknowns 2v, 2v+1), which selects the parallel-transport multigrid. Default 1. */
  blockSize?: 1 | 2;
}

/** Options of {@link PreparedSolver.solve}. */
export interface PreparedSolveOptions extends ProgressOptions {
  /** Relative residual to reach. Default 1e-10. */
  tolerance?: number;
  /** Absolute residual that also counts as converged. Default 0. */
  absoluteTolerance?: number;
  /** Iteration cap. Default max(1000, 10 n). */
  maxIterations?: number;
  /** Treat constants as the kernel. Default false. */
  constantNullspace?: boolean;
  /** Start from this vector instead of the previous solution. */
  initialGuess?: Float64Array | number[];
  /** Start from the previous solution. Default true. */
  warmStart?: boolean;
  /** Entries held at given values (constraints); may change from solve to solve. */
  fixed?: FixedEntries;
}

/** Unknowns held at given values in a prepared solve. */
export interface FixedEntries {
  /** The fixed unknowns. */
  indices: Uint32Array | number[];
  /** Their values, one per index. */
  values: Float64Array | number[];
}

/**
 * A matrix with its preconditioner built once, for many solves (warm starts, changing
 * constraints, time steps). Made by {@link prepareSolver}.
 */
export class PreparedSolver {
  private constructor();
  /** Milliseconds spent building the preconditioner. */
  readonly setupMs: number;
  /** Number of unknowns. */
  readonly rows: number;
  /** Times the preconditioner was built: it is rebuilt, with the fixed entries pinned, when a solve fixes more than n/50 entries it was not built with, or frees one it was built with; other changes of the fixed set refit it by a sparse Galerkin update of its coarse levels. */
  readonly builds: number;
  /**
   * Adds `shift` to the diagonal of A, keeping the preconditioner (e.g. a new time step or penalty weights).
   * @param shift n values.
   */
  shiftDiagonal(shift: Float64Array | number[]): void;
  /** Rebuilds the preconditioner for the current matrix. */
  rebuild(): void;
  /**
   * Solves A x = b, warm-started from the previous solution; a zero right-hand side returns zero at once.
   * @param rhs b, n values.
   * @throws Error when it does not converge, misses the tolerance by more than 10×, or is cancelled by `onProgress`.
   */
  solve(rhs: Float64Array | number[], options?: PreparedSolveOptions): SolveResult;
  /** Releases the WebAssembly memory of this solver. Using it afterwards, or freeing it twice, throws an Error. */
  free(): void;
}

/** A direction a field must follow at a vertex. */
export interface DirectionConstraint {
  /** The vertex (0-based). */
  vertex: number;
  /** A 3D direction, projected onto the vertex's tangent plane. */
  direction: [number, number, number];
}

/** Options of {@link Mesh.smoothestDirectionField}. */
export interface DirectionFieldOptions {
  /** n: 1 vector field, 2 line field, 4 cross field, 6 … (1 to 12). Default 1. */
  degree?: number;
  /** Directions the field must take at some vertices. Default none: the globally smoothest field. */
  constraints?: DirectionConstraint[];
  /** Stabilization λ of the vector Laplacian (Eq. 13). Default 1. */
  lambda?: number;
  /** Soft alignment weight (a positive number): the field then minimizes its energy plus weight · Σ a_v |u_v − ĉ_v|², and is returned as solved (at a constrained vertex, its direction nearest the constraint). Omitted: constraints are met exactly. */
  alignmentWeight?: number;
  /** Convergence tolerance in (0, 1): with constraints the relative residual of the linear solve (default 1e-9; 1e-6 is plenty for display and makes interactive re-solves faster), without them the relative eigen-residual of the smoothest field (default 1e-5), a solve that also stops once the field's energy changed by at most min(1e-8, tolerance) relative in each of four iterations and the eigen-residual did not grow in the last one (any field of the bottom eigenspace is as smooth). */
  tolerance?: number;
  /**
   * How exact constraints are solved. `"direct"`: a sparse Cholesky factor of L^∇ with the constrained vertices
   * pinned, kept by the mesh, so that a stroke drawn or undone costs two triangular solves and a small dense
   * border on that factor (exact; `tolerance` does not apply). `"amg"`: multigrid CG warm-started from the last
   * field. `"auto"` (default): CG for the mesh's first constrained solve (a single call), the factor from the
   * second on (an editor), for components of 20,000 to 150,000 vertices (smaller ones re-solve by CG in a few
   * milliseconds); so the second constrained solve pays for the factorization. Soft constraints and the unconstrained field always use multigrid.
   */
  solver?: LinearSolverName;
}

/** Options of {@link Mesh.geodesicDistance}. */
export interface GeodesicOptions {
  /** Shortest heat time t = timeFactor · h², h the mean edge length. Default 0.5. */
  timeFactor?: number;
  /** Double the heat time (at most 6 times) while a query's heat is negative on more than 0.5% of the area, or below 1e-280 anywhere (meshes some 500 edges across); the mesh's kept solver keeps the longer time for later queries with the same options. Default true. */
  adaptTime?: boolean;
  /** Stabilization λ (Eq. 13). Default 1/3 (the isotropic nine-point stencil on square faces). */
  lambda?: number;
}

/** Options of {@link Mesh.poissonEditing}. */
export interface EditingOptions {
  /** Vertices held at `fixedPositions` (handles and anchors). */
  fixedVertices?: Uint32Array | number[];
  /** 3 coordinates per fixed vertex. */
  fixedPositions?: Float64Array | number[];
  /** Stabilization λ (Eq. 13). Default 1. */
  lambda?: number;
  /** `"rest"` (default) keeps the rest points in the stabilization; `"flatten"` drops them (Fig. 6, centre). */
  stabilization?: "rest" | "flatten";
  /**
   * `"direct"` factors L with the fixed vertices pinned (sparse Cholesky), so a drag frame is three pairs of
   * triangular solves, and a handle added or removed the same solves with a small dense border on that factor
   * (a refactorization when the border would cost more); `"amg"` solves by multigrid CG warm-started from the last result (relative residual
   * 1e-10); `"auto"` (default) factors meshes of up to 150,000 vertices, and leaves to CG a Laplacian that is
   * not definite on the free vertices (λ = 0 on quads), which `"direct"` refuses.
   */
  solver?: LinearSolverName;
}

/** How a parameterization solves its repeated linear systems: `"auto"`, `"direct"` (sparse Cholesky) or `"amg"` (multigrid CG). */
export type LinearSolverName = "auto" | "direct" | "amg";

/** Options of {@link Mesh.arapParameterization}. */
export interface ArapOptions {
  /** Stabilization λ of the polygon Laplacian. Default 1. */
  lambda?: number;
  /** Stop when ‖∇E‖∞ falls below this. Default 1e-4. */
  gradientTolerance?: number;
  /** Local/global iteration cap. Default 200. */
  maxIterations?: number;
  /**
   * The global step's solver: `"direct"` factors the Laplacian once (sparse Cholesky, nested dissection) and
   * substitutes each iteration; `"amg"` runs warm-started multigrid CG; `"auto"` (default) factors up to
   * 60,000 vertices.
   */
  solver?: LinearSolverName;
}

/** Options of {@link Mesh.spectralConformal}. */
export interface SpectralOptions {
  /** Stabilization λ; small values keep the map conformal on non-planar faces. Default 0.01. */
  lambda?: number;
  /** The area term: Σ_f a_f det F_f as the deformation gradient sees it (default, positive semi-definite for every λ), or the polygons' 2D vector areas as in the paper. */
  area?: "deformation-gradient" | "polygon-areas";
  /** Relative eigen-residual to reach. Default 1e-8. */
  tolerance?: number;
  /** Iteration cap of the inverse subspace iteration. Default 200. */
  maxIterations?: number;
  /**
   * The inverse iteration's solver: `"direct"` factors L_C once (sparse Cholesky), so each iteration is exact and
   * a few suffice; `"amg"` runs multigrid CG per iteration; `"auto"` (default) factors up to 80,000 vertices.
   */
  solver?: LinearSolverName;
}

/** Options of {@link Mesh.minimizeDistortion}. */
export interface DistortionOptions {
  /** The isotropic energy minimized. Default "symmetric-dirichlet". */
  energy?: "symmetric-dirichlet" | "arap" | "conformal";
  /** Stabilization λ. Default 1. */
  lambda?: number;
  /** Stop when ‖∇E‖∞ falls below this. Default 1e-4. */
  gradientTolerance?: number;
  /** Newton iteration cap. Default 100. */
  maxIterations?: number;
  /** Start from this map (2V) instead of the Tutte embedding; it must not invert any face. */
  initial?: Float64Array | number[];
  /**
   * The Newton systems' solver: `"direct"` refactors sparse Cholesky each step on one symbolic analysis (the
   * Hessian's pattern never changes); `"amg"` runs inexact multigrid CG; `"auto"` (default) factors up to
   * 80,000 unknowns (40,000 vertices).
   */
  solver?: LinearSolverName;
}

/** An iterative parameterization: the map and how it converged. */
export interface ParameterizationResult {
  /** Texture coordinates, 2 per vertex; NaN at vertices in no face. */
  uv: Float64Array;
  /** Iterations done. */
  iterations: number;
  /** The energy after each iteration. */
  energies: Float64Array;
  /** ‖∇E‖∞ at the end. */
  gradientNorm: number;
  /** Conjugate-gradient iterations over all linear solves; 0 where the system is factored instead (ARAP up to 60,000 vertices, projected Newton up to 40,000). */
  linearIterations: number;
  /** Faces whose rest polygon is degenerate, left out of the energy. */
  skippedFaces: number;
}

/** The spectral conformal map and its eigenpair. */
export interface SpectralResult {
  /** Texture coordinates, 2 per vertex, scaled to the mesh's area. */
  uv: Float64Array;
  /** The Fiedler eigenvalue σ of L_C U = σ B U. */
  eigenvalue: number;
  /** Inverse subspace iterations. */
  iterations: number;
  /** Conjugate-gradient iterations over all inner solves (0 when factored). */
  linearIterations: number;
}

/** Per-face face-based curvatures of the shape operator. */
export interface FaceCurvatures {
  /** Mean curvature trace(S_f)/2, F values; NaN on zero-area faces. */
  mean: Float64Array;
  /** Gaussian curvature det(S_f), F values; NaN on zero-area faces. */
  gaussian: Float64Array;
}

/** Per-vertex curvatures of the adjoint shape operator S̃_v (Eq. 26); NaN where {@link Mesh.meanCurvature} is. */
export interface PrincipalCurvatures {
  /** (k₁ + k₂)/2, V values. */
  mean: Float64Array;
  /** k₁ k₂, V values. */
  gaussian: Float64Array;
  /** The larger principal curvature, V values. */
  k1: Float64Array;
  /** The smaller principal curvature, V values. */
  k2: Float64Array;
  /** Unit direction of k₁, 3 per vertex. */
  d1: Float64Array;
  /** Unit direction of k₂, 3 per vertex. */
  d2: Float64Array;
}

/** Singular faces of an n-direction field. */
export interface Singularities {
  /** The faces around which the field turns. */
  faces: Uint32Array;
  /** Their indices, multiples of 1/n; they add up to the Euler characteristic. */
  indices: Float64Array;
}

/** Options of {@link Mesh.fieldStreamlines}. */
export interface StreamlineOptions {
  /** Distance between neighbouring parallel lines, in mesh units. Required. */
  spacing: number;
  /**
   * Upper bound on the work: the samples, a quarter spacing apart, taken along all lines. Tracing stops there,
   * so a spacing far below the mesh's size returns partial lines instead of running on. Default 2,000,000.
   */
  maxSamples?: number;
}

/** Polylines on the surface: line k is `points[3·offsets[k] .. 3·offsets[k + 1])`. */
export interface Streamlines {
  /** Points of all lines, one after the other, 3 values each; each lies on a mesh edge except a line's ends. */
  points: Float32Array;
  /** Start of each line (in points), plus the total at the end; `offsets.length − 1` lines. */
  offsets: Uint32Array;
}

/** Line segments of suggestive contours and silhouettes. */
export interface Contours {
  /** Suggestive contours: segment end points, 6 per segment. */
  suggestive: Float32Array;
  /** Silhouettes: segment end points, 6 per segment. */
  silhouette: Float32Array;
}

/** A new mesh made from part of another, with the way back to the other's indices. */
export interface Submesh {
  /** The new mesh (free it when done). */
  mesh: Mesh;
  /** `vertices[i]`: the original index of the new mesh's vertex i. */
  vertices: Uint32Array;
  /** `faces[f]`: the original index of the new mesh's face f. */
  faces: Uint32Array;
}

/** Options of {@link Mesh.cleaned}; each repair is on unless turned off. */
export interface CleanOptions {
  /** Merge vertices closer than this distance (0, the default: exact duplicates); `false` keeps them. */
  mergeVertices?: number | boolean;
  /** Remove zero-area faces (and faces that repeat a vertex after merging). Default true. */
  removeDegenerate?: boolean;
  /** Remove vertices in no face. Default true. */
  removeIsolated?: boolean;
  /** Orient faces consistently across manifold edges, closed components outward. Default true. */
  orient?: boolean;
}

/** A repaired mesh and what the repair changed. */
export interface CleanedMesh {
  /** The repaired mesh (free it when done). */
  mesh: Mesh;
  /** `vertexMap[v]`: input vertex v's new index, 0xFFFFFFFF if removed. */
  vertexMap: Uint32Array;
  /** `faceMap[f]`: the input face of new face f. */
  faceMap: Uint32Array;
  /** Vertices merged into another. */
  mergedVertices: number;
  /** Faces removed. */
  removedFaces: number;
  /** Vertices removed (unused after the repair). */
  removedVertices: number;
  /** Faces whose orientation was reversed. */
  flippedFaces: number;
}

/** Distortion of a parameterization, per face. */
export interface Distortion {
  /** Quasi-conformal distortion σ₁/σ₂ ≥ 1 of the face's deformation gradient; NaN on faces whose rest polygon is degenerate. */
  conformal: Float64Array;
  /** Area distortion σ₁σ₂, unsigned (a face the map flips has a positive value too); NaN on faces whose rest polygon is degenerate. */
  area: Float64Array;
}

/** Display triangles of the polygons. */
export interface DisplayTriangles {
  /** Vertex indices, 3 per triangle. */
  indices: Uint32Array;
  /** The polygon of each triangle. */
  triangleFaces: Uint32Array;
}

/**
 * Loads the WebAssembly module once; later calls return the same promise. In Node a path or a file
 * URL is read from disk; in browsers the module is fetched beside `index.js` unless a URL,
 * `Response`, bytes or `WebAssembly.Module` is given. Calls made before it resolves throw.
 * @throws (rejects) Error when called again with a different input: the module loads once per page, worker or process.
 */
export function init(input?: string | URL | Response | BufferSource | WebAssembly.Module): Promise<void>;

/** The experiments {@link paperExperiment} runs. */
export type PaperExperimentName = "fig2-mean-curvature" | "fig3-gradient" | "fig3-covariant-derivative" | "fig4-poisson" | "fig8-shape-operator";

/** One mesh family's errors over its refinements. */
export interface ExperimentSeries {
  /** The family, e.g. "quads". */
  family: string;
  /** 1 / mean edge length of each refinement. */
  resolution: number[];
  /** The error at each refinement. */
  error: number[];
  /** Faces of each refinement. */
  faces: number[];
  /** The rate of convergence: the least-squares slope of −log error against log resolution. */
  slope: number;
}

/** One row of Fig. 2: a hexagonal torus and its fan triangulation. */
export interface TriangulationComparison {
  /** Hexagons of the torus. */
  faces: number;
  /** L∞ error of the vertex mean curvature on the polygons. */
  polygons: number;
  /** The same on the fan triangulation. */
  fanTriangles: number;
}

/** What {@link paperExperiment} measured, beside what the paper reports. */
export interface PaperExperiment {
  /** The experiment's name. */
  name: PaperExperimentName;
  /** Its title, e.g. "Fig. 4: Poisson on the sphere". */
  title: string;
  /** What the error measures. */
  measure: string;
  /** What the paper reports. */
  paper: string;
  /** The smallest rate each series must reach, as the acceptance tests assert (empty for Fig. 2). */
  requiredSlopes: number[];
  /** The convergence series (empty for Fig. 2). */
  series: ExperimentSeries[];
  /** Fig. 2's polygon against triangulation rows (empty otherwise). */
  comparisons: TriangulationComparison[];
}

/**
 * Runs one of the paper's §7.1 experiments at the refinements of the acceptance tests (a second or
 * two each) and returns the measured errors and rates, so a reader can verify the library in their
 * own browser.
 * @throws Error for an unknown name.
 */
export function paperExperiment(name: PaperExperimentName): PaperExperiment;

/** Bytes of WebAssembly linear memory in use by the module (grows, never shrinks; freed memory is reused). */
export function wasmMemoryBytes(): number;

/**
 * Preconditioned conjugate gradient on a symmetric positive (semi-)definite matrix. The returned
 * `residual` is the true relative residual ‖b − Ax‖ / ‖b‖; a zero right-hand side returns x = 0 at
 * once.
 * @param matrix A, square, symmetric.
 * @param rhs b, n values.
 * @throws Error when the matrix is malformed (the message names the row or entry), not symmetric
 * (relative 1e-12; for rows replaced by identity rows it says how to eliminate fixed unknowns
 * instead), not positive definite, when the solve does not converge, misses the tolerance by more
 * than 10×, or is cancelled.
 */
export function solveSymmetric(matrix: Csr, rhs: Float64Array | number[], options?: SolveOptions): SolveResult;

/** Arrays for a three.js BufferGeometry (indexed: vertices shared by the display triangles). */
export interface BufferGeometryArrays {
  /** 3 per vertex. */
  position: Float32Array;
  /** Vertex normals, 3 per vertex. */
  normal: Float32Array;
  /** Display triangles (3 per triangle), from `displayTriangles()`. */
  index: Uint32Array;
  /** The polygon of each triangle. */
  triangleFaces: Uint32Array;
  /** Polygon edges as vertex pairs (2E), for a wireframe that never shows the triangulation. */
  edges: Uint32Array;
  /** The same edges as positions (6E), for a `LineSegments`. */
  edgePositions: Float32Array;
}

/** Arrays for a flat-shaded BufferGeometry: triangles do not share vertices. */
export interface FlatBufferGeometryArrays {
  /** 9 per triangle. */
  position: Float32Array;
  /** Face normals, 9 per triangle. */
  normal: Float32Array;
  /** Always null: the triangles are unshared. */
  index: null;
  /** The polygon of each triangle. */
  triangleFaces: Uint32Array;
  /** Mesh vertex of each emitted vertex. */
  vertexOf: Uint32Array;
  /** Mesh face of each emitted vertex. */
  faceOf: Uint32Array;
  /** Polygon edges as vertex pairs (2E). */
  edges: Uint32Array;
  /** The same edges as positions (6E), for a `LineSegments`. */
  edgePositions: Float32Array;
}

/**
 * Arrays for a three.js BufferGeometry, without depending on three.js; copies. Display triangles
 * come from ear clipping each polygon in its own plane; no operator uses them.
 */
export function bufferGeometryArrays(mesh: Mesh, options?: { flat?: false }): BufferGeometryArrays;
/** Flat shading: unshared triangles with face normals and maps back to the mesh's vertices and faces. */
export function bufferGeometryArrays(mesh: Mesh, options: { flat: true }): FlatBufferGeometryArrays;

/**
 * A triangle Mesh from BufferGeometry arrays (position 3N, optional index 3T); merges identical
 * positions by default (`mergeVertices`). Triangles that collapse in the merge are dropped and
 * counted in `droppedTriangles`.
 * @throws Error for an index that is not an integer in range.
 */
export function meshFromBufferGeometryArrays(
  position: ArrayLike<number>,
  index?: ArrayLike<number> | null,
  options?: { mergeVertices?: boolean },
): Mesh & DroppedTriangles;

/** What {@link meshFromBufferGeometryArrays} adds to the mesh it returns. */
export interface DroppedTriangles {
  /** Triangles that collapsed when vertices were merged, left out of the mesh. */
  readonly droppedTriangles: number;
}

/**
 * Builds the preconditioner of a symmetric positive (semi-)definite matrix once, for many solves.
 * @throws Error for malformed or non-symmetric matrices, as {@link solveSymmetric} does.
 */
export function prepareSolver(matrix: Csr, options?: PrepareOptions): PreparedSolver;

/**
 * A polygon mesh (faces of any degree, planar or not, convex or not) and its operators. Nothing is
 * ever triangulated. Every method holds for coordinates from 1e-300 to 1e300: beyond 1e±60 it
 * works on a copy divided by a power of two and scales its results back, so a value is wrong only
 * where it is not representable (an area of 1e400; `Float32Array` points beyond about 1e±38).
 * Owns WebAssembly memory: call `free()` when done (a `FinalizationRegistry` frees forgotten meshes
 * eventually).
 */
export class Mesh {
  private constructor();
  /**
   * Parses OBJ text, keeping polygons (`v` and `f` records; `vt`, `vn`, groups and materials are skipped; negative indices count from the end).
   * @throws Error naming the line and the problem, e.g. "line 12: face refers to vertex 40, but only 38 vertices are defined".
   */
  static fromObj(text: string): Mesh;
  /**
   * A mesh from flat arrays.
   * @param positions 3V coordinates.
   * @param faceSizes F face sizes (≥ 3).
   * @param faceVertices Σ sizes vertex ids, 0-based, no vertex twice in a face.
   * @throws Error naming the face or vertex for bad lengths, indices, repeated vertices or NaN.
   */
  static fromArrays(positions: Float64Array | number[], faceSizes: Uint32Array | number[], faceVertices: Uint32Array | number[]): Mesh;
  /** Number of vertices V. */
  readonly vertexCount: number;
  /** Number of faces F. */
  readonly faceCount: number;
  /** Number of edges E. */
  readonly edgeCount: number;
  /** Vertex positions, 3V (copy). */
  positions(): Float64Array;
  /** Face sizes n_f, F. */
  faceSizes(): Uint32Array;
  /** Faces' vertex ids, concatenated (Σ n_f). */
  faceVertices(): Uint32Array;
  /** Edges as (low, high) vertex pairs, 2E; edge e runs from the lower to the higher vertex id. */
  edges(): Uint32Array;
  /**
   * The boundary (edges with one face) as loops of vertex ids, each following the faces'
   * orientation; empty on a closed mesh. A vertex where the boundary meets itself (non-manifold)
   * appears once per pass through it, so two loops touching there are traced as one; where
   * neighbouring faces disagree on orientation, a chain may stop before it closes.
   */
  boundaryLoops(): Uint32Array[];
  /** a_v = Σ_{f∋v} a_f / n_f (§6.3), V. */
  vertexAreas(): Float64Array;
  /** a_f = |½ Σ x_i × x_{i+1}| (Eq. 6), F. */
  faceAreas(): Float64Array;
  /** Normalized sums of incident vector areas (§5), 3V. Where they cancel or vanish, the normal of the largest face (or of the neighbours' least-squares plane); NaN at vertices in no face. */
  vertexNormals(): Float64Array;
  /**
   * The polygon Laplacian L = Σ_f D_fᵗ M_f D_f with M_f = a_f U_fᵗU_f + λ P_fᵗP_f (Eqs. 13–14), V×V,
   * symmetric positive semi-definite (the Dirichlet energy, Eq. 15); on triangles the cotan Laplacian for every λ.
   * @param lambda Stabilization λ ≥ 0. Default 1.
   */
  laplacian(lambda?: number): Csr;
  /** The gradient G_f = −(1/a_f) [n_f] E_fᵗ A_f (Eq. 7) as a 3F×V matrix; rows 3f..3f+2 are face f's; zero on zero-area faces (§4.4). */
  gradient(): Csr;
  /**
   * Vertex mean curvature H_v = n_v·(L X)_v / (2 a_v) (§7.1, Fig. 2), V; positive on a sphere with outward normals.
   * NaN at vertices in no face and at vertices all of whose faces have zero area.
   * @param lambda Stabilization λ. Default 1.
   */
  meanCurvature(lambda?: number): Float64Array;
  /** Face mean (trace/2) and Gaussian (determinant) curvature of the shape operator S_f = ½ T_fᵗ(G_f N_f + N_fᵗG_fᵗ)T_f (Eq. 23). */
  faceCurvatures(): FaceCurvatures;
  /** Vertex curvatures and principal directions of the adjoint shape operator (Eq. 26). */
  principalCurvatures(): PrincipalCurvatures;
  /**
   * Covariant derivative (Eqs. 16–18) of a tangent vector field: per face the world 3×3 tensor T_f(G_f^∇u)T_fᵗ,
   * row-major, row = derivative direction (9F). NaN on zero-area faces.
   * @param u World vectors, 3 per vertex.
   */
  covariantDerivative(u: Float64Array | number[]): Float64Array;
  /**
   * The smoothest n-direction field (§5.3–5.4, Knöppel et al. 2013, vector Laplacian of Eq. 20 with the n-th power
   * connection): one unit tangent representative per vertex (3V). Without constraints, the smallest eigenvector
   * by LOBPCG; with them, a linear solve in which constrained vertices take the projected direction exactly
   * (or, with `alignmentWeight`, are pulled towards it). The mesh keeps the solver of the last degree and λ:
   * calling again with new constraints reuses its multigrid hierarchy or its factor (see `solver`), and a
   * constrained CG solve warm-starts from the previous field of any call. Each face-connected component is solved by itself: through its constraints,
   * or as its own smoothest field when it has none. NaN at vertices in no face.
   * @throws Error for a constraint at a vertex in no face, unknown option names, polygons of more than 128 vertices, or non-convergence.
   */
  smoothestDirectionField(options?: DirectionFieldOptions): Float64Array;
  /**
   * Faces around which an n-direction field turns (§5.4).
   * @param directions One representative per vertex, 3V (as {@link Mesh.smoothestDirectionField} returns).
   * @param degree n.
   */
  directionFieldSingularities(directions: Float64Array | number[], degree: number): Singularities;
  /**
   * Evenly spaced streamlines of an n-direction field, traced polygon by polygon as Figs. 5 and 12 draw fields
   * (Jobard & Lefer 1997 spacing). Each polygon takes one n-direction, its vertices' directions averaged as n-th
   * powers in its plane; a line crosses the polygon straight along the branch closest to the one it arrived with.
   * Lines end at boundary and non-manifold edges, at polygons whose vertices disagree (around singularities)
   * and half a spacing from a parallel line; lines of different branches cross, so a 4-field reads as hatching.
   * @param directions One representative per vertex, 3V (as {@link Mesh.smoothestDirectionField} returns); non-finite entries are ignored.
   * @param degree n, 1 to 12.
   * @throws Error for a wrong length, a degree out of range, or a spacing that is not positive and finite.
   */
  fieldStreamlines(directions: Float64Array | number[], degree: number, options: StreamlineOptions): Streamlines;
  /**
   * Isolines {u = k · spacing}, k any integer, of a per-vertex scalar, traced per polygon (non-convex and
   * non-planar ones included): segment end points, 6 per segment. Faces with a non-finite value have none.
   * @param values One value per vertex, V.
   * @param spacing The distance between levels, positive.
   * @param maxSegments At most this many segments (default 2,000,000).
   * @throws Error for a wrong length or a spacing that is not positive and finite.
   */
  isolines(values: Float64Array | number[], spacing: number, maxSegments?: number): Float32Array;
  /**
   * Heat-method geodesic distance (§7.2, Crane et al. 2013) from the sources, V, 0 at the sources. Per
   * face-connected component: Infinity on components without a source; NaN at vertices in no face. The mesh
   * keeps the operators of its last options. The first query factors each component of up to 150,000 vertices
   * (sparse Cholesky of M + tL and of the pinned Laplacian), so later queries with the same options cost a few
   * triangular solves and a divergence: one more pair of solves per source up to 10 sources; with more, one
   * refactorization of the Laplacian with the sources held, about the time of ten solves. A component of up to 500,000 vertices factors
   * its heat step and solves its Poisson step by multigrid CG; a larger one solves both by CG, and its
   * distance far from the sources is less accurate (the heat there is below CG's tolerance).
   * @param sources Vertex ids.
   * @throws Error for a source that does not exist or is in no face.
   */
  geodesicDistance(sources: Uint32Array | number[], options?: GeodesicOptions): Float64Array;
  /**
   * Harmonic interpolation (L u = 0, Eq. 15, Fig. 1) of values given at some vertices, V. NaN on components
   * without a given value and at vertices in no face (unless given). A vertex given twice takes its last value.
   *
   * The mesh keeps the interpolator of the last λ and solver: calling again with new values at the same
   * vertices (a value being dragged) costs two triangular solves; a few vertices added or removed, the same
   * solves with a small dense border on that factor; many, one refactorization.
   * @param lambda Stabilization λ. Default 1.
   * @param solver `"direct"` factors L with the given vertices pinned (sparse Cholesky, nested dissection);
   *   `"amg"` solves by multigrid-preconditioned CG to a relative residual of 1e-10, warm-started from the
   *   last result; `"auto"` (default) factors components of up to 150,000 vertices, and leaves to CG one whose
   *   L is not definite on the free vertices (λ = 0 on quads: hourglass modes), which `"direct"` refuses.
   */
  interpolateScalars(
    vertices: Uint32Array | number[],
    values: Float64Array | number[],
    lambda?: number,
    solver?: LinearSolverName,
  ): Float64Array;
  /**
   * Vector Poisson interpolation (L^∇ u = 0, Eq. 20, Fig. 1) of tangent vectors given at some vertices, 3V.
   * NaN on components without a given vector and at vertices in no face. A vertex given twice takes its
   * last vector. The mesh keeps the interpolator as {@link Mesh.interpolateScalars} does.
   * @param vectors 3 per given vertex.
   * @param lambda Stabilization λ. Default 1.
   * @param solver As for {@link Mesh.interpolateScalars}; the factor is the complex one of L^∇.
   */
  interpolateVectors(
    vertices: Uint32Array | number[],
    vectors: Float64Array | number[],
    lambda?: number,
    solver?: LinearSolverName,
  ): Float64Array;
  /** Counts, topology and problems of the mesh, with examples. */
  diagnostics(): Diagnostics;
  /**
   * Deformation gradients G_f Y_f (§6.1) from this mesh (rest) to a pose: 9F, row-major, row r = ∂Y/∂x_r.
   * @param pose 3V positions.
   * @param options `complete: true` adds the normal map n_f n_f(Y)ᵗ, so the identity pose gives I. Default false.
   */
  deformationGradients(pose: Float64Array | number[], options?: { complete?: boolean }): Float64Array;
  /**
   * Poisson editing (Eq. 21, Figs. 6 and 9): new positions (3V) minimizing Σ_f a_f ‖G_f(Y − X J_f)‖² + λ‖P_f D_f(Y − X J_f)‖².
   * A face-connected component without fixed vertices keeps its centroid; vertices in no face stay where they are.
   * The mesh keeps the editor for the next call with the same λ, stabilization and solver: with the same fixed
   * vertices a drag frame re-solves with the kept factor (or warm-starts the multigrid from this result).
   * @param jacobians Per-face targets J_f, 9F, row-major.
   */
  poissonEditing(jacobians: Float64Array | number[], options?: EditingOptions): Float64Array;
  /**
   * Suggestive contours (zeros of the radial curvature u_vᵗ S̃_v u_v of the adjoint shape operator, Eq. 26, where
   * its derivative u_fᵗ G_f κ exceeds `threshold`) and silhouettes (zeros of n_vᵗ(x_v − o)) seen from `camera`,
   * traced per polygon (§7.2, Fig. 11).
   * @param camera The eye point o, 3 values.
   * @param threshold Default 0.
   */
  contours(camera: Float64Array | number[], threshold?: number): Contours;
  /**
   * Tutte embedding of a disk: the boundary loop on the unit circle by arc length, uniform weights inside; 2V.
   * Vertices in no face get NaN, here and in every parameterization.
   * @throws Error for other topologies, naming components, boundary loops and genus (parameterize each of `components()` by itself).
   */
  tutteEmbedding(): Float64Array;
  /** Local/global ARAP (Eq. 22, Liu et al. 2008) with F_f = T_fᵗ G_f U_f and the polygon Laplacian as the global matrix, from the Tutte embedding, on the mesh rescaled to unit area. */
  arapParameterization(options?: ArapOptions): ParameterizationResult;
  /** Spectral conformal parameterization (§7.2, Figs. 7 and 10, Mullen et al. 2008): the Fiedler pair of L_C U = σ B U with L_C = L ⊗ I₂ − M_𝒜 and B the boundary coordinates, by inverse subspace iteration with block multigrid. */
  spectralConformal(options?: SpectralOptions): SpectralResult;
  /** Projected Newton on Eq. 22 with analytic eigensystems (Smith et al. 2019) and the flip-avoiding line search (Smith & Schaefer 2015), from the Tutte embedding or `initial`. */
  minimizeDistortion(options?: DistortionOptions): ParameterizationResult;
  /**
   * This mesh without the `faces` faces nearest face `seed` (breadth first): opens a closed genus-0 mesh into a disk.
   * @throws Error for a seed that does not exist, or a hole of every face.
   */
  cutHole(seed: number, faces: number): Submesh;
  /** A repaired copy, as a mesh editor would make it, with the index maps. */
  cleaned(options?: CleanOptions): CleanedMesh;
  /** The face-connected components as meshes of their own. Vertices in no face are in none. */
  components(): Submesh[];
  /**
   * Per-face distortion of a parameterization (§7.2, Fig. 10).
   * @param uv 2 per vertex.
   */
  parameterizationDistortion(uv: Float64Array | number[]): Distortion;
  /** Triangles for display only (ear clipping of each polygon in its plane; no operator uses them). */
  displayTriangles(): DisplayTriangles;
  /** The mesh as OBJ text (polygons kept). */
  toObj(): string;
  /** Releases the WebAssembly memory of this mesh. Using the mesh afterwards, or freeing it twice, throws an Error. */
  free(): void;
}
