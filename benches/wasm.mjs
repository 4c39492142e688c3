// WebAssembly benchmarks in Node: the same cases as `cargo bench` (OBJ load,
// Laplacian assembly, Neumann Poisson by IC(0)-PCG) through the npm package's
// JavaScript API. Run `npm run build` first, then `npm run bench`
// (POLYDDG_BENCH_SIZES=10k,100k restricts the sizes; POLYDDG_BENCH_ONLY=directional
// runs only the curvature / direction field / geodesic table, =solvers the solver
// tables, =real the table of the shared real meshes and a generated scan-like
// one, =cold the first calls of fresh processes). Prints Markdown tables.
import { execFileSync } from "node:child_process";
import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { init, Mesh, prepareSolver, solveSymmetric, wasmMemoryBytes } from "../index.js";
import { cubeSphere, scanLikeObj, toObj } from "../tests/support/generated.mjs";
import { fmt, middle, spreadSources, strokeTimes } from "./support.mjs";

await init();


/** Median seconds of `runs` calls of f; with `selfTimed`, f returns its own seconds. */
function median(runs, f, selfTimed = false) {
  const times = [];
  for (let r = 0; r < runs; r++) {
    const t = performance.now();
    const own = f();
    times.push(selfTimed ? own : (performance.now() - t) / 1e3);
  }
  return middle(times);
}


function quads(n) {
  const positions = new Float64Array(3 * (n + 1) * (n + 1));
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) positions.set([i / n, j / n, 0], 3 * (j * (n + 1) + i));
  const sizes = new Uint32Array(n * n).fill(4);
  const faces = new Uint32Array(4 * n * n);
  let k = 0;
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) {
      const v = j * (n + 1) + i;
      faces.set([v, v + 1, v + n + 2, v + n + 1], k);
      k += 4;
    }
  return { positions, sizes, faces };
}

// A honeycomb of about n² pointy-top hexagons.
function hexagons(n) {
  const ids = new Map();
  const positions = [];
  const faces = [];
  const h = 1 / n;
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) {
      const cx = Math.sqrt(3) * h * (i + (j % 2) / 2);
      const cy = 1.5 * h * j;
      for (let k = 0; k < 6; k++) {
        const a = (Math.PI / 180) * (30 + 60 * k);
        const x = cx + h * Math.cos(a);
        const y = cy + h * Math.sin(a);
        const key = `${Math.round(x * 1e6 / h)},${Math.round(y * 1e6 / h)}`;
        let id = ids.get(key);
        if (id === undefined) {
          id = positions.length / 3;
          ids.set(key, id);
          positions.push(x, y, 0);
        }
        faces.push(id);
      }
    }
  return { positions: Float64Array.from(positions), sizes: new Uint32Array(faces.length / 6).fill(6), faces: Uint32Array.from(faces) };
}



const wanted = (process.env.POLYDDG_BENCH_SIZES ?? "10k,100k,1M").split(",");
const only = process.env.POLYDDG_BENCH_ONLY ?? "";

