// Compares two builds of the package on the same workloads in one Node
// process, so that both see the same machine at the same moments:
//
//   node benches/compare.mjs BASELINE CANDIDATE [field] [strokes] [geodesic]
//
// BASELINE and CANDIDATE are package roots: directories holding index.js and
// a built pkg/ (a checkout after `npm run build`; for a baseline commit, a
// `git worktree` built with its own CARGO_TARGET_DIR). Each module keeps its
// own WebAssembly instance and memory. The builds alternate, swapping which
// goes first: call by call for the workloads on fresh meshes, step by step
// for those on a warm solver. The table gives each build's median and the
// ratio candidate / baseline of the medians: below 1 is faster.
//
// Why: on these shared machines one build timed in two processes can differ
// by a third, and timing each build's whole stroke sequence in turn let a
// copy of a build differ from itself by up to 80%. Interleaved like this, a
// build and a copy of it agreed within 5% on every row on the shared real
// meshes (most within 2%). Not always on the 112k-vertex scan-like mesh:
// there one instance of the two sometimes ran the field 30% slower for a
// whole process, whichever root it was (placement in memory, not code).
// Compare a build with a copy of itself to see the floor, and run rows on
// large meshes in two or three processes with the roots swapped.
//
// Workloads (all by default): `field`, the unconstrained smoothest 4-field on
// a fresh mesh; `strokes`, the benchmarks' stroke re-solves and undos
// (benches/support.mjs) on a warm field solver; `geodesic`, the first query
// on a fresh mesh and later queries on a warm one. Meshes: the shared real
// meshes and the generated scan-like one (POLYDDG_COMPARE_MESHES=spot,wingnut
// picks those whose file name starts so, and `cube` the 100k cube sphere,
// which runs only when named; POLYDDG_COMPARE_RUNS sets the repetitions,
// default 7).
import { readFileSync } from "node:fs";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { cubeSphere, scanLikeObj, toObj } from "../tests/support/generated.mjs";
import { fmt, middle, spreadSources, strokeSteps, timeStrokeStep } from "./support.mjs";

const [baselineRoot, candidateRoot, ...chosen] = process.argv.slice(2);
if (!baselineRoot || !candidateRoot) {
  console.error("usage: node benches/compare.mjs BASELINE CANDIDATE [field] [strokes] [geodesic]");
  process.exit(2);
}
const known = ["field", "strokes", "geodesic"];
const unknown = chosen.filter((w) => !known.includes(w));
if (unknown.length > 0) {
  console.error(`unknown workload ${unknown.join(", ")}; choose from ${known.join(", ")}`);
  process.exit(2);
}
const workloads = chosen.length > 0 ? chosen : known;
const runs = Number(process.env.POLYDDG_COMPARE_RUNS ?? 7);
if (!(Number.isInteger(runs) && runs >= 1)) {
  console.error(`POLYDDG_COMPARE_RUNS must be a positive integer, got ${process.env.POLYDDG_COMPARE_RUNS}`);
  process.exit(2);
}

/** The package at `root`, initialized; exits naming the root when it cannot be loaded. */
async function load(root) {
  try {
    const lib = await import(pathToFileURL(resolve(root, "index.js")).href);
    await lib.init();
    return lib;
  } catch (error) {
    console.error(`cannot load the package at ${resolve(root)} (index.js and a built pkg/ are needed): ${error.message}`);
    process.exit(2);
  }
}
const builds = [await load(baselineRoot), await load(candidateRoot)];

const meshDir = new URL("../meshes/", import.meta.url);
const real = ["spot_quadrangulated.obj", "blub_quadrangulated.obj", "quadknot.obj", "wingnut.obj", "mountain.obj"];
const wantedMeshes = process.env.POLYDDG_COMPARE_MESHES?.split(",");
const meshes = [
  ...real.map((file) => ({ name: file, text: () => readFileSync(new URL(file, meshDir), "utf8") })),
  { name: "scan-like (generated)", text: () => scanLikeObj(builds[0].Mesh, readFileSync(new URL("blub_quadrangulated.obj", meshDir), "utf8")) },
  // Only when asked for by name: a symmetric mesh (clustered spectra) at the benchmarks' 100k size.
  { name: "cube-sphere 100k (generated)", text: () => toObj(cubeSphere(129)), onRequest: true },
].filter(({ name, onRequest }) => (wantedMeshes ? wantedMeshes.some((w) => name.startsWith(w)) : !onRequest));


