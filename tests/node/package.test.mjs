// The installed npm package, imported by name as users do.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { init, Mesh, PreparedSolver, prepareSolver, solveSymmetric, bufferGeometryArrays, meshFromBufferGeometryArrays } from "polyddg";

const spot = readFileSync(new URL("./meshes/spot_control_mesh.obj", import.meta.url), "utf8");
await init();

test("init is idempotent", async () => {
  const a = init();
  const b = init();
  assert.equal(a, b);
  await a;
});

test("fromObj keeps polygons and reports counts", () => {
  const mesh = Mesh.fromObj(spot);
  assert.equal(mesh.vertexCount, 188);
  assert.equal(mesh.faceCount, 180);
  assert.equal(mesh.edgeCount, 366);
  assert.equal(mesh.positions().length, 3 * 188);
  assert.ok(mesh.positions() instanceof Float64Array);
  assert.equal(mesh.faceSizes().filter((n) => n === 5).length, 16);
  mesh.free();
});

test("fromArrays builds a quad and areas are right", () => {
  const mesh = Mesh.fromArrays(new Float64Array([0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0]), new Uint32Array([4]), new Uint32Array([0, 1, 2, 3]));
  assert.deepEqual(Array.from(mesh.faceAreas()), [2]);
  assert.deepEqual(Array.from(mesh.vertexAreas()), [0.5, 0.5, 0.5, 0.5]);
  assert.deepEqual(Array.from(mesh.vertexNormals()), [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]);
  mesh.free();
});

test("laplacian is a symmetric CSR with zero row sums; lambda matters on quads", () => {
  const mesh = Mesh.fromObj(spot);
  const L = mesh.laplacian();
  assert.equal(L.rows, 188);
  assert.equal(L.cols, 188);
  assert.ok(L.indptr instanceof Uint32Array && L.indices instanceof Uint32Array && L.values instanceof Float64Array);
  const entry = new Map();
  for (let r = 0; r < L.rows; r++) {
    let sum = 0;
    for (let k = L.indptr[r]; k < L.indptr[r + 1]; k++) {
      sum += L.values[k];
      entry.set(`${r},${L.indices[k]}`, L.values[k]);
    }
    assert.ok(Math.abs(sum) < 1e-12);
  }
  for (const [key, v] of entry) {
    const [r, c] = key.split(",");
    assert.equal(entry.get(`${c},${r}`), v);
  }
  const L2 = mesh.laplacian(2);
  assert.notDeepEqual(Array.from(L2.values), Array.from(L.values));
  mesh.free();
});

test("gradient is 3F x V and exact on linear functions of a planar mesh", () => {
  const mesh = Mesh.fromArrays([0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 1.2, 1, 0, 2, 1, 0], [4, 4], [0, 1, 4, 3, 1, 2, 5, 4]);
  const G = mesh.gradient();
  assert.equal(G.rows, 6);
  assert.equal(G.cols, 6);
  const p = mesh.positions();
  const phi = [0, 1, 2, 3, 4, 5].map((v) => 3 * p[3 * v] - 2 * p[3 * v + 1]);
  for (let r = 0; r < G.rows; r++) {
    let g = 0;
    for (let k = G.indptr[r]; k < G.indptr[r + 1]; k++) g += G.values[k] * phi[G.indices[k]];
    assert.ok(Math.abs(g - [3, -2, 0][r % 3]) < 1e-12);
  }
  mesh.free();
});

test("mean curvature is positive on a closed outward mesh", () => {
  const mesh = Mesh.fromObj(spot);
  const H = mesh.meanCurvature();
  assert.equal(H.length, 188);
  const areas = mesh.vertexAreas();
  let total = 0;
  for (let v = 0; v < H.length; v++) total += H[v] * areas[v];
  assert.ok(total > 0);
  mesh.free();
});

test("diagnostics describe the mesh", () => {
  const mesh = Mesh.fromObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\nf 1 2 3\n");
  const d = mesh.diagnostics();
  assert.equal(d.isolatedVertices.count, 1);
  assert.deepEqual(Array.from(d.isolatedVertices.examples), [3]);
  assert.equal(d.boundaryLoops, 1);
  assert.equal(d.isManifold, false);
  assert.match(d.problems[0], /belong to no face/);
  // The unused vertex has no curvature; the triangle's vertices have one.
  const h = mesh.meanCurvature();
  assert.ok(Number.isNaN(h[3]) && [0, 1, 2].every((v) => Number.isFinite(h[v])));
  mesh.free();
});

