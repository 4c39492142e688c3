// polyddg: discrete differential operators on polygonal meshes, in WebAssembly.
// `await init()` once, then use `Mesh`, `solveSymmetric` and `prepareSolver`. Works unchanged in
// Node >= 20 (ESM) and in browsers.
import initWasm, {
  Mesh,
  PreparedSolver,
  prepareSolver as prepareSolverWasm,
  solveSymmetric as solveSymmetricWasm,
  wasmMemoryBytes as wasmMemoryBytesWasm,
} from "./pkg/polyddg.js";

let ready = null;
let loaded = false;

function requireInit(name) {
  if (!loaded) throw new Error(`polyddg: call \`await init()\` before ${name}`);
}

// Calls made before init() would fail deep in the bindings; make them say why.
for (const name of ["fromObj", "fromArrays"]) {
  const original = Mesh[name];
  Mesh[name] = function (...args) {
    requireInit(`Mesh.${name}`);
    return original.apply(this, args);
  };
}

function isNode() {
  return typeof process === "object" && process !== null && typeof process.versions?.node === "string";
}

async function load(input) {
  if (input === undefined && isNode()) {
    const fs = "node:fs/promises";
    const { readFile } = await import(/* @vite-ignore */ /* webpackIgnore: true */ fs);
    input = await readFile(new URL("./pkg/polyddg_bg.wasm", import.meta.url));
  }
  await initWasm(input === undefined ? undefined : { module_or_path: input });
  loaded = true;
}

/**
 * Loads the WebAssembly module. Idempotent: later calls return the same promise.
 * @param {string | URL | Response | BufferSource | WebAssembly.Module} [input]
 *   where to find `polyddg_bg.wasm` (defaults to the file beside this module).
 */
export function init(input) {
  if (ready === null) {
    ready = load(input).catch((error) => {
      ready = null;
      throw error;
    });
  }
  return ready;
}

/**
 * Solves a symmetric positive (semi-)definite system with our preconditioned
 * conjugate gradient (multigrid by default). Throws an Error when it does not
 * converge.
 */
export function solveSymmetric(matrix, rhs, options) {
  requireInit("solveSymmetric");
  return solveSymmetricWasm(matrix, rhs, options);
}

/**
 * Builds the preconditioner of a symmetric positive (semi-)definite matrix
 * once, for many solves (warm starts, changing fixed values).
 */
export function prepareSolver(matrix, options) {
  requireInit("prepareSolver");
  return prepareSolverWasm(matrix, options);
}

/** Bytes of WebAssembly linear memory (grows, never shrinks; freed memory is reused). */
export function wasmMemoryBytes() {
  requireInit("wasmMemoryBytes");
  return wasmMemoryBytesWasm();
}

/**
 * Arrays for a three.js `BufferGeometry` (three.js is not a dependency):
 * `position` and `normal` (Float32Array, 3 per vertex), `index` (Uint32Array,
 * the display triangles of every polygon, see `mesh.displayTriangles()`),
 * `triangleFaces` (the polygon of each triangle), and the polygon edges for a
 * wireframe, as vertex pairs (`edges`) and as positions (`edgePositions`, 6
 * per edge, for a `LineSegments`). With `{ flat: true }` the triangles do not
 * share vertices (for flat shading and per-face colours): `position` and
 * `normal` (the face normal) have 9 entries per triangle, `index` is null, and
 * `vertexOf` / `faceOf` give the mesh vertex and face of each emitted vertex.
 * Everything is a fresh copy.
 */
export function bufferGeometryArrays(mesh, { flat = false } = {}) {
  const positions = mesh.positions();
  const normals = mesh.vertexNormals();
  const { indices, triangleFaces } = mesh.displayTriangles();
  const edges = mesh.edges();
  const edgePositions = new Float32Array(3 * edges.length);
  for (let k = 0; k < edges.length; k++) edgePositions.set(positions.subarray(3 * edges[k], 3 * edges[k] + 3), 3 * k);
  if (!flat) {
    return { position: Float32Array.from(positions), normal: Float32Array.from(normals), index: indices, triangleFaces, edges, edgePositions };
  }
  const count = indices.length;
  const position = new Float32Array(3 * count);
  const normal = new Float32Array(3 * count);
  const vertexOf = new Uint32Array(count);
  const faceOf = new Uint32Array(count);
  for (let t = 0; t < triangleFaces.length; t++) {
    const [a, b, c] = [indices[3 * t], indices[3 * t + 1], indices[3 * t + 2]];
    const e1 = [0, 1, 2].map((i) => positions[3 * b + i] - positions[3 * a + i]);
    const e2 = [0, 1, 2].map((i) => positions[3 * c + i] - positions[3 * a + i]);
    let n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    const len = Math.hypot(...n) || 1;
    n = n.map((x) => x / len);
    for (let k = 0; k < 3; k++) {
      const v = indices[3 * t + k];
      const out = 3 * t + k;
      position.set(positions.subarray(3 * v, 3 * v + 3), 3 * out);
      normal.set(n, 3 * out);
      vertexOf[out] = v;
      faceOf[out] = triangleFaces[t];
    }
  }
  return { position, normal, index: null, triangleFaces, vertexOf, faceOf, edges, edgePositions };
}

/**
 * A `Mesh` from three.js `BufferGeometry` arrays: `position` (3 per vertex) and
 * an optional triangle `index`. Vertices at exactly the same position are
 * merged (three.js duplicates them at UV or normal seams) unless
 * `{ mergeVertices: false }`. The faces are triangles, so this is for meshes
 * that only exist as triangles; polygon meshes should come from OBJ or arrays.
 */
export function meshFromBufferGeometryArrays(position, index = null, { mergeVertices = true } = {}) {
  requireInit("meshFromBufferGeometryArrays");
  const count = position.length / 3;
  if (!Number.isInteger(count)) throw new Error(`polyddg: position has length ${position.length}, not a multiple of 3`);
  const corners = index ?? Uint32Array.from({ length: count }, (_, i) => i);
  if (corners.length % 3 !== 0) throw new Error(`polyddg: index has length ${corners.length}, not a multiple of 3`);
  let remap = Uint32Array.from({ length: count }, (_, i) => i);
  let points = Float64Array.from(position);
  if (mergeVertices) {
    const ids = new Map();
    const merged = [];
    remap = new Uint32Array(count);
    for (let v = 0; v < count; v++) {
      const key = `${position[3 * v]},${position[3 * v + 1]},${position[3 * v + 2]}`;
      let id = ids.get(key);
      if (id === undefined) {
        id = merged.length / 3;
        ids.set(key, id);
        merged.push(position[3 * v], position[3 * v + 1], position[3 * v + 2]);
      }
      remap[v] = id;
    }
    points = Float64Array.from(merged);
  }
  const faces = Uint32Array.from(corners, (v) => {
    if (v >= count) throw new Error(`polyddg: index refers to vertex ${v}, but position has ${count}`);
    return remap[v];
  });
  return Mesh.fromArrays(points, new Uint32Array(faces.length / 3).fill(3), faces);
}

export { Mesh, PreparedSolver };