// Multigrid setup and solve against IC(0), direction-field re-solves, peak memory.
if (only === "" || only === "solvers") {
  console.log("| system (wasm) | unknowns | AMG setup | AMG solve | AMG iterations | IC(0) setup + solve | IC(0) iterations | wasm memory after |");
  console.log("|---|---|---|---|---|---|---|---|");
  for (const [label, side] of [["10k", 100], ["100k", 316], ["1M", 1000]].filter(([l]) => wanted.includes(l))) {
    const mesh = Mesh.fromArrays(...Object.values(quads(side)));
    const L = mesh.laplacian();
    const areas = mesh.vertexAreas();
    const p = mesh.positions();
    const b = Float64Array.from(areas, (a, v) => a * (p[3 * v] - 0.5));
    const runs = side >= 1000 ? 1 : 3;
    const setups = [];
    const solves = [];
    let iterations = 0;
    for (let r = 0; r < runs; r++) {
      const solver = prepareSolver(L);
      setups.push(solver.setupMs);
      const s = solver.solve(b, { tolerance: 1e-8, constantNullspace: true, warmStart: false });
      solves.push(s.solveMs);
      iterations = s.iterations;
      solver.free();
    }
    const mid = (xs) => middle(xs) / 1e3;
    let ic0 = "—";
    let ic0Iterations = "—";
    if (side < 1000) {
      const t = performance.now();
      ic0Iterations = solveSymmetric(L, b, { tolerance: 1e-8, constantNullspace: true, preconditioner: "ic0" }).iterations;
      ic0 = fmt((performance.now() - t) / 1e3);
    }
    const memory = `${(wasmMemoryBytes() / 2 ** 20).toFixed(0)} MiB`;
    console.log(`| Neumann Poisson, quad grid | ${mesh.vertexCount} | ${fmt(mid(setups))} | ${fmt(mid(solves))} | ${iterations} | ${ic0} | ${ic0Iterations} | ${memory} |`);
    mesh.free();
  }
  console.log();
  // "auto" (tol 1e-6 where it runs CG) factors L^∇ of 20k vertices or more
  // at a mesh's second constrained solve (the first re-solve, inside the
  // median's five) and solves later ones with a border; the 10k sphere stays with CG.
  console.log('| 4-direction field (wasm), cube sphere | V | first solve (setup + solve) | re-solve after one more constraint ("auto") | "amg", tol 1e-6 | "amg", tol 1e-9 |');
  console.log("|---|---|---|---|---|---|");
  for (const [label, n] of [["10k", 41], ["100k", 129]].filter(([l]) => wanted.includes(l))) {
    const data = cubeSphere(n);
    const V = data.positions.length / 3;
    const base = [
      { vertex: 0, direction: [1, 0, 0] },
      { vertex: Math.floor(V / 3), direction: [0, 1, 0] },
      { vertex: Math.floor(V / 2), direction: [0, 0, 1] },
    ];
    const first = median(3, () => {
      const mesh = Mesh.fromArrays(data.positions, data.sizes, data.faces);
      mesh.smoothestDirectionField({ degree: 4, constraints: base });
      mesh.free();
    });
    const resolve = (mesh, tolerance, solver) => {
      const times = [];
      for (let j = 0; j < 5; j++) {
        mesh.smoothestDirectionField({ degree: 4, constraints: base, tolerance, solver });
        const more = [...base, { vertex: (Math.floor(V / 7) + 131 * j) % V, direction: [0, 1, 1] }];
        const t = performance.now();
        mesh.smoothestDirectionField({ degree: 4, constraints: more, tolerance, solver });
        times.push((performance.now() - t) / 1e3);
      }
      return middle(times);
    };
    const [factored, multigrid] = [0, 1].map(() => Mesh.fromArrays(data.positions, data.sizes, data.faces));
    const auto = resolve(factored, 1e-6, "auto");
    const [cg6, cg9] = [resolve(multigrid, 1e-6, "amg"), resolve(multigrid, 1e-9, "amg")];
    console.log(`| ${label} | ${V} | ${fmt(first)} | ${fmt(auto)} | ${fmt(cg6)} | ${fmt(cg9)} |`);
    factored.free();
    multigrid.free();
  }
  console.log();
}
if (only === "solvers") process.exit(0);