test("boundary loops follow the faces' orientation: an annulus has its outer loop counter-clockwise and its hole clockwise", () => {
  // A 3×3 grid of counter-clockwise quads without its middle one.
  const positions = [];
  for (let j = 0; j < 4; j++) for (let i = 0; i < 4; i++) positions.push(i, j, 0);
  const faces = [];
  for (let j = 0; j < 3; j++) for (let i = 0; i < 3; i++) if (i !== 1 || j !== 1) faces.push(4 * j + i, 4 * j + i + 1, 4 * j + i + 5, 4 * j + i + 4);
  const annulus = Mesh.fromArrays(positions, new Array(8).fill(4), faces);
  const loops = annulus.boundaryLoops();
  assert.ok(loops.every((l) => l instanceof Uint32Array));
  const signedArea = (loop) =>
    Array.from(loop).reduce((s, v, k) => {
      const w = loop[(k + 1) % loop.length];
      return s + positions[3 * v] * positions[3 * w + 1] - positions[3 * w] * positions[3 * v + 1];
    }, 0) / 2;
  const bySize = [...loops].sort((a, b) => b.length - a.length);
  assert.deepEqual(bySize.map((l) => l.length), [12, 4]);
  assert.deepEqual(bySize.map(signedArea), [9, -1]);
  assert.deepEqual(Array.from(bySize[1]).sort((a, b) => a - b), [5, 6, 9, 10]);
  // Each step of a loop is an edge with one face.
  const sides = new Map();
  for (let f = 0; f < 8; f++) for (let k = 0; k < 4; k++) {
    const [a, b] = [faces[4 * f + k], faces[4 * f + ((k + 1) % 4)]];
    const key = `${Math.min(a, b)},${Math.max(a, b)}`;
    sides.set(key, (sides.get(key) ?? 0) + 1);
  }
  for (const loop of loops) loop.forEach((v, k) => {
    const w = loop[(k + 1) % loop.length];
    assert.equal(sides.get(`${Math.min(v, w)},${Math.max(v, w)}`), 1);
  });
  annulus.free();
  // Two triangles touching at vertex 0: the boundary passes through it twice.
  const bowtie = Mesh.fromArrays([0, 0, 0, 1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0], [3, 3], [0, 1, 2, 0, 3, 4]);
  const passes = bowtie.boundaryLoops().flatMap((l) => Array.from(l));
  assert.deepEqual([...passes].sort(), [0, 0, 1, 2, 3, 4]);
  bowtie.free();
  const closed = Mesh.fromObj(spot);
  assert.deepEqual(closed.boundaryLoops(), []);
  closed.free();
});

test("bad input throws Errors that name the problem, and nothing breaks", () => {
  const good = Mesh.fromObj(spot);
  assert.throws(() => Mesh.fromObj("v 0 0 0\nv 1 0 0\nf 1 2 3\n"), { name: "Error", message: "line 3: face refers to vertex 3, but only 2 vertices are defined" });
  assert.throws(() => Mesh.fromObj("v 0 0 0\nv 1 x 0\n"), /line 2: cannot read 'x' as a number/);
  assert.throws(() => Mesh.fromObj("v 0 0 0\n"), /no faces/);
  assert.throws(() => Mesh.fromArrays([0, 0, 0, 1], [3], [0, 1, 2]), /not a multiple of 3/);
  assert.throws(() => Mesh.fromArrays([0, 0, 0, 1, 0, 0, 0, 1, 0], [3], [0, 1, 7]), /refers to vertex 7/);
  assert.throws(() => Mesh.fromArrays([0, 0, 0, 1, 0, NaN, 0, 1, 0], [3], [0, 1, 2]), /non-finite/);
  assert.throws(() => good.laplacian(-1), /lambda/);
  assert.equal(good.meanCurvature().length, 188);
  assert.equal(Mesh.fromObj(spot).vertexCount, 188);
  good.free();
});

test("solveSymmetric solves a closed-mesh Poisson problem and reports failures", () => {
  const mesh = Mesh.fromObj(spot);
  const L = mesh.laplacian();
  const areas = mesh.vertexAreas();
  const p = mesh.positions();
  const b = Float64Array.from(areas, (a, v) => a * p[3 * v + 2]);
  const { x, iterations, residual, setupMs, solveMs } = solveSymmetric(L, b, { constantNullspace: true, tolerance: 1e-10 });
  assert.equal(x.length, 188);
  assert.ok(iterations > 0 && residual <= 1e-10);
  assert.ok(setupMs >= 0 && solveMs >= 0);
  const jacobi = solveSymmetric(L, b, { constantNullspace: true, preconditioner: "jacobi" });
  assert.ok(jacobi.iterations > iterations);
  const ic0 = solveSymmetric(L, b, { constantNullspace: true, preconditioner: "ic0" });
  assert.ok(ic0.residual <= 1e-10 && iterations <= ic0.iterations, "the default (AMG) is at least as good as IC(0)");
  assert.throws(() => solveSymmetric(L, b, { constantNullspace: true, preconditioner: "jacobi", maxIterations: 2 }), /did not converge/);
  assert.throws(() => solveSymmetric(L, b.subarray(1)), /right-hand side has length 187/);
  assert.throws(() => solveSymmetric({ rows: 2, cols: 2, indptr: [0, 1], indices: [0], values: [1] }, [1, 1]), /indptr has length 2/);
  assert.throws(() => solveSymmetric(L, b, { preconditioner: "magic" }), /unknown preconditioner/);
  assert.throws(() => solveSymmetric(L, b, { tolerence: 1e-3 }), /invalid solver options/);
  assert.equal(solveSymmetric(L, b, { constantNullspace: true }).x.length, 188);
  mesh.free();
});

