// Inputs a real app sends, through the installed package: each gets a value or
// an Error that names the problem, and everything keeps working afterwards.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { pathToFileURL } from "node:url";
import { createRequire } from "node:module";
import { init, Mesh, prepareSolver, solveSymmetric, bufferGeometryArrays, meshFromBufferGeometryArrays, __panicForTesting } from "polyddg";

const wasmPath = createRequire(import.meta.url).resolve("polyddg/polyddg_bg.wasm");
const spot = readFileSync(new URL("./meshes/spot_control_mesh.obj", import.meta.url), "utf8");

test("init reads a path or a file URL in Node, and a different second input is refused", async () => {
  await init(pathToFileURL(wasmPath));
  await init(pathToFileURL(wasmPath)); // the same input again
  await init(); // no input: the one already loaded
  await assert.rejects(init("/somewhere/else.wasm"), /already called with file:.*a different input is not used/);
  assert.equal(Mesh.fromObj(spot).vertexCount, 188);
});

/** A grid Laplacian plus mass (SPD) as a plain CSR object. */
function gridSystem(n) {
  const grid = [];
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) grid.push(i, j, 0);
  const faces = [];
  for (let j = 0; j < n; j++) for (let i = 0; i < n; i++) faces.push(j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i);
  const mesh = Mesh.fromArrays(new Float64Array(grid), new Uint32Array(n * n).fill(4), new Uint32Array(faces));
  const L = mesh.laplacian();
  const areas = mesh.vertexAreas();
  for (let r = 0; r < L.rows; r++) for (let k = L.indptr[r]; k < L.indptr[r + 1]; k++) if (L.indices[k] === r) L.values[k] += areas[r];
  mesh.free();
  return L;
}

test("malformed CSR matrices are refused with the problem named", async () => {
  await init();
  const ok = { rows: 2, cols: 2, indptr: [0, 1, 2], indices: [0, 1], values: [2, 4] };
  assert.ok(solveSymmetric(ok, [2, 4]).x.every((v) => Math.abs(v - 1) < 1e-9));
  const cases = [
    [{ indptr: [4, 5, 6] }, /indptr must start at 0/],
    [{ indptr: [0, 2, 1] }, /indptr decreases at row 1/],
    [{ indices: [0, 7] }, /row 1 has column index 7/],
    [{ indptr: [0, 2, 2], indices: [1, 0] }, /unsorted column index/],
    [{ indptr: [0, 2, 2], indices: [1, 1] }, /duplicate column index/],
    [{ values: [1, NaN] }, /entry \(1, 1\) is NaN/],
    [{ indices: [0, -1] }, /indices\[1\] = -1 is not a valid index/],
    [{ indices: [0, 1.5] }, /indices\[1\] = 1.5 is not a valid index/],
    [{ rows: -1 }, /'rows' must be a non-negative integer/],
  ];
  for (const [change, expected] of cases) {
    assert.throws(() => solveSymmetric({ ...ok, ...change }, [1, 1]), expected);
    assert.throws(() => prepareSolver({ ...ok, ...change }), expected);
  }
  // A large matrix whose indptr is offset used to be read out of bounds.
  const A = gridSystem(30);
  const shifted = { ...A, indptr: A.indptr.map((p) => p + 4) };
  assert.throws(() => solveSymmetric(shifted, new Float64Array(A.rows).fill(1)), /indptr must start at 0/);
  assert.ok(solveSymmetric(A, new Float64Array(A.rows).fill(1)).residual < 1e-10);
});

