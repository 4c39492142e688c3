// What the benchmarks (benches/wasm.mjs) and the build comparison
// (benches/compare.mjs) share: medians, durations as text, and the demo's
// strokes, drawn and undone.

/** The middle value of `xs` (the upper one of an even count). */
export const middle = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

/** Seconds as text: milliseconds below one second. */
export const fmt = (s) => (s < 1 ? `${(s * 1e3).toFixed(1)} ms` : `${s.toFixed(2)} s`);

/** Sources spread over V vertices, a different set for each k: the geodesic benchmarks' many-source queries. */
export const spreadSources = (count, k, V) => Array.from({ length: count }, (_, i) => (k * 31 + i * 7919) % V);

/**
 * The constraints of a demo stroke: a walk of `length` vertices from `start`,
 * each step to the unvisited neighbour most along `heading`, every vertex
 * constrained along the walk (as the demo constrains each vertex a stroke crosses).
 */
export function strokeConstraints(mesh, neighbours, start, heading, length) {
  const p = mesh.positions();
  const unit = (a, b) => {
    const d = [0, 1, 2].map((k) => p[3 * b + k] - p[3 * a + k]);
    const n = Math.hypot(...d) || 1;
    return d.map((x) => x / n);
  };
  const path = [start];
  while (path.length < length) {
    const v = path.at(-1);
    let best = -1;
    let along = -Infinity;
    for (const w of neighbours[v]) {
      if (path.includes(w)) continue;
      const d = unit(v, w);
      const a = d[0] * heading[0] + d[1] * heading[1] + d[2] * heading[2];
      if (a > along) [best, along] = [w, a];
    }
    if (best < 0) break;
    path.push(best);
  }
  return path.map((v, i) => ({ vertex: v, direction: unit(path[Math.max(0, i - 1)], path[Math.min(path.length - 1, i + 1)]) }));
}

/** Each vertex's neighbours along the mesh's edges. */
export function vertexNeighbours(mesh) {
  const neighbours = Array.from({ length: mesh.vertexCount }, () => []);
  const e = mesh.edges();
  for (let k = 0; k < e.length; k += 2) {
    neighbours[e[k]].push(e[k + 1]);
    neighbours[e[k + 1]].push(e[k]);
  }
  return neighbours;
}

/**
 * The stroke protocol of the benchmarks on `mesh`: two strokes drawn, then a
 * third, then undone, five times over. Each re-solve adds one 30-vertex
 * stroke to the same two, and each undo re-solves with those two again. The
 * steps in order, each `{ kind, constraints }` with kind "stroke", "undo" or
 * "draw" (the first return to the two strokes, from the unconstrained
 * field: not an undo, and not timed).
 */
export function strokeSteps(mesh) {
  const V = mesh.vertexCount;
  const neighbours = vertexNeighbours(mesh);
  const headings = [[1, 0.3, 0.2], [-0.2, 1, 0.4], [0.3, -0.5, 1]];
  const stroke = (j) => strokeConstraints(mesh, neighbours, (j * 7919 * 13 + 17) % V, headings[j % 3], 30);
  const drawn = [...stroke(0), ...stroke(1)];
  const steps = [];
  for (let j = 0; j < 5; j++) {
    steps.push({ kind: j > 0 ? "undo" : "draw", constraints: drawn });
    steps.push({ kind: "stroke", constraints: [...drawn, ...stroke(2 + j)] });
  }
  steps.push({ kind: "undo", constraints: drawn });
  return steps;
}

/** Seconds of one step of [`strokeSteps`] on `mesh`: its field re-solve with `solver`. */
export function timeStrokeStep(mesh, { constraints }, solver = "auto") {
  const t = performance.now();
  // "auto" is left to the default (a build from before the option refuses the name).
  mesh.smoothestDirectionField({ degree: 4, constraints, tolerance: 1e-6, ...(solver === "auto" ? {} : { solver }) });
  return (performance.now() - t) / 1e3;
}

/**
 * [`strokeSteps`] on `mesh` (its field solver warm) with `solver`: the
 * seconds of each re-solve and of each undo.
 */
export function strokeTimes(mesh, solver = "auto") {
  const [strokes, undos] = [[], []];
  for (const step of strokeSteps(mesh)) {
    const seconds = timeStrokeStep(mesh, step, solver);
    if (step.kind === "stroke") strokes.push(seconds);
    if (step.kind === "undo") undos.push(seconds);
  }
  return { strokes, undos };
}