test("solves report progress and can be cancelled; prepared solvers reuse and warm-start", () => {
  const mesh = Mesh.fromObj(readFileSync(new URL("./meshes/spot_quadrangulated.obj", import.meta.url), "utf8"));
  const L = mesh.laplacian();
  const areas = mesh.vertexAreas();
  const p = mesh.positions();
  const n = mesh.vertexCount;
  const b = Float64Array.from(areas, (a, v) => a * Math.sin(3 * p[3 * v]));
  const seen = [];
  const slow = solveSymmetric(L, b, { constantNullspace: true, preconditioner: "jacobi", onProgress: (q) => seen.push(q), progressEvery: 25 });
  assert.deepEqual(seen[0].iteration, 0);
  assert.ok(seen.length >= 2 && seen.every((q, i) => q.iteration === 25 * i && q.residual > 0), JSON.stringify(seen.slice(0, 3)));
  assert.ok(seen.at(-1).iteration < slow.iterations);
  assert.throws(() => solveSymmetric(L, b, { constantNullspace: true, preconditioner: "jacobi", onProgress: (q) => q.iteration < 5, progressEvery: 1 }), /cancelled by its progress callback after 5 iterations/);
  assert.throws(() => solveSymmetric(L, b, { constantNullspace: true, onProgress: () => { throw new Error("stop now"); } }), /onProgress callback threw: stop now/);
  assert.throws(() => solveSymmetric(L, b, { onProgress: 3 }), /onProgress must be a function/);
  // A prepared solver: boundary-free mesh, so pin one vertex and some values.
  const solver = prepareSolver(L);
  assert.ok(solver instanceof PreparedSolver && solver.rows === n && solver.setupMs >= 0 && solver.builds === 1);
  const fixed = { indices: new Uint32Array([0, 100, 2000]), values: new Float64Array([0, 1, -1]) };
  const first = solver.solve(b, { fixed });
  assert.ok(first.x[100] === 1 && first.x[2000] === -1 && first.residual <= 1e-10);
  const nearby = b.map((v, i) => v * (1 + 1e-4 * ((i % 5) - 2)));
  const second = solver.solve(nearby, { fixed });
  const cold = solver.solve(nearby, { fixed, warmStart: false });
  assert.ok(2 * second.iterations <= first.iterations && second.iterations < cold.iterations, `${first.iterations} ${second.iterations} ${cold.iterations}`);
  const moved = solver.solve(b, { fixed: { indices: [0, 101], values: [0, 2] } });
  assert.equal(moved.x[101], 2);
  assert.throws(() => solver.solve(b.subarray(1)), /right-hand side has length/);
  assert.throws(() => solver.solve(b, { fixed: { indices: [n], values: [0] } }), /out of range/);
  assert.throws(() => solver.solve(b, { fixd: {} }), /invalid solve options/);
  assert.ok(solver.solve(b, { fixed }).residual <= 1e-10, "still works after errors");
  assert.throws(() => prepareSolver(L, { blockSize: 3 }), /blockSize must be 1/);
  // A diagonal shift keeps the preconditioner: L + M is definite, no pinning needed.
  solver.shiftDiagonal(areas);
  const shifted = solver.solve(b, { warmStart: false });
  assert.ok(shifted.residual <= 1e-10 && solver.builds >= 1);
  const builds = solver.builds;
  solver.rebuild();
  assert.equal(solver.builds, builds + 1);
  assert.throws(() => solver.shiftDiagonal(areas.subarray(1)), /diagonal shift of length/);
  solver.free();
  // The mesh keeps its direction-field solver: re-solving with a new constraint reuses it.
  const constraints = [{ vertex: 0, direction: [1, 0, 0] }];
  mesh.smoothestDirectionField({ degree: 4, constraints, tolerance: 1e-6 });
  constraints.push({ vertex: 1500, direction: [0, 1, 0] });
  const field = mesh.smoothestDirectionField({ degree: 4, constraints, tolerance: 1e-6 });
  assert.equal(field.length, 3 * n);
  const normals = mesh.vertexNormals();
  const d = field.subarray(4500, 4503);
  const nv = normals.subarray(4500, 4503);
  const t = [0 - nv[0] * nv[1], 1 - nv[1] * nv[1], 0 - nv[2] * nv[1]]; // (0,1,0) projected
  const tn = Math.hypot(...t);
  assert.ok(Math.abs(d[0] * t[0] + d[1] * t[1] + d[2] * t[2] - tn) < 1e-9 * tn, "the new constraint holds exactly");
  // "direct" factors L^∇ with the constrained vertices pinned; a stroke more is a border on that
  // factor. CG to 1e-12 on a fresh mesh reaches the same fields.
  const largestDifference = (x, y) => x.reduce((m, v, i) => Math.max(m, Math.abs(v - y[i])), 0);
  const reference = Mesh.fromObj(readFileSync(new URL("./meshes/spot_quadrangulated.obj", import.meta.url), "utf8"));
  for (const more of [[], [{ vertex: 2000, direction: [0, 0, 1] }, { vertex: 2001, direction: [0, 0, 1] }]]) {
    const all = [...constraints, ...more];
    const direct = mesh.smoothestDirectionField({ degree: 4, constraints: all, solver: "direct" });
    const cg = reference.smoothestDirectionField({ degree: 4, constraints: all, tolerance: 1e-12, solver: "amg" });
    // Measured 1.4e-9 and 1.8e-10 (unit directions: the n-th root amplifies CG's error near singular faces).
    assert.ok(largestDifference(direct, cg) < 3e-9, `factored and CG fields differ by ${largestDifference(direct, cg)}`);
  }
  reference.free();
  assert.throws(() => mesh.smoothestDirectionField({ degree: 4, constraints, solver: "lu" }), /solver/);
  assert.throws(() => mesh.smoothestDirectionField({ degree: 4, tolerance: 2 }), /tolerance must be in/);
  mesh.free();
});