test("non-symmetric matrices are refused; row-replaced Dirichlet systems get advice", async () => {
  await init();
  const A = gridSystem(12);
  const skew = { ...A, values: Float64Array.from(A.values) };
  // Add a skew part to one off-diagonal entry of row 3.
  let k = A.indptr[3];
  while (A.indices[k] === 3) k++;
  skew.values[k] += 0.01;
  assert.throws(() => solveSymmetric(skew, new Float64Array(A.rows).fill(1)), /not symmetric: entry \(2, 3\) is -1 but \(3, 2\) is -0.99/);
  assert.throws(() => prepareSolver(skew), /not symmetric/);
  // Rows 0..12 replaced by identity rows.
  const indptr = [0];
  const indices = [];
  const values = [];
  for (let r = 0; r < A.rows; r++) {
    if (r <= 12) {
      indices.push(r);
      values.push(1);
    } else {
      for (let q = A.indptr[r]; q < A.indptr[r + 1]; q++) {
        indices.push(A.indices[q]);
        values.push(A.values[q]);
      }
    }
    indptr.push(indices.length);
  }
  const dirichlet = { rows: A.rows, cols: A.cols, indptr, indices, values };
  const error = (() => {
    try {
      solveSymmetric(dirichlet, new Float64Array(A.rows).fill(1));
    } catch (e) {
      return e;
    }
  })();
  assert.ok(error instanceof Error);
  assert.match(error.message, /Dirichlet condition replaces rows.*eliminate the fixed unknowns/);
  assert.doesNotMatch(error.message, /constant nullspace/);
});

test("a zero right-hand side returns zero at once, warm start or not", async () => {
  await init();
  const A = gridSystem(20);
  const zeros = new Float64Array(A.rows);
  const guess = Float64Array.from({ length: A.rows }, (_, i) => Math.sin(i));
  const direct = solveSymmetric(A, zeros, { initialGuess: guess });
  assert.equal(direct.iterations, 0);
  assert.ok(direct.x.every((v) => v === 0));
  const solver = prepareSolver(A);
  solver.solve(new Float64Array(A.rows).fill(1));
  const again = solver.solve(zeros);
  assert.equal(again.iterations, 0);
  assert.ok(again.x.every((v) => v === 0));
  solver.free();
});

test("weakly coupled systems set up fast with the default multigrid", async () => {
  await init();
  // A 30,000-unknown diagonal matrix: its dense coarse factorization would need 7 GB.
  const n = 30000;
  const diagonal = { rows: n, cols: n, indptr: Uint32Array.from({ length: n + 1 }, (_, i) => i), indices: Uint32Array.from({ length: n }, (_, i) => i), values: Float64Array.from({ length: n }, (_, i) => 1 + (i % 5)) };
  const result = solveSymmetric(diagonal, new Float64Array(n).fill(1));
  assert.ok(result.iterations <= 1 && Math.abs(result.x[4] - 0.2) < 1e-12);
});

test("options are checked on every path: unknown names and invalid values throw", async () => {
  await init();
  const mesh = Mesh.fromObj(spot);
  assert.throws(() => mesh.smoothestDirectionField({ degree: 4, tolerence: 1e-6 }), /unknown option 'tolerence'/);
  assert.throws(() => mesh.smoothestDirectionField({ degree: 4, alignmentWeight: -1 }), /alignment weight must be a positive number/);
  assert.throws(() => mesh.smoothestDirectionField({ degree: 4, tolerance: 2 }), /tolerance must be in \(0, 1\)/);
  assert.throws(() => mesh.smoothestDirectionField({ degree: 4, constraints: [{ vertex: 0, direction: [1, 0, 0], weight: 1 }] }), /constraint \[0\]: unknown key 'weight' \(known: vertex, direction\)/);
  assert.throws(() => mesh.smoothestDirectionField("degree 4"), /expected an object, got a string/);
  assert.throws(() => mesh.geodesicDistance([0], { timefactor: 2 }), /unknown option 'timefactor'/);
  assert.throws(() => mesh.poissonEditing(new Float64Array(9 * mesh.faceCount), { lamda: 1 }), /unknown option 'lamda'/);
  assert.throws(() => mesh.deformationGradients(mesh.positions(), { completed: true }), /unknown option 'completed'/);
  assert.throws(() => solveSymmetric({ rows: 1, cols: 1, indptr: [0, 1], indices: [0], values: [1] }, [1], { tolerence: 1 }), /unknown option 'tolerence'/);
  // The eigen path honours tolerance: a loose one takes fewer iterations of the same field.
  const loose = mesh.smoothestDirectionField({ degree: 4, tolerance: 0.1 });
  const tight = mesh.smoothestDirectionField({ degree: 4, tolerance: 1e-8 });
  assert.equal(loose.length, tight.length);
  assert.notDeepEqual(Array.from(loose), Array.from(tight));
  mesh.free();
});

