// One workload in a fresh Node process, for the cold-start table of
// benches/wasm.mjs: the time of the process's first call, and of the same
// call on a fresh mesh right after. The first call also waits for the engine
// to compile the code it runs (V8 compiles WebAssembly lazily and optimizes a
// function only after it has run a while) and for the operating system to
// provide the memory it touches for the first time; the second does not.
// Usage: node cold-start.mjs field-10k|field-100k|geodesic-100k; prints JSON.
import { init, Mesh } from "../index.js";
import { cubeSphere } from "../tests/support/generated.mjs";

const workloads = {
  "field-10k": [41, (m) => m.smoothestDirectionField({ degree: 4 })],
  "field-100k": [129, (m) => m.smoothestDirectionField({ degree: 4 })],
  "geodesic-100k": [129, (m) => m.geodesicDistance([0])],
};
const [n, call] = workloads[process.argv[2]];
await init();
const { positions, sizes, faces } = cubeSphere(n);
const seconds = [0, 1].map(() => {
  const mesh = Mesh.fromArrays(positions, sizes, faces);
  const start = performance.now();
  call(mesh);
  const s = (performance.now() - start) / 1e3;
  mesh.free();
  return s;
});
process.stdout.write(JSON.stringify({ vertices: positions.length / 3, first: seconds[0], again: seconds[1] }));