test("principal directions follow a torus' meridians (d1, κ1 = 1/r) and parallels (d2)", () => {
  // Sheared quads, so the frames do not line up with either direction.
  const [R, r, nu, nv] = [1, 0.4, 96, 48];
  const positions = [];
  for (let j = 0; j < nv; j++) {
    for (let i = 0; i < nu; i++) {
      const [u, v] = [((i + 0.5 * j) / nu) * 2 * Math.PI, (j / nv) * 2 * Math.PI];
      positions.push((R + r * Math.cos(v)) * Math.cos(u), (R + r * Math.cos(v)) * Math.sin(u), r * Math.sin(v));
    }
  }
  // Ring nv is ring 0 shifted by nv / 2 cells.
  const id = (i, j) => (j === nv ? (i + nv / 2) % nu : j * nu + (i % nu));
  const faces = [];
  for (let j = 0; j < nv; j++) for (let i = 0; i < nu; i++) faces.push(id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
  const mesh = Mesh.fromArrays(positions, new Uint32Array(nu * nv).fill(4), faces);
  const { k1, k2, d1, d2 } = mesh.principalCurvatures();
  let [worstAngle, worstValue] = [0, 0];
  for (let w = 0; w < mesh.vertexCount; w++) {
    const [x, y, z] = positions.slice(3 * w, 3 * w + 3);
    const [u, v] = [Math.atan2(y, x), Math.atan2(z, Math.hypot(x, y) - R)];
    const parallel = [-Math.sin(u), Math.cos(u), 0];
    const meridian = [-Math.sin(v) * Math.cos(u), -Math.sin(v) * Math.sin(u), Math.cos(v)];
    const along = (d, e) => Math.abs(d[3 * w] * e[0] + d[3 * w + 1] * e[1] + d[3 * w + 2] * e[2]);
    worstAngle = Math.max(worstAngle, 1 - along(d1, meridian), 1 - along(d2, parallel));
    worstValue = Math.max(worstValue, Math.abs(k1[w] - 1 / r), Math.abs(k2[w] - Math.cos(v) / (R + r * Math.cos(v))));
  }
  // Measured 1 − |cos| 1.9e-6 and 7.3e-3.
  assert.ok(worstAngle < 4e-6 && worstValue < 1.5e-2, `directions off by 1 − |cos| ${worstAngle}, values by ${worstValue}`);
  mesh.free();
});

/**
 * The n×n quad grid of [0, 1]² in the plane z = 0, vertex (i, j) moved by
 * `offset(i, j)` = [dx, dy]: its flat positions and the mesh.
 */
function planarQuadGrid(n, offset) {
  const positions = [];
  for (let j = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++) {
      const [dx, dy] = offset(i, j);
      positions.push(i / n + dx, j / n + dy, 0);
    }
  }
  const faces = [];
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) faces.push(j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i);
  return { positions, mesh: Mesh.fromArrays(positions, new Uint32Array(n * n).fill(4), faces) };
}

test("covariantDerivative is row = derivative direction, exact for linear fields on planar polygons", () => {
  // u = (a x + b y, c x + d y, 0) on a jittered planar quad grid: on every
  // face ∂u/∂x = (a, c) and ∂u/∂y = (b, d), so the row-major tensor is
  // [[a, c, 0], [b, d, 0], [0, 0, 0]].
  const n = 8;
  const inner = (i, j) => i > 0 && i < n && j > 0 && j < n;
  const { positions, mesh } = planarQuadGrid(n, (i, j) => (inner(i, j) ? [0.03 * Math.sin(7 * i + 3 * j), 0.03 * Math.cos(5 * i - 2 * j)] : [0, 0]));
  const [a, b, c, d] = [0.7, -1.3, 2.1, 0.4];
  const u = new Float64Array(positions.length);
  for (let v = 0; v < mesh.vertexCount; v++) u.set([a * positions[3 * v] + b * positions[3 * v + 1], c * positions[3 * v] + d * positions[3 * v + 1], 0], 3 * v);
  const grad = mesh.covariantDerivative(u);
  const expected = [a, c, 0, b, d, 0, 0, 0, 0];
  let worst = 0;
  for (let f = 0; f < mesh.faceCount; f++) for (let k = 0; k < 9; k++) worst = Math.max(worst, Math.abs(grad[9 * f + k] - expected[k]));
  assert.ok(worst < 1e-12, `off the linear field's derivative by ${worst}`);
  mesh.free();
});

