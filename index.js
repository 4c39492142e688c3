// polyddg: discrete differential operators on polygonal meshes, in WebAssembly.
// `await init()` once, then use `Mesh`, `solveSymmetric` and `prepareSolver`. Works unchanged in
// Node >= 20 (ESM) and in browsers.
import initWasm, {
  Mesh,
  PreparedSolver,
  prepareSolver as prepareSolverWasm,
  solveSymmetric as solveSymmetricWasm,
  takePanicMessage,
  wasmMemoryBytes as wasmMemoryBytesWasm,
  __panicForTesting as panicForTestingWasm,
  paperExperiment as paperExperimentWasm,
} from "./pkg/polyddg.js";

let ready = null;
let loaded = false;
let initInput;

function requireInit(name) {
  if (!loaded) throw new Error(`polyddg: call \`await init()\` before ${name}`);
}

// ---- Errors: every failure reaches the caller as an Error that says what happened.

/** Objects that saw an internal error (a trap), with the message they now throw. */
const unusable = new WeakMap();
/** Objects whose memory was released by `free()`. */
const freed = new WeakSet();

/**
 * A WebAssembly trap (an internal panic, which no input should reach) becomes an Error naming what
 * and where; the object it happened on is marked unusable, since its Rust state may be half-updated.
 */
function translate(error, target, what) {
  if (!(error instanceof WebAssembly.RuntimeError)) return error;
  let detail = null;
  try {
    detail = takePanicMessage() ?? null;
  } catch {
    // The module could not even report: keep the trap's own message.
  }
  const message = `polyddg: internal error in ${what}: ${detail ?? error.message}. Please report it with the input that caused it.`;
  if (target) unusable.set(target, `${message} This object can no longer be used; create it again.`);
  return new Error(message, { cause: error });
}

function checkUsable(target, className) {
  if (freed.has(target)) throw new Error(`polyddg: this ${className} was freed with free(); create a new one`);
  const reason = unusable.get(target);
  if (reason) throw new Error(reason);
}

const guarded = Symbol.for("polyddg.guarded");

/** Wraps every method and getter of a class exported by the bindings (once, should this module load twice). */
function guardClass(Class, className) {
  const proto = Class.prototype;
  if (proto[guarded]) return false;
  Object.defineProperty(proto, guarded, { value: true });
  for (const key of Object.getOwnPropertyNames(proto)) {
    if (key === "constructor" || key === "__destroy_into_raw") continue;
    const descriptor = Object.getOwnPropertyDescriptor(proto, key);
    if (key === "free") {
      const original = descriptor.value;
      proto.free = function () {
        if (freed.has(this)) throw new Error(`polyddg: this ${className} was already freed`);
        freed.add(this);
        return original.call(this);
      };
    } else if (typeof descriptor.value === "function") {
      const original = descriptor.value;
      proto[key] = function (...args) {
        checkUsable(this, className);
        try {
          return original.apply(this, args);
        } catch (error) {
          throw translate(error, this, `${className}.${key}`);
        }
      };
    } else if (descriptor.get) {
      const getter = descriptor.get;
      Object.defineProperty(proto, key, {
        ...descriptor,
        get() {
          checkUsable(this, className);
          try {
            return getter.call(this);
          } catch (error) {
            throw translate(error, this, `${className}.${key}`);
          }
        },
      });
    }
  }
  return true;
}

/** A function of the bindings that throws Errors, never traps, and says when it is called before init(). */
function guardFunction(name, original) {
  return function (...args) {
    requireInit(name);
    try {
      return original.apply(this, args);
    } catch (error) {
      throw translate(error, null, name);
    }
  };
}

// ---- Arguments the bindings would convert silently (a plain -1 becomes 4294967295, 1.5 becomes 1).

function indexArray(name, value) {
  if (value instanceof Uint32Array) return value;
  if (value === null || typeof value !== "object" || typeof value.length !== "number") {
    throw new Error(`polyddg: ${name} must be a Uint32Array or an array of vertex indices`);
  }
  const out = new Uint32Array(value.length);
  for (let i = 0; i < value.length; i++) {
    const v = value[i];
    if (!Number.isInteger(v) || v < 0 || v > 0xffffffff) {
      throw new Error(`polyddg: ${name}[${i}] = ${v} is not a valid index (a non-negative integer below 2^32)`);
    }
    out[i] = v;
  }
  return out;
}

function indexScalar(name, value) {
  if (!Number.isInteger(value) || value < 0 || value > 0xffffffff) {
    throw new Error(`polyddg: ${name} must be a non-negative integer, got ${value}`);
  }
  return value;
}

const firstCopy = guardClass(Mesh, "Mesh");
guardClass(PreparedSolver, "PreparedSolver");

/** Index-array (or index) parameters of Mesh methods, by position. */
const indexParameters = {
  geodesicDistance: [["sources", indexArray]],
  interpolateScalars: [["vertices", indexArray]],
  interpolateVectors: [["vertices", indexArray]],
  cutHole: [
    ["seed", indexScalar],
    ["faces", indexScalar],
  ],
  directionFieldSingularities: [null, ["degree", indexScalar]],
};
for (const [method, parameters] of firstCopy ? Object.entries(indexParameters) : []) {
  const original = Mesh.prototype[method];
  Mesh.prototype[method] = function (...args) {
    parameters.forEach((parameter, i) => {
      if (parameter) args[i] = parameter[1](`${method}: ${parameter[0]}`, args[i]);
    });
    return original.apply(this, args);
  };
}

