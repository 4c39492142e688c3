// Times polyddg (wasm in Node) on one OBJ file and prints JSON, for
// time_peers.py: the unconstrained smoothest 4-field, the first geodesic query
// on a fresh mesh, later queries (median of 5) and the distances from vertex 0
// of a fresh mesh's first query (later queries may lengthen the kept heat time).
// Usage: node time-ours.mjs mesh.obj
import { readFileSync } from "node:fs";
import { init, Mesh } from "../../index.js";

await init();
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