test("shape operator curvatures and the covariant derivative", () => {
  const mesh = Mesh.fromObj(readFileSync(new URL("./meshes/hexaSphere.obj", import.meta.url), "utf8"));
  const { mean, gaussian } = mesh.faceCurvatures();
  assert.equal(mean.length, mesh.faceCount);
  const areas = mesh.faceAreas();
  const totalArea = areas.reduce((s, a) => s + a, 0);
  const avg = (q) => q.reduce((s, v, f) => s + v * areas[f], 0) / totalArea; // area-weighted
  // hexaSphere is a sphere of radius r ≈ 0.996: H ≈ 1/r, K ≈ 1/r².
  const pos = mesh.positions();
  let r = 0;
  for (let v = 0; v < mesh.vertexCount; v++) r += Math.hypot(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]) / mesh.vertexCount;
  assert.ok(Math.abs(avg(mean) * r - 1) < 0.01 && Math.abs(avg(gaussian) * r * r - 1) < 0.02, `${avg(mean) * r} ${avg(gaussian) * r * r}`);
  const vertex = mesh.principalCurvatures();
  assert.equal(vertex.k1.length, mesh.vertexCount);
  assert.equal(vertex.d1.length, 3 * mesh.vertexCount);
  assert.ok(vertex.k1.every((k, i) => k >= vertex.k2[i]));
  // A rotation field about z: its covariant derivative is antisymmetric (a Killing field).
  const p = mesh.positions();
  const u = new Float64Array(p.length);
  for (let v = 0; v < mesh.vertexCount; v++) u.set([-p[3 * v + 1], p[3 * v], 0], 3 * v);
  const grad = mesh.covariantDerivative(u);
  assert.equal(grad.length, 9 * mesh.faceCount);
  let sym = 0, total = 0;
  for (let f = 0; f < mesh.faceCount; f++) {
    const m = grad.subarray(9 * f, 9 * f + 9);
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) {
      sym += (m[3 * i + j] + m[3 * j + i]) ** 2 / 4;
      total += m[3 * i + j] ** 2;
    }
  }
  assert.ok(sym < 0.01 * total, `symmetric part ${sym} of ${total}`);
  assert.throws(() => mesh.covariantDerivative(u.subarray(3)), /expected 3 values per vertex/);
  mesh.free();
});

test("direction fields, singularities, geodesics and interpolation", () => {
  const mesh = Mesh.fromObj(readFileSync(new URL("./meshes/hexaSphere.obj", import.meta.url), "utf8"));
  const V = mesh.vertexCount;
  const normals = mesh.vertexNormals();
  for (const degree of [1, 2, 4, 6]) {
    const field = mesh.smoothestDirectionField({ degree });
    assert.equal(field.length, 3 * V);
    const { indices } = mesh.directionFieldSingularities(field, degree);
    const sum = indices.reduce((s, x) => s + x, 0);
    assert.ok(Math.abs(sum - 2) < 1e-9, `n = ${degree}: index sum ${sum}`);
  }
  const constrained = mesh.smoothestDirectionField({ degree: 4, constraints: [{ vertex: 5, direction: [0, 0, 1] }] });
  const n = normals.subarray(15, 18);
  const d = [0, 0, 1].map((c, k) => c - n[k] * n[2]);
  const len = Math.hypot(...d);
  for (let k = 0; k < 3; k++) assert.ok(Math.abs(constrained[15 + k] - d[k] / len) < 1e-12);
  assert.throws(() => mesh.smoothestDirectionField({ degree: 0 }), /degree/);
  assert.throws(() => mesh.smoothestDirectionField({ degre: 4 }), /unknown option 'degre'/);
  assert.throws(() => mesh.smoothestDirectionField({ constraints: [{ vertex: 1e6, direction: [1, 0, 0] }] }), /does not exist/);
  const dist = mesh.geodesicDistance([0, 10]);
  assert.equal(dist[0], 0);
  assert.equal(dist[10], 0);
  assert.ok(dist.every((x) => x >= -1e-9 && x < 3.2));
  assert.throws(() => mesh.geodesicDistance([]), /at least one source/);
  assert.throws(() => mesh.geodesicDistance([0], { timeFactor: -1 }), /time factor/);
  const z = mesh.interpolateScalars([0, 1], [1, -1]);
  assert.equal(z.length, V);
  assert.equal(z[0], 1);
  const w = mesh.interpolateVectors([0], [normals[1], -normals[0], 0]);
  assert.equal(w.length, 3 * V);
  assert.throws(() => mesh.interpolateScalars([0, 1], [1]), /2 vertices but 1 values/);
  // The kept interpolator answers new values as a fresh mesh does; both solvers agree.
  const moved = mesh.interpolateScalars([0, 1], [2, 0.5]);
  const fresh = Mesh.fromObj(mesh.toObj());
  assert.deepEqual(moved, fresh.interpolateScalars([0, 1], [2, 0.5]));
  const amg = fresh.interpolateScalars([0, 1], [2, 0.5], 1, "amg");
  assert.ok(amg.every((x, i) => Math.abs(x - moved[i]) < 1e-9));
  assert.deepEqual(mesh.interpolateVectors([0], [0, 1, 1]), fresh.interpolateVectors([0], [0, 1, 1], 1, "direct"));
  assert.throws(() => mesh.interpolateScalars([0], [1], 1, "lu"), /unknown solver 'lu'/);
  assert.equal(mesh.interpolateScalars([0, 1], [2, 0.5])[1], 0.5);
  fresh.free();
  mesh.free();
});

