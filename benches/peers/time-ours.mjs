// Times polyddg (wasm in Node) on one OBJ file and prints JSON, for
// time_peers.py: the unconstrained smoothest 4-field, the first geodesic query
// on a fresh mesh, later queries (median of 5) and the distances from vertex 0
// of a fresh mesh's first query (later queries may lengthen the kept heat time).
// Before timing, each call runs once on a small generated sphere: V8 compiles a
// wasm module lazily and optimizes its hot functions later, so a process's
// first calls run unoptimized code (a 3k-vertex field: about 150 ms cold
// against 35 ms warm), which would time the engine rather than the library.
// Usage: node time-ours.mjs mesh.obj
import { readFileSync } from "node:fs";
import { init, Mesh } from "../../index.js";
import { cubeSphere } from "../../tests/support/generated.mjs";

await init();
{
  const { positions, sizes, faces } = cubeSphere(24);
  const warm = Mesh.fromArrays(positions, sizes, faces);
  for (let i = 0; i < 3; i++) {
    warm.smoothestDirectionField({ degree: 4 });
    warm.geodesicDistance([i]);
  }
  warm.free();
}
const text = readFileSync(process.argv[2], "utf8");
const seconds = (f) => {
  const t = performance.now();
  f();
  return (performance.now() - t) / 1e3;
};
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const fresh = (call) => {
  const mesh = Mesh.fromObj(text);
  const s = seconds(() => call(mesh));
  mesh.free();
  return s;
};
const field = median([0, 1, 2].map(() => fresh((m) => m.smoothestDirectionField({ degree: 4 }))));
const geodesicFirst = median([0, 1, 2].map(() => fresh((m) => m.geodesicDistance([0]))));
const mesh = Mesh.fromObj(text);
const distances = mesh.geodesicDistance([0]);
mesh.geodesicDistance([1]);
const V = mesh.vertexCount;
const geodesicLater = median([1, 2, 3, 4, 5].map((q) => seconds(() => mesh.geodesicDistance([(q * 7919) % V]))));
process.stdout.write(JSON.stringify({ field, geodesicFirst, geodesicLater, distances: Array.from(distances) }));
mesh.free();
