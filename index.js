// polyddg: discrete differential operators on polygonal meshes, in WebAssembly.
// `await init()` once, then use `Mesh`, `solveSymmetric` and `prepareSolver`. Works unchanged in
// Node >= 20 (ESM) and in browsers.
import initWasm, { Mesh, PreparedSolver, prepareSolver, solveSymmetric as solveSymmetricWasm, wasmMemoryBytes } from "./pkg/polyddg.js";

let ready = null;

function isNode() {
  return typeof process === "object" && process !== null && typeof process.versions?.node === "string";
}

async function load(input) {
  if (input === undefined && isNode()) {
    const fs = "node:fs/promises";
    const { readFile } = await import(/* @vite-ignore */ fs);
    input = await readFile(new URL("./pkg/polyddg_bg.wasm", import.meta.url));
  }
  await initWasm(input === undefined ? undefined : { module_or_path: input });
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
  return solveSymmetricWasm(matrix, rhs, options);
}

export { Mesh, PreparedSolver, prepareSolver, wasmMemoryBytes };