test("index parameters given -1, 1.5 or NaN as plain numbers throw instead of wrapping", async () => {
  await init();
  const positions = [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0];
  assert.throws(() => Mesh.fromArrays(positions, [4], [0, 1, 2, -1]), /faceVertices\[3\] = -1 is not a valid index/);
  assert.throws(() => Mesh.fromArrays(positions, [4.5], [0, 1, 2, 3]), /faceSizes\[0\] = 4.5/);
  assert.throws(() => Mesh.fromArrays(positions, "4", [0, 1, 2, 3]), /faceSizes must be a Uint32Array or an array/);
  const mesh = Mesh.fromArrays(positions, [4], [0, 1, 2, 3]);
  assert.throws(() => mesh.geodesicDistance([-1]), /sources\[0\] = -1/);
  assert.throws(() => mesh.geodesicDistance([NaN]), /sources\[0\] = NaN/);
  assert.throws(() => mesh.interpolateScalars([1.5], [1]), /vertices\[0\] = 1.5/);
  assert.throws(() => mesh.cutHole(-1, 1), /seed must be a non-negative integer/);
  assert.throws(() => mesh.directionFieldSingularities(new Float64Array(12), 1.5), /degree must be a non-negative integer/);
  assert.equal(mesh.geodesicDistance([0])[0], 0);
  mesh.free();
});

test("meshFromBufferGeometryArrays checks its index and drops collapsed triangles", async () => {
  await init();
  const position = [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0];
  assert.throws(() => meshFromBufferGeometryArrays(position, [0, 1, -1]), /index\[2\] = -1 is not a vertex/);
  assert.throws(() => meshFromBufferGeometryArrays(position, [0, 1, NaN]), /index\[2\] = NaN is not a vertex/);
  assert.throws(() => meshFromBufferGeometryArrays(position, [0, 1, 9]), /index\[2\] = 9 is not a vertex/);
  // Vertex 4 duplicates vertex 1: triangle (1, 4, 3) collapses after the merge.
  const mesh = meshFromBufferGeometryArrays(position, [0, 1, 2, 1, 4, 3, 1, 3, 2]);
  assert.equal(mesh.droppedTriangles, 1);
  assert.equal(mesh.faceCount, 2);
  assert.equal(mesh.vertexCount, 4);
  mesh.free();
});

test("free twice, use after free and a mesh of another copy of the package give clear errors", async () => {
  await init();
  const mesh = Mesh.fromObj(spot);
  mesh.free();
  assert.throws(() => mesh.free(), /this Mesh was already freed/);
  assert.throws(() => mesh.vertexAreas(), /this Mesh was freed with free\(\)/);
  assert.throws(() => mesh.vertexCount, /this Mesh was freed/);
  const solver = prepareSolver({ rows: 1, cols: 1, indptr: [0, 1], indices: [0], values: [1] });
  solver.free();
  assert.throws(() => solver.solve([1]), /this PreparedSolver was freed/);
  assert.throws(() => bufferGeometryArrays({ positions: () => new Float64Array() }), /expects a Mesh created by this copy of polyddg/);
  assert.equal(Mesh.fromObj(spot).vertexCount, 188);
});