test("three.js BufferGeometry arrays: display triangles, polygon edges, and back", () => {
  const mesh = Mesh.fromObj(spot);
  const g = bufferGeometryArrays(mesh);
  const sizes = mesh.faceSizes();
  const triangles = sizes.reduce((s, n) => s + n - 2, 0);
  assert.ok(g.position instanceof Float32Array && g.position.length === 3 * 188);
  assert.equal(g.normal.length, 3 * 188);
  assert.equal(g.index.length, 3 * triangles);
  assert.equal(g.triangleFaces.length, triangles);
  assert.equal(g.edges.length, 2 * mesh.edgeCount, "the wireframe is the polygon edges, never the diagonals");
  assert.equal(g.edgePositions.length, 6 * mesh.edgeCount);
  // Triangles of a face use only that face's vertices.
  const offsets = [0];
  for (const n of sizes) offsets.push(offsets.at(-1) + n);
  const fv = mesh.faceVertices();
  for (let t = 0; t < triangles; t++) {
    const f = g.triangleFaces[t];
    const own = new Set(fv.subarray(offsets[f], offsets[f + 1]));
    for (let k = 0; k < 3; k++) assert.ok(own.has(g.index[3 * t + k]));
  }
  const flat = bufferGeometryArrays(mesh, { flat: true });
  assert.equal(flat.index, null);
  assert.equal(flat.position.length, 9 * triangles);
  assert.equal(flat.vertexOf.length, 3 * triangles);
  assert.equal(flat.faceOf[0], flat.triangleFaces[0]);
  // Back from a triangle soup with duplicated seam vertices.
  const soup = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]);
  const back = meshFromBufferGeometryArrays(soup);
  assert.equal(back.vertexCount, 4);
  assert.equal(back.faceCount, 2);
  assert.equal(meshFromBufferGeometryArrays(soup, null, { mergeVertices: false }).vertexCount, 6);
  assert.throws(() => meshFromBufferGeometryArrays(soup, [0, 1, 9]), /index\[2\] = 9 is not a vertex/);
  assert.throws(() => meshFromBufferGeometryArrays([0, 0]), /not a multiple of 3/);
  mesh.free();
});

test("deformationGradients are row r = ∂Y/∂x_r, and poissonEditing reads them so: an affine pose of a planar grid", () => {
  // Y = A x on the plane z = 0: on every face the rows for x and y are
  // (A₀₀, A₁₀, A₂₀) and (A₀₁, A₁₁, A₂₁), and the normal row is zero.
  const { positions, mesh } = planarQuadGrid(6, (i, j) => [0.02 * Math.sin(3 * i * j), 0]);
  const A = [[1.2, -0.4, 0.3], [0.5, 0.9, -0.7], [0.8, 0.1, 1.1]];
  const Y = new Float64Array(positions.length);
  for (let v = 0; v < mesh.vertexCount; v++) {
    for (let c = 0; c < 3; c++) Y[3 * v + c] = A[c][0] * positions[3 * v] + A[c][1] * positions[3 * v + 1] + A[c][2] * positions[3 * v + 2];
  }
  const G = mesh.deformationGradients(Y);
  const expected = [A[0][0], A[1][0], A[2][0], A[0][1], A[1][1], A[2][1], 0, 0, 0];
  let worst = 0;
  for (let f = 0; f < mesh.faceCount; f++) for (let k = 0; k < 9; k++) worst = Math.max(worst, Math.abs(G[9 * f + k] - expected[k]));
  assert.ok(worst < 1e-12, `off the affine pose's gradient by ${worst}`);
  // Its completed Jacobians, read back in the same layout, give the pose back (Eq. 21).
  const edited = mesh.poissonEditing(mesh.deformationGradients(Y, { complete: true }), { fixedVertices: [0], fixedPositions: Y.subarray(0, 3) });
  const drift = edited.reduce((m, y, i) => Math.max(m, Math.abs(y - Y[i])), 0);
  assert.ok(drift < 3e-14, `Poisson editing moves the affine pose by ${drift}`); // measured 1.5e-14
  mesh.free();
});

test("deformation gradients and Poisson editing (Eq. 21)", () => {
  const mesh = Mesh.fromObj(spot);
  const X = mesh.positions();
  const F = mesh.faceCount;
  const G = mesh.deformationGradients(X);
  assert.equal(G.length, 9 * F);
  for (let f = 0; f < F; f++) {
    const trace = G[9 * f] + G[9 * f + 4] + G[9 * f + 8];
    assert.ok(Math.abs(trace - 2) < 1e-9, `G_f X_f is the tangent projector (trace 2), got ${trace}`);
  }
  const J = mesh.deformationGradients(X, { complete: true });
  for (let k = 0; k < J.length; k++) assert.ok(Math.abs(J[k] - (k % 9 % 4 === 0 ? 1 : 0)) < 1e-9);
  const Y = mesh.poissonEditing(J);
  const scale = Math.max(...X.map(Math.abs));
  assert.ok(X.every((x, i) => Math.abs(x - Y[i]) < 1e-8 * scale), "identity targets give the rest shape back");
  const pinned = mesh.poissonEditing(J, { fixedVertices: [0], fixedPositions: [X[0] + 1, X[1], X[2]] });
  assert.equal(pinned[0], X[0] + 1);
  assert.throws(() => mesh.poissonEditing(J.subarray(9)), /9 values per face/);
  assert.throws(() => mesh.poissonEditing(J, { fixedVertices: [0], fixedPositions: [1] }), /fixed coordinates/);
  assert.throws(() => mesh.poissonEditing(J, { stabilization: "none" }), /stabilization must be/);
  assert.throws(() => mesh.deformationGradients(X.subarray(3)), /expected 3 values per vertex/);
  mesh.free();
});

