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
// picks those whose file name starts so; POLYDDG_COMPARE_RUNS sets the
// repetitions, default 7).
import { readFileSync } from "node:fs";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { scanLikeObj } from "../tests/support/generated.mjs";
import { strokeSteps, timeStrokeStep } from "./support.mjs";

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
].filter(({ name }) => !wantedMeshes || wantedMeshes.some((w) => name.startsWith(w)));

/** The middle value of `xs` (the upper one of an even count). */
const middle = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const fmt = (s) => (s < 1 ? `${(s * 1e3).toFixed(1)} ms` : `${s.toFixed(2)} s`);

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

/**
 * Runs `sample(k)` for build k `runs` times per build, the two builds
 * alternating which goes first, after one unmeasured round (compiling and
 * warming both), and prints one table row per label. `sample` returns one
 * list of seconds per label.
 */
function rows(labels, sample) {
  builds.forEach((_, k) => sample(k));
  const times = labels.map(() => [[], []]);
  for (let r = 0; r < runs; r++) {
    for (const k of r % 2 === 0 ? [0, 1] : [1, 0]) sample(k).forEach((seconds, i) => times[i][k].push(...seconds));
  }
  labels.forEach((label, i) => printRow(label, times[i]));
}

/** One table row: the medians of the baseline's and the candidate's seconds, and their ratio. */
function printRow(label, [baseline, candidate]) {
  const [b, c] = [middle(baseline), middle(candidate)];
  console.log(`| ${label} | ${fmt(b)} | ${fmt(c)} | ${(c / b).toFixed(3)} |`);
}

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
  if (workloads.includes("field")) {
    rows([`unconstrained 4-field, ${name}`], (k) => [[onFreshMesh(builds[k], text, (m) => m.smoothestDirectionField({ degree: 4 }))]]);
  }
  if (workloads.includes("strokes")) {
    // One warm field solver per build, the builds alternating at every step
    // of the protocol: the machine's slow swings then reach both alike.
    const warm = warmMeshes(text, (m) => m.smoothestDirectionField({ degree: 4 }));
    const steps = strokeSteps(warm[0]);
    const times = { stroke: [[], []], undo: [[], []] };
    for (let r = 0; r <= runs; r++) {
      steps.forEach((step, s) => {
        for (const k of (r + s) % 2 === 0 ? [0, 1] : [1, 0]) {
          const seconds = timeStrokeStep(warm[k], step);
          // The first round compiles and warms both.
          if (r > 0 && step.kind in times) times[step.kind][k].push(seconds);
        }
      });
    }
    printRow(`stroke re-solve, ${name}`, times.stroke);
    printRow(`stroke undo, ${name}`, times.undo);
    warm.forEach((mesh) => mesh.free());
  }
  if (workloads.includes("geodesic")) {
    rows([`geodesic, first query, ${name}`], (k) => [[onFreshMesh(builds[k], text, (m) => m.geodesicDistance([0]))]]);
    // Later queries on one warm solver per build, alternating at every query.
    const warm = warmMeshes(text, (m) => m.geodesicDistance([0]));
    const later = [[], []];
    for (let q = 0; q <= 5 * runs; q++) {
      const source = ((q + 1) * 7919) % warm[0].vertexCount;
      for (const k of q % 2 === 0 ? [0, 1] : [1, 0]) {
        const t = performance.now();
        warm[k].geodesicDistance([source]);
        if (q > 0) later[k].push((performance.now() - t) / 1e3);
      }
    }
    printRow(`geodesic, later query, ${name}`, later);
    warm.forEach((mesh) => mesh.free());
  }
}