test("an internal panic becomes a readable Error; the mesh then refuses calls; everything else works", async () => {
  await init();
  assert.throws(() => __panicForTesting("module level"), (e) => e instanceof Error && /internal error in __panicForTesting: deliberate test panic: module level \(at src\/wasm\/mod\.rs:\d+:\d+\)/.test(e.message));
  const victim = Mesh.fromObj(spot);
  const bystander = Mesh.fromObj(spot);
  assert.throws(() => victim.__panicForTesting(), /internal error in Mesh.__panicForTesting: deliberate test panic inside a mesh call \(at src\/wasm\/mesh\.rs/);
  assert.throws(() => victim.smoothestDirectionField({ degree: 4 }), /This object can no longer be used; create it again/);
  assert.throws(() => victim.vertexCount, /can no longer be used/);
  // Other meshes, new meshes and the solvers keep working.
  assert.equal(bystander.smoothestDirectionField({ degree: 4 }).length, 3 * 188);
  const fresh = Mesh.fromObj(spot);
  assert.equal(fresh.meanCurvature().length, 188);
  assert.ok(solveSymmetric(gridSystem(8), new Float64Array(81).fill(1)).residual < 1e-10);
  bystander.free();
  fresh.free();
});

test("operators and curvatures follow the coordinates' scale exactly, from 1e-300 to 1e300", () => {
  const reference = Mesh.fromObj(spot);
  const X = reference.positions();
  const normals = reference.vertexNormals();
  // A fixed tangent field: (1, 0, 0) projected on the tangent planes (dimensionless, the same at every scale).
  const u = new Float64Array(X.length);
  for (let v = 0; v < X.length / 3; v++) {
    const n = normals.subarray(3 * v, 3 * v + 3);
    u.set([1 - n[0] * n[0], -n[0] * n[1], -n[0] * n[2]], 3 * v);
  }
  // [name, the values, the power of the scale they carry]
  const outputs = (mesh, s) => {
    const principal = mesh.principalCurvatures();
    const face = mesh.faceCurvatures();
    const Y = mesh.positions();
    return [
      ["vertexAreas", mesh.vertexAreas(), 2],
      ["faceAreas", mesh.faceAreas(), 2],
      ["vertexNormals", mesh.vertexNormals(), 0],
      ["laplacian", mesh.laplacian().values, 0],
      ["gradient", mesh.gradient().values, -1],
      ["meanCurvature", mesh.meanCurvature(), -1],
      ["faceCurvatures.mean", face.mean, -1],
      ["faceCurvatures.gaussian", face.gaussian, -2],
      ["principalCurvatures.k1", principal.k1, -1],
      ["principalCurvatures.k2", principal.k2, -1],
      ["principalCurvatures.gaussian", principal.gaussian, -2],
      ["covariantDerivative", mesh.covariantDerivative(u), -1],
      ["deformationGradients", mesh.deformationGradients(Y), 0],
      ["poissonEditing", mesh.poissonEditing(mesh.deformationGradients(Y, { complete: true }), { fixedVertices: [0], fixedPositions: Y.subarray(0, 3) }), 1],
    ];
  };
  const expected = outputs(reference, 1);
  let [worst, checked] = [0, 0];
  for (const s of [1e-300, 1e-200, 1e-100, 1e100, 1e200, 1e300]) {
    const mesh = Mesh.fromArrays(X.map((x) => x * s), reference.faceSizes(), reference.faceVertices());
    const got = outputs(mesh, s);
    got.forEach(([name, values, power], k) => {
      const want = expected[k][1];
      assert.equal(values.length, want.length, `${name} at scale ${s}`);
      // Relative to the largest magnitude, after dividing out s^power, where
      // the scaled values are representable (areas at 1e±300 are not).
      const unit = Math.pow(s, power);
      const largest = Math.max(...Array.from(want, Math.abs));
      if (!(largest * unit > 1e-290 && largest * unit < 1e290)) return;
      checked++;
      let error = 0;
      for (let i = 0; i < want.length; i++) error = Math.max(error, Math.abs(values[i] / unit - want[i]));
      error /= largest;
      worst = Math.max(worst, error);
      assert.ok(error < 3e-13, `${name} at scale ${s}: relative error ${error}`);
    });
    const d = mesh.diagnostics();
    assert.equal(d.degenerateFaces.count, 0, `no face is degenerate at scale ${s}`);
    assert.deepEqual(d.problems, reference.diagnostics().problems);
    const cleaned = mesh.cleaned();
    assert.equal(cleaned.removedFaces, 0);
    assert.deepEqual(cleaned.mesh.positions(), mesh.positions(), `cleaning keeps the positions at scale ${s}`);
    cleaned.mesh.free();
    mesh.free();
  }
  console.log(`worst relative error over ${checked} checks: ${worst.toExponential(1)}`);
  assert.equal(checked, 54, "outputs checked where their scaled values are representable");
  reference.free();
});