test("streamlines of a cross field cover the sphere and stay on it", () => {
  const mesh = Mesh.fromObj(readFileSync(new URL("./meshes/hexaSphere.obj", import.meta.url), "utf8"));
  const field = mesh.smoothestDirectionField({ degree: 4 });
  const { points, offsets } = mesh.fieldStreamlines(field, 4, { spacing: 0.08 });
  assert.ok(points instanceof Float32Array && offsets instanceof Uint32Array);
  assert.equal(offsets[0], 0);
  assert.equal(offsets.at(-1), points.length / 3);
  let total = 0;
  for (let k = 0; k + 1 < offsets.length; k++) {
    assert.ok(offsets[k + 1] - offsets[k] >= 2, `line ${k} has fewer than 2 points`);
    for (let i = offsets[k]; i + 1 < offsets[k + 1]; i++) {
      total += Math.hypot(points[3 * i + 3] - points[3 * i], points[3 * i + 4] - points[3 * i + 1], points[3 * i + 5] - points[3 * i + 2]);
    }
  }
  // Two families over the unit sphere at spacing 0.08: about 2 · 4π / 0.08 = 314 of line.
  const radius = Math.hypot(points[0], points[1], points[2]);
  assert.ok(total > 0.6 * 314 * radius ** 2 && total < 1.4 * 314 * radius ** 2, `total length ${total}`);
  assert.throws(() => mesh.fieldStreamlines(field, 4, {}), /spacing/);
  assert.throws(() => mesh.fieldStreamlines(field.subarray(3), 4, { spacing: 0.1 }), /per vertex/);
  assert.throws(() => mesh.fieldStreamlines(field, 4, { spacing: 0.1, density: 2 }), /unknown option 'density'/);
  assert.throws(() => mesh.fieldStreamlines(field, 4, { spacing: 0.1, maxSamples: NaN }), /maxSamples/);
  mesh.free();
});

test("isolines of the height cross each polygon at its levels", () => {
  const mesh = Mesh.fromObj(spot);
  const p = mesh.positions();
  const height = Float64Array.from({ length: mesh.vertexCount }, (_, v) => p[3 * v + 1]);
  const lines = mesh.isolines(height, 0.1);
  assert.ok(lines instanceof Float32Array && lines.length % 6 === 0 && lines.length > 60);
  for (let i = 1; i < lines.length; i += 3) {
    const level = Math.round(lines[i] / 0.1) * 0.1;
    assert.ok(Math.abs(lines[i] - level) < 1e-6, `point at height ${lines[i]} is on no level`);
  }
  assert.ok(mesh.isolines(height, 0.05).length > 1.8 * lines.length, "half the spacing, about twice the lines");
  assert.equal(mesh.isolines(height, 0.1, 3).length, 18);
  assert.throws(() => mesh.isolines(height.subarray(1), 0.1), /one value per vertex/);
  assert.throws(() => mesh.isolines(height, 0), /spacing/);
  const d = mesh.diagnostics();
  assert.equal(d.isSphere, true);
  assert.equal(d.isDisk, false);
  const { mesh: disk } = mesh.cutHole(0, 3);
  assert.equal(disk.diagnostics().isDisk, true);
  disk.free();
  mesh.free();
});

test("suggestive contours and silhouettes follow the camera", () => {
  const mesh = Mesh.fromObj(readFileSync(new URL("./meshes/spot_quadrangulated.obj", import.meta.url), "utf8"));
  const front = mesh.contours([0, 0.2, 3]);
  const side = mesh.contours([3, 0.2, 0], 0);
  assert.ok(front.silhouette instanceof Float32Array && front.silhouette.length % 6 === 0 && front.silhouette.length > 60);
  assert.ok(front.suggestive.length % 6 === 0 && front.suggestive.length > 0);
  assert.ok(front.silhouette.length !== side.silhouette.length || front.silhouette.some((x, i) => x !== side.silhouette[i]), "the silhouette moves with the camera");
  assert.ok(mesh.contours([0, 0.2, 3], 1e9).suggestive.length < front.suggestive.length, "the threshold trims");
  assert.throws(() => mesh.contours([0, 0]), /3 coordinates/);
  assert.throws(() => mesh.contours([0, NaN, 1]), /finite/);
  mesh.free();
});

/** The signed area of each face's parameter polygon (shoelace), uv 2 per vertex. */
function uvSignedAreas(mesh, uv) {
  const [sizes, ids] = [mesh.faceSizes(), mesh.faceVertices()];
  const areas = [];
  let start = 0;
  for (const n of sizes) {
    let twice = 0;
    for (let i = 0; i < n; i++) {
      const [a, b] = [ids[start + i], ids[start + ((i + 1) % n)]];
      twice += uv[2 * a] * uv[2 * b + 1] - uv[2 * b] * uv[2 * a + 1];
    }
    areas.push(twice / 2);
    start += n;
  }
  return areas;
}

