// Type declarations of the polyddg package (hand-written: the generated ones are vaguer).

/** A sparse matrix in compressed sparse row form. */
export interface Csr {
  rows: number;
  cols: number;
  /** Row pointers, length rows + 1. */
  indptr: Uint32Array;
  /** Column index of each stored entry, sorted within each row. */
  indices: Uint32Array;
  values: Float64Array;
}

export interface ElementIssue {
  count: number;
  /** Up to 8 element indices. */
  examples: Uint32Array;
}

export interface Diagnostics {
  vertexCount: number;
  faceCount: number;
  edgeCount: number;
  /** [degree, number of faces] pairs. */
  faceDegrees: [number, number][];
  boundaryEdges: number;
  boundaryLoops: number;
  components: number;
  eulerCharacteristic: number;
  nonManifoldEdges: ElementIssue;
  inconsistentlyOrientedEdges: ElementIssue;
  nonManifoldVertices: ElementIssue;
  isolatedVertices: ElementIssue;
  degenerateFaces: ElementIssue;
  nonPlanarFaces: ElementIssue;
  /** Vertices whose faces' vector areas cancel or vanish: they get a fallback normal (their largest face's, or the least-squares plane of their neighbours). */
  verticesWithoutNormal: ElementIssue;
  /** Vertices whose faces all have zero area: mean and principal curvatures are NaN there. */
  verticesWithoutArea: ElementIssue;
  /** Face-connected components (vertices in no face not counted); applications solve each by itself. */
  faceComponents: number;
  /** Largest vertex height over a face's plane, relative to its mean edge length. */
  maxNonPlanarity: number;
  isManifold: boolean;
  /** One sentence per problem found. */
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

export type PreconditionerName = "amg" | "ic0" | "jacobi" | "none";

export interface SolveOptions extends ProgressOptions {
  /** Relative residual |b − Ax| / |b| to reach. Default 1e-10. */
  tolerance?: number;
  /** Absolute residual that also counts as converged. Default 0. */
  absoluteTolerance?: number;
  /** Iteration cap. Default max(1000, 10 n). */
  maxIterations?: number;
  /** Default "amg" (smoothed-aggregation multigrid; iteration counts that barely grow with n). */
  preconditioner?: PreconditionerName;
  /** Treat constants as the kernel (Laplacian of a closed connected mesh). */
  constantNullspace?: boolean;
  /** Warm start. */
  initialGuess?: Float64Array | number[];
}

export interface SolveResult {
  x: Float64Array;
  iterations: number;
  /** The true relative residual ‖b − Ax‖ / ‖b‖, recomputed from x (over the free entries when some are fixed). */
  residual: number;
  /** Milliseconds building the preconditioner (for a prepared solver: rebuilding it for a new fixed set, usually 0). */
  setupMs: number;
  /** Milliseconds in conjugate gradient. */
  solveMs: number;
}

export interface PrepareOptions {
  /** Default "amg". */
  preconditioner?: PreconditionerName;
  /** 1 for scalar operators; 2 for a 2V×2V vector Laplacian (unknowns 2v, 2v+1), which selects the parallel-transport multigrid. Default 1. */
  blockSize?: 1 | 2;
}

export interface PreparedSolveOptions extends ProgressOptions {
  tolerance?: number;
  absoluteTolerance?: number;
  maxIterations?: number;
  constantNullspace?: boolean;
  /** Start from this vector instead of the previous solution. */
  initialGuess?: Float64Array | number[];
  /** Start from the previous solution. Default true. */
  warmStart?: boolean;
  /** Entries held at given values (constraints); may change from solve to solve. */
  fixed?: { indices: Uint32Array | number[]; values: Float64Array | number[] };
}

/** A matrix with its preconditioner built once, for many solves (warm starts, changing constraints). */
export class PreparedSolver {
  private constructor();
  /** Milliseconds spent building the preconditioner. */
  readonly setupMs: number;
  /** Number of unknowns. */
  readonly rows: number;
  /** Times the preconditioner was built (it is rebuilt when the fixed set changes by more than n/50 entries, and refitted by a sparse update for smaller changes). */
  readonly builds: number;
  /** Adds `shift` (n values) to the diagonal of A, keeping the preconditioner (e.g. a new time step or penalty weights). */
  shiftDiagonal(shift: Float64Array | number[]): void;
  /** Rebuilds the preconditioner for the current matrix. */
  rebuild(): void;
  /** Solves A x = b; a zero right-hand side returns zero at once. Throws when it does not converge, misses the tolerance by more than 10×, or is cancelled. */
  solve(rhs: Float64Array | number[], options?: PreparedSolveOptions): SolveResult;
  /** Releases the WebAssembly memory of this solver. Using it afterwards, or freeing it twice, throws an Error. */
  free(): void;
}

export interface DirectionConstraint {
  vertex: number;
  direction: [number, number, number];
}

export interface DirectionFieldOptions {
  /** n: 1 vector field, 2 line field, 4 cross field, 6 … (1 to 12). Default 1. */
  degree?: number;
  constraints?: DirectionConstraint[];
  /** Stabilization λ of the vector Laplacian. Default 1. */
  lambda?: number;
  /** Soft alignment weight (a positive number): the field then minimizes its energy plus weight · Σ a_v |u_v − ĉ_v|², and is returned as solved (at a constrained vertex, its direction nearest the constraint). Omitted: constraints are met exactly. */
  alignmentWeight?: number;
  /** Convergence tolerance in (0, 1): with constraints the relative residual of the linear solve (default 1e-9; 1e-6 is plenty for display and makes interactive re-solves faster), without them the relative eigen-residual of the smoothest field (default 1e-5). */
  tolerance?: number;
}

export interface GeodesicOptions {
  /** Heat time t = timeFactor · h², h the longest polygon diagonal. Default 1. */
  timeFactor?: number;
  /** Stabilization λ. Default 1. */
  lambda?: number;
}

/**
 * Loads the WebAssembly module once; later calls return the same promise. In Node a path or a file
 * URL is read from disk. A later call with a different input rejects with an Error (the module
 * loads once per page, worker or process).
 */
export function init(input?: string | URL | Response | BufferSource | WebAssembly.Module): Promise<void>;

/** Bytes of WebAssembly linear memory in use by the module (grows, never shrinks; freed memory is reused). */
export function wasmMemoryBytes(): number;

/**
 * Preconditioned conjugate gradient on a symmetric positive (semi-)definite matrix. Throws an Error
 * when the matrix is malformed (the message names the row or entry), not symmetric (relative 1e-12;
 * for rows replaced by identity rows it says how to eliminate fixed unknowns instead), when the
 * solve does not converge, or when the true residual misses the tolerance by more than 10×. The
 * returned `residual` is the true relative residual ‖b − Ax‖ / ‖b‖; a zero right-hand side returns
 * x = 0 at once.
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
  index: null;
  triangleFaces: Uint32Array;
  /** Mesh vertex of each emitted vertex. */
  vertexOf: Uint32Array;
  /** Mesh face of each emitted vertex. */
  faceOf: Uint32Array;
  edges: Uint32Array;
  edgePositions: Float32Array;
}

