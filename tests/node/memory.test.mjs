// Meshes that are dropped without free() are reclaimed through
// FinalizationRegistry: wasm memory stays bounded.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { init, Mesh, wasmMemoryBytes } from "polyddg";

const spot = readFileSync(new URL("./meshes/spot_control_mesh.obj", import.meta.url), "utf8");
await init();

const settle = () => new Promise((resolve) => setTimeout(resolve, 10));

test("thousands of dropped meshes do not leak", async () => {
  assert.equal(typeof globalThis.gc, "function", "run with --expose-gc");
  // Warm up, then measure: each round creates 500 meshes with a Laplacian and drops them.
  let mesh = Mesh.fromObj(spot);
  mesh.laplacian();
  mesh = null;
  const rounds = 8;
  const sizes = [];
  for (let round = 0; round < rounds; round++) {
    for (let k = 0; k < 500; k++) {
      const m = Mesh.fromObj(spot);
      m.laplacian();
    }
    for (let k = 0; k < 3; k++) {
      globalThis.gc();
      await settle();
    }
    sizes.push(wasmMemoryBytes());
  }
  // 4000 meshes (each holds a cached Laplacian pattern) kept alive would need well over 100 MB.
  const growth = sizes[rounds - 1] - sizes[1];
  assert.ok(growth <= 4 * 1024 * 1024, `memory grew by ${growth} bytes over ${rounds - 2} rounds: ${sizes}`);
  assert.ok(sizes[rounds - 1] < 64 * 1024 * 1024, `memory ${sizes[rounds - 1]} bytes`);
});

test("explicit free() releases at once and the module keeps working", () => {
  const before = wasmMemoryBytes();
  for (let k = 0; k < 2000; k++) Mesh.fromObj(spot).free();
  assert.ok(wasmMemoryBytes() - before <= 1024 * 1024);
  assert.equal(Mesh.fromObj(spot).vertexCount, 188);
});
