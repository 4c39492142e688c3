// Calls before `await init()` throw an Error that says what to do.
import { test } from "node:test";
import assert from "node:assert/strict";
import { init, Mesh, prepareSolver, solveSymmetric, wasmMemoryBytes, meshFromBufferGeometryArrays } from "polyddg";

test("calls before init() explain themselves, and work after it", async () => {
  assert.throws(() => Mesh.fromObj("v 0 0 0\n"), /call `await init\(\)` before Mesh.fromObj/);
  assert.throws(() => Mesh.fromArrays([], [], []), /before Mesh.fromArrays/);
  assert.throws(() => solveSymmetric({}, []), /before solveSymmetric/);
  assert.throws(() => prepareSolver({}), /before prepareSolver/);
  assert.throws(() => wasmMemoryBytes(), /before wasmMemoryBytes/);
  assert.throws(() => meshFromBufferGeometryArrays([0, 0, 0]), /before meshFromBufferGeometryArrays/);
  await init();
  assert.equal(Mesh.fromObj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").faceCount, 1);
});