/** Arrays for a three.js BufferGeometry (no three.js dependency); copies. */
export function bufferGeometryArrays(mesh: Mesh, options?: { flat?: false }): BufferGeometryArrays;
export function bufferGeometryArrays(mesh: Mesh, options: { flat: true }): FlatBufferGeometryArrays;

/**
 * A triangle Mesh from BufferGeometry arrays (position 3N, optional index 3T); merges identical
 * positions by default. Triangles that collapse in the merge are dropped and counted in
 * `droppedTriangles`; an index that is not an integer in range throws.
 */
export function meshFromBufferGeometryArrays(
  position: ArrayLike<number>,
  index?: ArrayLike<number> | null,
  options?: { mergeVertices?: boolean },
): Mesh & { readonly droppedTriangles: number };

/** Builds the preconditioner of a symmetric positive (semi-)definite matrix once, for many solves. Throws for malformed or non-symmetric matrices, as `solveSymmetric` does. */
export function prepareSolver(matrix: Csr, options?: PrepareOptions): PreparedSolver;

/** A polygon mesh (faces of any degree, planar or not) and its operators. */
export class Mesh {
  private constructor();
  /** Parses OBJ text, keeping polygons. Throws an Error naming the line and the problem. */
  static fromObj(text: string): Mesh;
  /** positions: 3V coordinates; faceSizes: F sizes; faceVertices: Σ sizes vertex ids (0-based). */
  static fromArrays(positions: Float64Array | number[], faceSizes: Uint32Array | number[], faceVertices: Uint32Array | number[]): Mesh;
  readonly vertexCount: number;
  readonly faceCount: number;
  readonly edgeCount: number;
  /** Vertex positions, 3V (copy). */
  positions(): Float64Array;
  /** Face sizes n_f, F. */
  faceSizes(): Uint32Array;
  /** Faces' vertex ids, concatenated. */
  faceVertices(): Uint32Array;
  /** Edges as (low, high) vertex pairs, 2E. */
  edges(): Uint32Array;
  /** a_v = Σ_{f∋v} a_f / n_f, V. */
  vertexAreas(): Float64Array;
  /** a_f = |a_f| (Eq. 6), F. */
  faceAreas(): Float64Array;
  /** Normalized sums of incident vector areas, 3V. Where they cancel or vanish, the normal of the largest face (or of the neighbours' least-squares plane); NaN at vertices in no face. */
  vertexNormals(): Float64Array;
  /** L = Σ_f D_fᵗ M_f D_f (Eq. 14), V×V, positive semi-definite. λ defaults to 1. */
  laplacian(lambda?: number): Csr;
  /** 3F×V; rows 3f..3f+2 are G_f (Eq. 7). */
  gradient(): Csr;
  /** H_v = n_v·(L X)_v / (2 a_v), V. NaN at vertices in no face and at vertices all of whose faces have zero area. */
  meanCurvature(lambda?: number): Float64Array;
  /** Face mean (trace/2) and Gaussian (determinant) curvature of S_f (Eq. 23), F each. NaN on zero-area faces. */
  faceCurvatures(): { mean: Float64Array; gaussian: Float64Array };
  /** Vertex curvatures of the adjoint shape operator (Eq. 26): V each; directions 3V. NaN where meanCurvature is. */
  principalCurvatures(): { mean: Float64Array; gaussian: Float64Array; k1: Float64Array; k2: Float64Array; d1: Float64Array; d2: Float64Array };
  /** Covariant derivative (Eq. 17) of a tangent vector field u (3V): per face the world 3×3 tensor T_f(G_f^∇u)T_fᵗ, row-major, row = derivative direction (9F). NaN on zero-area faces. */
  covariantDerivative(u: Float64Array | number[]): Float64Array;
  /** Smoothest n-direction field (Knöppel et al. 2013, vector Laplacian of Eq. 20): one unit tangent representative per vertex (3V). Constrained vertices take the given direction (projected to the tangent plane) exactly, unless alignmentWeight asks for soft alignment. The mesh keeps the solver of the last degree and λ: calling again with new constraints reuses its multigrid hierarchy, and a constrained solve warm-starts from the previous field of any call. Each face-connected component is solved by itself: through its constraints, or as its own smoothest field when it has none. NaN at vertices in no face; a constraint there throws. Unknown option names throw. */
  smoothestDirectionField(options?: DirectionFieldOptions): Float64Array;
  /** Faces around which an n-direction field (one representative per vertex, 3V) turns; indices are multiples of 1/n and add up to the Euler characteristic. */
  directionFieldSingularities(directions: Float64Array | number[], degree: number): { faces: Uint32Array; indices: Float64Array };
  /** Heat-method geodesic distance from the sources (V), 0 at the sources; per face-connected component: Infinity on components without a source, NaN at vertices in no face (a source there throws). */
  geodesicDistance(sources: Uint32Array | number[], options?: GeodesicOptions): Float64Array;
  /** Harmonic interpolation of values given at some vertices (V). NaN on components without a given value and at vertices in no face (unless given). */
  interpolateScalars(vertices: Uint32Array | number[], values: Float64Array | number[], lambda?: number): Float64Array;
  /** Vector Poisson interpolation of tangent vectors (3 per given vertex) to all vertices (3V). NaN on components without a given vector and at vertices in no face. */
  interpolateVectors(vertices: Uint32Array | number[], vectors: Float64Array | number[], lambda?: number): Float64Array;
  /** Statistics and problems of the mesh. */
  diagnostics(): Diagnostics;
  /** Deformation gradients G_f Y_f (§6.1) from this mesh (rest) to a pose (3V): 9F, row-major, row r = ∂Y/∂x_r. `complete: true` adds the normal map n_f n_f(Y)ᵗ (then the identity pose gives I). */
  deformationGradients(pose: Float64Array | number[], options?: { complete?: boolean }): Float64Array;
  /** Poisson editing (Eq. 21) towards per-face targets J_f (9F, row-major): new positions (3V). A face-connected component without fixed vertices keeps its centroid; vertices in no face stay where they are. */
  poissonEditing(
    jacobians: Float64Array | number[],
    options?: { fixedVertices?: Uint32Array | number[]; fixedPositions?: Float64Array | number[]; lambda?: number; stabilization?: "rest" | "flatten" },
  ): Float64Array;
  /** Suggestive contours (zeros of the radial curvature from Eq. 26 with positive derivative above `threshold`, default 0) and silhouettes seen from `camera`, traced per polygon: segment end points, 6 per segment. */
  contours(camera: Float64Array | number[], threshold?: number): { suggestive: Float32Array; silhouette: Float32Array };
  /** Tutte embedding of a disk-like mesh onto the unit disk: 2V. Throws for other topologies (naming components, boundary loops and genus; parameterize each of `components()` by itself). Vertices in no face get NaN, here and in every parameterization. */
  tutteEmbedding(): Float64Array;
  /** ARAP parameterization (Eq. 22, Liu et al. 2008) from the Tutte embedding, on the mesh rescaled to unit area. */
  arapParameterization(options?: { lambda?: number; gradientTolerance?: number; maxIterations?: number }): {
    uv: Float64Array;
    iterations: number;
    energies: Float64Array;
    gradientNorm: number;
    linearIterations: number;
    /** Faces whose rest polygon is degenerate, left out of the distortion energy. */
    skippedFaces: number;
  };
  /** Spectral conformal parameterization (Mullen et al. 2008) with the polygon Laplacian; `uv` is scaled to the mesh's area. */
  spectralConformal(options?: {
    lambda?: number;
    area?: "deformation-gradient" | "polygon-areas";
    tolerance?: number;
    maxIterations?: number;
  }): { uv: Float64Array; eigenvalue: number; iterations: number; linearIterations: number };
  /** Projected Newton on Eq. 22 with an isotropic energy (analytic eigensystems) and the flip-avoiding line search, from the Tutte embedding or `initial`. */
  minimizeDistortion(options?: {
    energy?: "symmetric-dirichlet" | "arap" | "conformal";
    lambda?: number;
    gradientTolerance?: number;
    maxIterations?: number;
    initial?: Float64Array | number[];
  }): { uv: Float64Array; iterations: number; energies: Float64Array; gradientNorm: number; linearIterations: number; skippedFaces: number };
  /** This mesh with a hole of `faces` faces around face `seed` (breadth first); `vertices[i]` and `faces[f]` are the indices here of the new mesh's vertex i and face f. */
  cutHole(seed: number, faces: number): { mesh: Mesh; vertices: Uint32Array; faces: Uint32Array };
  /** A repaired copy, as a mesh editor would make it: `mergeVertices` (a distance, default 0: exact duplicates; `false` keeps them), `removeDegenerate`, `removeIsolated` and `orient` (consistent across manifold edges, closed components outward), each default true. `vertexMap[v]` is input vertex v's new index (0xFFFFFFFF if removed), `faceMap[f]` new face f's input face. */
  cleaned(options?: { mergeVertices?: number | boolean; removeDegenerate?: boolean; removeIsolated?: boolean; orient?: boolean }): {
    mesh: Mesh;
    vertexMap: Uint32Array;
    faceMap: Uint32Array;
    mergedVertices: number;
    removedFaces: number;
    removedVertices: number;
    flippedFaces: number;
  };
  /** The face-connected components as meshes of their own; `vertices[i]` and `faces[f]` are the indices here of a component's vertex i and face f. Vertices in no face are in none. */
  components(): { mesh: Mesh; vertices: Uint32Array; faces: Uint32Array }[];
  /** Per-face distortion of a parameterization (2V): quasi-conformal σ₁/σ₂ and area σ₁σ₂, F each; NaN on faces whose rest polygon is degenerate. */
  parameterizationDistortion(uv: Float64Array | number[]): { conformal: Float64Array; area: Float64Array };
  /** Triangles for display only (ear clipping of each polygon in its plane; no operator uses them). */
  displayTriangles(): { indices: Uint32Array; triangleFaces: Uint32Array };
  /** The mesh as OBJ text. */
  toObj(): string;
  /** Releases the WebAssembly memory of this mesh. Using the mesh afterwards, or freeing it twice, throws an Error. */
  free(): void;
}