/** Seconds of `call(mesh)` on a fresh mesh of `text` from `build`. */
function onFreshMesh(build, text, call) {
  const mesh = build.Mesh.fromObj(text);
  try {
    const t = performance.now();
    call(mesh);
    return (performance.now() - t) / 1e3;
  } finally {
    mesh.free();
  }
}

/** One table row: the medians of the baseline's and the candidate's seconds, and their ratio. */
function printRow(label, [baseline, candidate]) {
  const [b, c] = [middle(baseline), middle(candidate)];
  console.log(`| ${label} | ${fmt(b)} | ${fmt(c)} | ${(c / b).toFixed(3)} |`);
}

/**
 * `time(subject, step)` for every step on both builds' subjects (their
 * packages, or their warm meshes), the builds alternating which goes first
 * at every step, `runs` rounds after an unmeasured one (compiling and
 * warming both): the machine's slow swings then reach both alike. Returns,
 * per build, `{ step, seconds }` of each measured step.
 */
function alternatingSteps(subjects, steps, time) {
  const times = [[], []];
  for (let r = 0; r <= runs; r++) {
    steps.forEach((step, s) => {
      for (const k of (r + s) % 2 === 0 ? [0, 1] : [1, 0]) {
        const seconds = time(subjects[k], step);
        if (r > 0) times[k].push({ step, seconds });
      }
    });
  }
  return times;
}

/** The seconds of [`alternatingSteps`]' results, per build, of the steps `keep` accepts. */
const secondsOf = (times, keep = () => true) => times.map((build) => build.filter(({ step }) => keep(step)).map(({ seconds }) => seconds));

/** One mesh of `text` per build, each prepared by `warm(mesh)`. */
function warmMeshes(text, warm) {
  return builds.map((build) => {
    const mesh = build.Mesh.fromObj(text);
    warm(mesh);
    return mesh;
  });
}

console.log(`Baseline ${resolve(baselineRoot)}, candidate ${resolve(candidateRoot)}; medians of ${runs} interleaved repetitions.`);
console.log();
console.log("| workload | baseline | candidate | candidate / baseline |");
console.log("|---|---|---|---|");
for (const { name, text: read } of meshes) {
  const text = read();
  /** Each build's seconds of `call(mesh)`, each time on a fresh mesh. */
  const onFreshMeshes = (call) => secondsOf(alternatingSteps(builds, [call], (build) => onFreshMesh(build, text, call)));
  if (workloads.includes("field")) {
    printRow(`unconstrained 4-field, ${name}`, onFreshMeshes((m) => m.smoothestDirectionField({ degree: 4 })));
  }
  if (workloads.includes("strokes")) {
    // One warm field solver per build, alternating at every step of the protocol.
    const warm = warmMeshes(text, (m) => m.smoothestDirectionField({ degree: 4 }));
    const times = alternatingSteps(warm, strokeSteps(warm[0]), timeStrokeStep);
    printRow(`stroke re-solve, ${name}`, secondsOf(times, (step) => step.kind === "stroke"));
    printRow(`stroke undo, ${name}`, secondsOf(times, (step) => step.kind === "undo"));
    warm.forEach((mesh) => mesh.free());
  }
  if (workloads.includes("geodesic")) {
    printRow(`geodesic, first query, ${name}`, onFreshMeshes((m) => m.geodesicDistance([0])));
    // Five later queries on one warm solver per build, alternating at every query.
    const warm = warmMeshes(text, (m) => m.geodesicDistance([0]));
    const sources = [1, 2, 3, 4, 5].map((q) => (q * 7919) % warm[0].vertexCount);
    const times = alternatingSteps(warm, sources, (mesh, source) => {
      const t = performance.now();
      mesh.geodesicDistance([source]);
      return (performance.now() - t) / 1e3;
    });
    printRow(`geodesic, later query, ${name}`, secondsOf(times));
    // And later queries from 64 spread sources.
    const V = warm[0].vertexCount;
    const spreads = [1, 2, 3, 4, 5].map((q) => spreadSources(64, q, V));
    const manyTimes = alternatingSteps(warm, spreads, (mesh, spread) => {
      const t = performance.now();
      mesh.geodesicDistance(spread);
      return (performance.now() - t) / 1e3;
    });
    printRow(`geodesic, later query, 64 sources, ${name}`, secondsOf(manyTimes));
    warm.forEach((mesh) => mesh.free());
  }
}