test("Tutte and ARAP parameterizations of a disk, with distortion", () => {
  const mesh = Mesh.fromObj(readFileSync(new URL("./meshes/tetris.obj", import.meta.url), "utf8"));
  const tutte = mesh.tutteEmbedding();
  assert.equal(tutte.length, 2 * mesh.vertexCount);
  const { uv, iterations, energies, gradientNorm, linearIterations } = mesh.arapParameterization();
  assert.equal(uv.length, 2 * mesh.vertexCount);
  assert.ok(iterations > 0 && gradientNorm < 1e-4 && energies.at(-1) <= energies[0]);
  assert.equal(linearIterations, 0, "a small disk's global step is factored, not iterated");
  const iterated = mesh.arapParameterization({ solver: "amg" });
  assert.ok(iterated.linearIterations >= iterated.iterations, "at least one CG iteration per global step");
  assert.ok(Math.abs(iterated.energies.at(-1) - energies.at(-1)) <= 1e-6 * energies.at(-1), "both solvers reach the same minimum");
  assert.throws(() => mesh.arapParameterization({ solver: "cholmod" }), /unknown solver 'cholmod' \(expected "auto", "direct" or "amg"\)/);
  const { conformal, area } = mesh.parameterizationDistortion(uv);
  assert.equal(conformal.length, mesh.faceCount);
  assert.ok(conformal.every((c) => c >= 1 - 1e-9) && area.every((a) => a > 0));
  // No face flipped: every parameter polygon keeps its counter-clockwise turn
  // (σ₁σ₂ is unsigned and cannot tell).
  const flipped = uvSignedAreas(mesh, uv).filter((a) => !(a > 0)).length;
  assert.equal(flipped, 0, `${flipped} flipped faces`);
  assert.throws(() => Mesh.fromObj(spot).tutteEmbedding(), /one boundary loop, genus 0\); this mesh has 1 component\(s\), 0 boundary loop\(s\)/);
  assert.throws(() => mesh.parameterizationDistortion(uv.subarray(2)), /2 values per vertex/);
  mesh.free();
});

test("spectral conformal and projected Newton parameterizations of an opened closed mesh", () => {
  const closed = Mesh.fromObj(readFileSync(new URL("./meshes/hexaSphere.obj", import.meta.url), "utf8"));
  const { mesh, vertices, faces } = closed.cutHole(0, 100);
  assert.equal(vertices.length, mesh.vertexCount);
  assert.equal(faces.length, closed.faceCount - 100);
  assert.ok(vertices.every((v) => v < closed.vertexCount));
  const conformalMap = mesh.spectralConformal();
  assert.equal(conformalMap.uv.length, 2 * mesh.vertexCount);
  const { conformal, area } = mesh.parameterizationDistortion(conformalMap.uv);
  const weights = mesh.faceAreas();
  const total = weights.reduce((s, a) => s + a, 0);
  const meanConformal = conformal.reduce((s, c, f) => s + c * weights[f], 0) / total;
  assert.ok(area.every((a) => a > 0) && meanConformal < 1.1, `mean quasi-conformal distortion ${meanConformal}`);
  assert.ok(uvSignedAreas(mesh, conformalMap.uv).every((a) => a > 0), "the spectral map flips no face");
  // Factored by default (no CG); multigrid CG reaches the same eigenvalue.
  const iterated = mesh.spectralConformal({ solver: "amg" });
  assert.equal(conformalMap.linearIterations, 0);
  assert.ok(iterated.linearIterations > 0);
  assert.ok(Math.abs(iterated.eigenvalue - conformalMap.eigenvalue) < 1e-8 * conformalMap.eigenvalue, `${iterated.eigenvalue} vs ${conformalMap.eigenvalue}`);
  assert.throws(() => mesh.spectralConformal({ solver: "lu" }), /unknown solver 'lu'/);
  const newton = mesh.minimizeDistortion({ energy: "symmetric-dirichlet" });
  assert.ok(newton.iterations < 100 && newton.gradientNorm < 1e-4);
  assert.ok(newton.energies.every((e, i) => i === 0 || e < newton.energies[i - 1]), "monotone decrease");
  assert.ok(uvSignedAreas(mesh, newton.uv).every((a) => a > 0), "projected Newton flips no face");
  assert.throws(() => mesh.minimizeDistortion({ energy: "dirichlet" }), /unknown energy "dirichlet"/);
  assert.throws(() => mesh.minimizeDistortion({ initial: [0, 1] }), /2 values per vertex/);
  assert.throws(() => mesh.spectralConformal({ area: "boundary" }), /unknown area term/);
  assert.throws(() => closed.spectralConformal(), /0 boundary loop/);
  assert.throws(() => closed.cutHole(closed.faceCount, 3), /out of range/);
  closed.free();
  mesh.free();
});

test("toObj round-trips polygons and displayTriangles cover every polygon", () => {
  const mesh = Mesh.fromObj(readFileSync(new URL("./meshes/hexaSphere.obj", import.meta.url), "utf8"));
  const again = Mesh.fromObj(mesh.toObj());
  assert.deepEqual(Array.from(again.faceSizes()), Array.from(mesh.faceSizes()));
  assert.deepEqual(Array.from(again.faceVertices()), Array.from(mesh.faceVertices()));
  const p = mesh.positions();
  assert.ok(again.positions().every((x, i) => Math.abs(x - p[i]) <= 1e-12 * Math.max(1, Math.abs(p[i]))));
  const { indices, triangleFaces } = mesh.displayTriangles();
  const sizes = mesh.faceSizes();
  assert.equal(triangleFaces.length, sizes.reduce((s, n) => s + n - 2, 0), "n − 2 triangles per polygon");
  assert.equal(indices.length, 3 * triangleFaces.length);
  assert.ok(indices.every((v) => v < mesh.vertexCount));
  again.free();
  mesh.free();
});