// Applications: Poisson editing, ARAP, spectral conformal, symmetric Dirichlet, contours.
if (only === "" || only === "applications") {
  console.log("| application (wasm) | V | time | detail |");
  console.log("|---|---|---|---|");
  // First call on fresh meshes (editor built), then the frames of a drag
  // (editor kept): factored (the default) and by multigrid CG. V8 compiles
  // wasm lazily: one edit per solver on a small sphere first, so that the
  // first table row does not time the compilation.
  {
    const small = cubeSphere(8);
    const warm = Mesh.fromArrays(small.positions, small.sizes, small.faces);
    const identity = warm.deformationGradients(small.positions, { complete: true });
    for (const solver of ["auto", "amg"]) warm.poissonEditing(identity, { fixedVertices: [0], fixedPositions: small.positions.subarray(0, 3), solver });
    warm.free();
  }
  for (const [n, solver] of [[29, "auto"], [29, "amg"], [129, "auto"], [129, "amg"]]) {
    const face = cubeSphere(n);
    const pose = face.positions.map((x, i) => (i % 3 === 0 ? 1.2 * x : i % 3 === 2 ? 0.9 * x : x));
    const mesh = Mesh.fromArrays(face.positions, face.sizes, face.faces);
    const J = mesh.deformationGradients(pose, { complete: true });
    const options = (positions) => ({ fixedVertices: [0], fixedPositions: positions.subarray(0, 3), solver });
    const edit = median(3, () => {
      const fresh = Mesh.fromArrays(face.positions, face.sizes, face.faces);
      const t = performance.now();
      fresh.poissonEditing(J, options(pose));
      const seconds = (performance.now() - t) / 1e3;
      fresh.free();
      return seconds;
    }, true);
    const how = solver === "amg" ? "multigrid setup + 3 CG solves to 1e-10" : "factor of L + 3 solves";
    console.log(`| Poisson editing (Eq. 21), cube sphere, solver "${solver}" | ${mesh.vertexCount} | ${fmt(edit)} | first call: Laplacian + ${how} |`);
    mesh.poissonEditing(J, options(pose));
    let step = 0;
    const frame = median(9, () => {
      step += 0.01;
      const next = face.positions.map((x, i) => (i % 3 === 0 ? (1.2 + step) * x : i % 3 === 2 ? 0.9 * x : x));
      const targets = mesh.deformationGradients(next, { complete: true });
      mesh.poissonEditing(targets, options(next));
    });
    const solves = solver === "amg" ? "3 warm-started CG solves" : "3 pairs of triangular solves";
    console.log(`| Poisson editing re-solve (editor kept), cube sphere, solver "${solver}" | ${mesh.vertexCount} | ${fmt(frame)} | next drag frame: its deformation gradients + ${solves} |`);
    mesh.free();
  }
  for (const n of [36, 110]) {
    const sphere = cubeSphere(n);
    // Keep the faces whose centre has z < 0.6: a disk-like quad mesh.
    const keep = [];
    for (let f = 0; f < sphere.sizes.length; f++) {
      let z = 0;
      for (let k = 0; k < 4; k++) z += sphere.positions[3 * sphere.faces[4 * f + k] + 2] / 4;
      if (z < 0.6) keep.push(...sphere.faces.subarray(4 * f, 4 * f + 4));
    }
    const disk = Mesh.fromArrays(sphere.positions, new Uint32Array(keep.length / 4).fill(4), Uint32Array.from(keep));
    // Unused vertices would make it a soup: rebuild from the kept ones.
    const used = [...new Set(keep)];
    const id = new Map(used.map((v, i) => [v, i]));
    const positions = new Float64Array(3 * used.length);
    used.forEach((v, i) => positions.set(sphere.positions.subarray(3 * v, 3 * v + 3), 3 * i));
    disk.free();
    const cut = Mesh.fromArrays(positions, new Uint32Array(keep.length / 4).fill(4), Uint32Array.from(keep, (v) => id.get(v)));
    // Medians of three calls: the first also pays for growing the wasm
    // memory after the editing rows (measured 0.95 s against 0.61 s at 57k).
    let r;
    const seconds = median(3, () => (r = cut.arapParameterization()));
    console.log(`| ARAP parameterization, cut cube sphere (quads) | ${cut.vertexCount} | ${fmt(seconds)} | ${r.iterations} iterations to ‖∇E‖∞ < 1e-4, ${fmt(seconds / Math.max(1, r.iterations))} per iteration |`);
    let s;
    const spectral = median(3, () => (s = cut.spectralConformal()));
    console.log(`| spectral conformal, cut cube sphere (quads) | ${cut.vertexCount} | ${fmt(spectral)} | ${s.iterations} block iterations, ${s.linearIterations} CG iterations |`);
    cut.free();
  }
  {
    const closed = Mesh.fromObj(readFileSync(new URL("../meshes/spot_quadrangulated.obj", import.meta.url), "utf8"));
    const { mesh: spot } = closed.cutHole(0, Math.floor(closed.faceCount / 20));
    closed.free();
    const t = performance.now();
    const r = spot.minimizeDistortion();
    console.log(`| symmetric Dirichlet (projected Newton), Spot with a hole (quads) | ${spot.vertexCount} | ${fmt((performance.now() - t) / 1e3)} | ${r.iterations} Newton iterations (${r.linearIterations} CG) from Tutte |`);
    spot.free();
  }
  const big = cubeSphere(73);
  const sphere = Mesh.fromArrays(big.positions, big.sizes, big.faces);
  sphere.contours([3, 1, 0]);
  let k = 0;
  const contours = median(9, () => {
    k += 0.3;
    sphere.contours([3 * Math.cos(k), 1, 3 * Math.sin(k)]);
  });
  console.log(`| suggestive contours + silhouettes, one camera, cube sphere | ${sphere.vertexCount} | ${fmt(contours)} | extractor built on the first call |`);
  sphere.free();
  console.log();
}
if (only === "applications") process.exit(0);
if (only === "" || only === "real") {
  // The shared real meshes (meshes/PROVENANCE.md): what an interactive session does on each.
  // Strokes at tolerance 1e-6: "auto" runs CG for the first constrained
  // solve and, on meshes of 20k vertices or more, factors L^∇ at the second
  // (the first stroke), later strokes and undos being borders on that factor
  // (smaller meshes stay with CG); "amg" (the same protocol on a fresh mesh)
  // re-solves by CG throughout.
  console.log('| real mesh (wasm) | V | F | faceCurvatures | smoothest 4-field (unconstrained, first) | "auto": first stroke (factors L^∇ from 20k vertices) | re-solve after a third 30-vertex stroke | after undoing it | "amg", tol 1e-6: re-solve after the stroke | after undoing it | streamlines, 1% of the size apart | geodesic, first query | geodesic, later query | later query, 64 sources |');
  console.log("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
  // The generated scan-like mesh: Blub subdivided twice, with noise and three holes.
  const scanText = scanLikeObj(Mesh, readFileSync(new URL("../meshes/blub_quadrangulated.obj", import.meta.url), "utf8"));
  const files = ["spot_quadrangulated.obj", "blub_quadrangulated.obj", "quadknot.obj", "wingnut.obj", "mountain.obj", "scan-like (generated)"];
  for (const file of files) {
    const text = file.endsWith(".obj") ? readFileSync(new URL(`../meshes/${file}`, import.meta.url), "utf8") : scanText;
    const timeOn = (call) => {
      const m = Mesh.fromObj(text);
      const t = performance.now();
      call(m);
      const s = (performance.now() - t) / 1e3;
      m.free();
      return s;
    };
    const first = (call) => middle([0, 1, 2].map(() => timeOn(call)));
    const mesh = Mesh.fromObj(text);
    const V = mesh.vertexCount;
    const face = first((m) => m.faceCurvatures());
    const field = first((m) => m.smoothestDirectionField({ degree: 4 }));
    const directions = mesh.smoothestDirectionField({ degree: 4 });
    const { strokes, undos } = strokeTimes(mesh);
    const [factoring, resolve, undo] = [strokes[0], middle(strokes.slice(1)), middle(undos)];
    const cg = Mesh.fromObj(text);
    cg.smoothestDirectionField({ degree: 4 });
    const multigrid = strokeTimes(cg, "amg");
    const [cgResolve, cgUndo] = [middle(multigrid.strokes), middle(multigrid.undos)];
    cg.free();
    const p = mesh.positions();
    let [lo, hi] = [[Infinity, Infinity, Infinity], [-Infinity, -Infinity, -Infinity]];
    for (let i = 0; i < p.length; i++) [lo[i % 3], hi[i % 3]] = [Math.min(lo[i % 3], p[i]), Math.max(hi[i % 3], p[i])];
    const size = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    const streamlines = median(3, () => mesh.fieldStreamlines(directions, 4, { spacing: 0.01 * size }));
    const geodesicFirst = first((m) => m.geodesicDistance([0]));
    mesh.geodesicDistance([0]);
    let q = 1;
    const geodesicLater = median(5, () => mesh.geodesicDistance([(q++ * 7919) % V]));
    // 64 sources spread over the mesh: a refactorization of L with them held.
    const geodesicMany = median(5, () => mesh.geodesicDistance(spreadSources(64, q++, V)));
    console.log(`| ${file} | ${V} | ${mesh.faceCount} | ${fmt(face)} | ${fmt(field)} | ${fmt(factoring)} | ${fmt(resolve)} | ${fmt(undo)} | ${fmt(cgResolve)} | ${fmt(cgUndo)} | ${fmt(streamlines)} | ${fmt(geodesicFirst)} | ${fmt(geodesicLater)} | ${fmt(geodesicMany)} |`);
    mesh.free();
  }
  console.log();
  // Interpolation (Fig. 1) from 8 spread vertices: the first call builds the
  // mesh's interpolator; then one value (or vector) is dragged, the vertices kept.
  console.log('| real mesh (wasm) | V | interpolateScalars, first call | same vertices, new values | interpolateVectors, first call | same vertices, new vectors | "amg": new values | "amg": new vectors |');
  console.log("|---|---|---|---|---|---|---|---|");
  for (const file of files) {
    const text = file.endsWith(".obj") ? readFileSync(new URL(`../meshes/${file}`, import.meta.url), "utf8") : scanText;
    const probe = Mesh.fromObj(text);
    const V = probe.vertexCount;
    probe.free();
    const vertices = Array.from({ length: 8 }, (_, k) => (k * 7919 * 13 + 17) % V);
    const values = (step) => vertices.map((_, k) => Math.sin(k * 0.7) + (k === 0 ? 0.1 * step : 0));
    const vectors = (step) => vertices.flatMap((_, k) => [Math.cos(k + 0.1 * (k === 0 ? step : 0)), Math.sin(1.3 * k), 0.4]);
    const session = (solver) => {
      const times = { scalarsFirst: [], scalars: [], vectorsFirst: [], vectors: [] };
      for (let r = 0; r < 3; r++) {
        const m = Mesh.fromObj(text);
        let t = performance.now();
        m.interpolateScalars(vertices, values(0), 1, solver);
        times.scalarsFirst.push((performance.now() - t) / 1e3);
        t = performance.now();
        m.interpolateVectors(vertices, vectors(0), 1, solver);
        times.vectorsFirst.push((performance.now() - t) / 1e3);
        for (let step = 1; step <= 2; step++) {
          t = performance.now();
          m.interpolateScalars(vertices, values(step + 2 * r), 1, solver);
          times.scalars.push((performance.now() - t) / 1e3);
          t = performance.now();
          m.interpolateVectors(vertices, vectors(step + 2 * r), 1, solver);
          times.vectors.push((performance.now() - t) / 1e3);
        }
        m.free();
      }
      return Object.fromEntries(Object.entries(times).map(([k, v]) => [k, middle(v)]));
    };
    const auto = session("auto");
    const amg = session("amg");
    console.log(`| ${file} | ${V} | ${fmt(auto.scalarsFirst)} | ${fmt(auto.scalars)} | ${fmt(auto.vectorsFirst)} | ${fmt(auto.vectors)} | ${fmt(amg.scalars)} | ${fmt(amg.vectors)} |`);
  }
  console.log();
}
if (only === "real") process.exit(0);
if (only === "" || only === "directional") {
console.log("| cube sphere (wasm) | V | F | faceCurvatures | principalCurvatures | 4-direction field, 3 constraints | geodesicDistance, 1 source (first query) |");
console.log("|---|---|---|---|---|---|---|");
for (const [label, n] of [["10k", 41], ["100k", 129], ["1M", 408]].filter(([l]) => wanted.includes(l))) {
  const data = cubeSphere(n);
  const mesh = Mesh.fromArrays(data.positions, data.sizes, data.faces);
  const runs = n > 200 ? 1 : 3;
  // Each timing is the first call on a fresh mesh: a mesh caches its
  // connection and its last direction-field solver.
  const fresh = (call) =>
    (() => {
      const times = [];
      for (let r = 0; r < runs; r++) {
        const m = Mesh.fromArrays(data.positions, data.sizes, data.faces);
        const t = performance.now();
        call(m);
        times.push((performance.now() - t) / 1e3);
        m.free();
      }
      return middle(times);
    })();
  const face = fresh((m) => m.faceCurvatures());
  const vertex = fresh((m) => m.principalCurvatures());
  const V = mesh.vertexCount;
  const constraints = [
    { vertex: 0, direction: [1, 0, 0] },
    { vertex: Math.floor(V / 3), direction: [0, 1, 0] },
    { vertex: Math.floor(V / 2), direction: [0, 0, 1] },
  ];
  const field = n > 200 ? NaN : fresh((m) => m.smoothestDirectionField({ degree: 4, constraints }));
  const geodesic = n > 200 ? NaN : fresh((m) => m.geodesicDistance([0]));
  const show = (t) => (Number.isNaN(t) ? "—" : fmt(t));
  console.log(`| ${label} | ${V} | ${mesh.faceCount} | ${fmt(face)} | ${fmt(vertex)} | ${show(field)} | ${show(geodesic)} |`);
  mesh.free();
}
}
console.log();
if (only === "" || only === "cold") {
  // Each row from three fresh processes (benches/cold-start.mjs), medians:
  // every other table times calls in a process that has run them before.
  console.log("| cold start (wasm), cube sphere | V | first call of a fresh Node process | the same call again, on a fresh mesh |");
  console.log("|---|---|---|---|");
  const script = fileURLToPath(new URL("./cold-start.mjs", import.meta.url));
  for (const [label, workload] of [["smoothest 4-field", "field-10k"], ["smoothest 4-field", "field-100k"], ["geodesic, first query", "geodesic-100k"]]) {
    const runs = [0, 1, 2].map(() => JSON.parse(execFileSync(process.execPath, [script, workload], { encoding: "utf8" })));
    console.log(`| ${label} | ${runs[0].vertices} | ${fmt(middle(runs.map((r) => r.first)))} | ${fmt(middle(runs.map((r) => r.again)))} |`);
  }
  console.log();
}
if (only === "cold") process.exit(0);
// POLYDDG_BENCH_ONLY=directional skips the operator table below.
const sizes = only !== "" ? [] : [["10k", 1e4], ["100k", 1e5], ["1M", 1e6]].filter(([l]) => wanted.includes(l));
console.log("| mesh (wasm) | V | F | OBJ load | Laplacian (first, with pattern) | Laplacian (again) | PCG IC(0) Poisson 1e-8 (setup + solve) |");
console.log("|---|---|---|---|---|---|---|");
for (const [label, faces] of sizes) {
  for (const [kind, data] of [["quads", quads(Math.round(Math.sqrt(faces)))], ["hexagons", hexagons(Math.round(Math.sqrt(faces)))]]) {
    const runs = faces >= 1e6 ? 3 : 7;
    const text = toObj(data);
    const load = median(runs, () => Mesh.fromObj(text).free());
    const build = median(runs, () => Mesh.fromArrays(data.positions, data.sizes, data.faces).free());
    const first = median(runs, () => {
      const m = Mesh.fromArrays(data.positions, data.sizes, data.faces);
      m.laplacian();
      m.free();
    }) - build;
    const mesh = Mesh.fromArrays(data.positions, data.sizes, data.faces);
    const L = mesh.laplacian();
    const again = median(runs, () => mesh.laplacian());
    const areas = mesh.vertexAreas();
    const p = mesh.positions();
    const b = Float64Array.from(areas, (a, v) => a * (p[3 * v] - 0.5));
    let iterations = 0;
    const solve = median(faces >= 1e6 ? 1 : 3, () => {
      iterations = solveSymmetric(L, b, { tolerance: 1e-8, constantNullspace: true }).iterations;
    });
    console.log(`| ${label} ${kind} | ${mesh.vertexCount} | ${mesh.faceCount} | ${fmt(load)} | ${fmt(Math.max(first, again))} | ${fmt(again)} | ${fmt(solve)} (${iterations} it.) |`);
    mesh.free();
  }
}