if (firstCopy) {
  const fromObj = Mesh.fromObj;
  const fromArrays = Mesh.fromArrays;
  Mesh.fromObj = guardFunction("Mesh.fromObj", function (text) {
    if (typeof text !== "string") throw new Error(`polyddg: Mesh.fromObj expects the OBJ text as a string, got ${typeof text}`);
    return fromObj.call(Mesh, text);
  });
  Mesh.fromArrays = guardFunction("Mesh.fromArrays", function (positions, faceSizes, faceVertices) {
    const sizes = indexArray("fromArrays: faceSizes", faceSizes);
    return fromArrays.call(Mesh, positions, sizes, indexArray("fromArrays: faceVertices", faceVertices));
  });
}

// ---- Loading.

function isNode() {
  return typeof process === "object" && process !== null && typeof process.versions?.node === "string";
}

/** In Node, a file URL or a path is read from disk (Node's fetch cannot read files). */
async function nodeBytes(input) {
  const fs = "node:fs/promises";
  const { readFile } = await import(/* @vite-ignore */ /* webpackIgnore: true */ fs);
  if (input === undefined) return readFile(new URL("./pkg/polyddg_bg.wasm", import.meta.url));
  const url = input instanceof URL ? input : /^[a-z][a-z0-9+.-]*:/i.test(input) && !/^[a-z]:[\\/]/i.test(input) ? new URL(input) : null;
  if (url === null) return readFile(input);
  if (url.protocol === "file:") return readFile(url);
  return input;
}

async function load(input) {
  if (isNode() && (input === undefined || typeof input === "string" || input instanceof URL)) {
    input = await nodeBytes(input);
  }
  await initWasm(input === undefined ? undefined : { module_or_path: input });
  loaded = true;
}

function sameInput(a, b) {
  if (a === b) return true;
  const text = (x) => (typeof x === "string" || x instanceof URL ? String(x) : null);
  return text(a) !== null && text(a) === text(b);
}

/**
 * Loads the WebAssembly module. Idempotent: later calls return the same promise. A later call
 * with a different input rejects: the module loads once per page, worker or process.
 * @param {string | URL | Response | BufferSource | WebAssembly.Module} [input]
 *   where to find `polyddg_bg.wasm` (defaults to the file beside this module; in Node a path or a
 *   file URL is read from disk).
 */
export function init(input) {
  if (ready !== null) {
    if (input !== undefined && !sameInput(input, initInput)) {
      const first = initInput === undefined ? "the default location" : String(initInput);
      return Promise.reject(new Error(`polyddg: init() was already called with ${first}; the module loads once, so a different input is not used`));
    }
    return ready;
  }
  initInput = input;
  ready = load(input).catch((error) => {
    ready = null;
    initInput = undefined;
    throw error;
  });
  return ready;
}

/**
 * Solves a symmetric positive (semi-)definite system with our preconditioned
 * conjugate gradient (multigrid by default). Throws an Error when it does not
 * converge.
 */
export const solveSymmetric = guardFunction("solveSymmetric", solveSymmetricWasm);

/**
 * Builds the preconditioner of a symmetric positive (semi-)definite matrix
 * once, for many solves (warm starts, changing fixed values).
 */
export const prepareSolver = guardFunction("prepareSolver", prepareSolverWasm);

/**
 * Runs one of the paper's §7.1 experiments (the acceptance tests' refinements) and returns its
 * measured errors and rates beside what the paper reports.
 */
export const paperExperiment = guardFunction("paperExperiment", paperExperimentWasm);

/** Bytes of WebAssembly linear memory (grows, never shrinks; freed memory is reused). */
export const wasmMemoryBytes = guardFunction("wasmMemoryBytes", wasmMemoryBytesWasm);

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
  if (!(mesh instanceof Mesh)) {
    throw new Error("polyddg: bufferGeometryArrays expects a Mesh created by this copy of polyddg (is the package loaded twice?)");
  }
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
 * Triangles whose corners merge into fewer than three vertices are dropped;
 * their number is the returned mesh's `droppedTriangles`. An index that is not
 * an integer in range throws.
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
  // Triangles whose corners merged into fewer than three vertices are dropped (and counted).
  const faces = [];
  let droppedTriangles = 0;
  for (let t = 0; t < corners.length; t += 3) {
    const triangle = [0, 1, 2].map((k) => {
      const v = corners[t + k];
      if (!Number.isInteger(v) || v < 0 || v >= count) {
        throw new Error(`polyddg: index[${t + k}] = ${v} is not a vertex (position has ${count})`);
      }
      return remap[v];
    });
    if (triangle[0] === triangle[1] || triangle[1] === triangle[2] || triangle[0] === triangle[2]) droppedTriangles++;
    else faces.push(...triangle);
  }
  const mesh = Mesh.fromArrays(points, new Uint32Array(faces.length / 3).fill(3), Uint32Array.from(faces));
  Object.defineProperty(mesh, "droppedTriangles", { value: droppedTriangles, enumerable: true });
  return mesh;
}

/** Panics inside the module on purpose: for tests of the error translation only. */
export const __panicForTesting = guardFunction("__panicForTesting", panicForTestingWasm);

export { Mesh, PreparedSolver };
