// The fuzz corpus of tests/fuzz.rs through the wasm build in Node, plus
// option objects of every wrong type: every call must return a value or throw
// an Error with a message (never a trap, which index.js reports as an
// "internal error"), no call may take longer than CALL_LIMIT_MS, and after
// each error the module and a control mesh keep working.
//
// Usage: node tests/fuzz/run.mjs [corpus.jsonl] (default target/fuzz/corpus.jsonl,
// written by `cargo test --test fuzz`).
import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { dirname, join } from "node:path";
import { init, Mesh, solveSymmetric, prepareSolver, __panicForTesting } from "../../index.js";

const CALL_LIMIT_MS = 20000;
const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const corpusPath = process.argv[2] ?? join(root, "target", "fuzz", "corpus.jsonl");

const revive = (_, value) => (value !== null && typeof value === "object" && "$f" in value ? Number(value.$f) : value);
const cases = readFileSync(corpusPath, "utf8")
  .split("\n")
  .filter((line) => line.length > 0)
  .map((line) => JSON.parse(line, revive));

await init();
let failures = [];
let calls = 0;
let errors = 0;

/** Runs one call; records a failure for traps, non-Errors, empty messages, slow calls and errors from a call that must succeed. */
function attempt(label, what, f, mustSucceed = false) {
  calls++;
  const start = performance.now();
  let value;
  try {
    value = f();
  } catch (error) {
    if (!(error instanceof Error) || !error.message) failures.push(`${label}: ${what} threw ${String(error)}`);
    else if (/internal error/.test(error.message)) failures.push(`${label}: ${what}: ${error.message}`);
    else if (mustSucceed) failures.push(`${label}: ${what} is defined on every mesh but threw: ${error.message}`);
    else errors++;
    value = undefined;
  }
  const elapsed = performance.now() - start;
  if (elapsed > CALL_LIMIT_MS) failures.push(`${label}: ${what} took ${(elapsed / 1000).toFixed(1)} s`);
  return value;
}

// The harness must see a trap: a deliberate panic is a failure.
attempt("self-test", "__panicForTesting", () => __panicForTesting("fuzz harness self-test"));
if (failures.length !== 1 || !/deliberate test panic/.test(failures[0])) throw new Error(`the harness missed a trap: ${failures}`);
failures = [];
calls = 0;

const control = Mesh.fromObj(readFileSync(join(root, "meshes", "spot_control_mesh.obj"), "utf8"));
const controlCurvature = Array.from(control.meanCurvature());
function checkControl(label) {
  const now = Array.from(control.meanCurvature());
  if (now.length !== controlCurvature.length || now.some((v, i) => v !== controlCurvature[i])) failures.push(`after ${label}: the control mesh changed`);
}

for (const [k, c] of cases.entries()) {
  const label = `case ${k} (${c.label})`;
  if (c.kind === "csr") {
    attempt(label, "solveSymmetric", () => solveSymmetric(c.matrix, c.rhs, c.options ?? undefined));
    const solver = attempt(label, "prepareSolver", () => prepareSolver(c.matrix));
    if (solver) {
      attempt(label, "PreparedSolver.solve", () => solver.solve(c.rhs));
      solver.free();
    }
  } else {
    const mesh = attempt(label, "building the mesh", () => (c.kind === "obj" ? Mesh.fromObj(c.text) : Mesh.fromArrays(c.positions, c.sizes, c.vertices)));
    if (mesh) {
      for (const { method, args, mustSucceed } of c.ops) attempt(label, method, () => mesh[method](...args), mustSucceed);
      mesh.free();
    }
  }
  if (k % 25 === 0) checkControl(label);
}

// Option objects of the wrong type, with unknown keys and extreme values, on every method that takes one.
const optionMethods = {
  smoothestDirectionField: (o) => control.smoothestDirectionField(o),
  geodesicDistance: (o) => control.geodesicDistance([0], o),
  deformationGradients: (o) => control.deformationGradients(control.positions(), o),
  poissonEditing: (o) => control.poissonEditing(new Float64Array(9 * control.faceCount), o),
  arapParameterization: (o) => control.arapParameterization(o),
  spectralConformal: (o) => control.spectralConformal(o),
  minimizeDistortion: (o) => control.minimizeDistortion(o),
  solveSymmetric: (o) => solveSymmetric(control.laplacian(), new Float64Array(control.vertexCount), o),
  prepareSolver: (o) => prepareSolver(control.laplacian(), o),
};
const wrongValues = ["text", 42, true, [], [1, 2], () => 1, Symbol("s"), 1e308, -1e308, NaN, -0, Infinity, { toString: 3 }];
const keys = ["degree", "lambda", "tolerance", "constraints", "alignmentWeight", "timeFactor", "maxIterations", "preconditioner", "blockSize", "energy", "initial", "fixedVertices", "stabilization", "complete", "area", "unknownKey", "__proto__"];
const show = (value) => (typeof value === "symbol" ? "a symbol" : typeof value === "function" ? "a function" : Array.isArray(value) ? `[${value}]` : typeof value === "object" ? "an object" : String(value));
let optionCases = 0;
for (const [name, run] of Object.entries(optionMethods)) {
  for (const value of wrongValues) {
    optionCases++;
    attempt(`${name} options`, show(value), () => run(value));
    for (const key of keys) {
      optionCases++;
      attempt(`${name} options`, `{ ${key}: ${show(value)} }`, () => run({ [key]: value }));
    }
  }
}
checkControl("the option cases");

console.log(`fuzz (wasm): ${cases.length} corpus cases and ${optionCases} option cases, ${calls} calls, ${errors} clean errors, ${failures.length} failures`);
if (failures.length > 0) {
  console.log(failures.slice(0, 50).join("\n"));
  process.exit(1);
}
console.log(`${calls - failures.length} passed, ${failures.length} failed`);
