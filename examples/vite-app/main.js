// A bundled app: the package imported by name; Vite emits the wasm module as
// an asset and init() finds it, from any base path.
import { init, Mesh } from "polyddg";

const status = document.getElementById("status");
await init();
// A hexagon between six triangles: a small disk, flattened by the spectral conformal map.
const mesh = Mesh.fromArrays(
  [0, 0, 0.2, 1, 0, 0, 0.5, 0.87, 0, -0.5, 0.87, 0, -1, 0, 0, -0.5, -0.87, 0, 0.5, -0.87, 0],
  [3, 3, 3, 3, 3, 3],
  [0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5, 0, 5, 6, 0, 6, 1],
);
const { uv } = mesh.spectralConformal();
const { conformal } = mesh.parameterizationDistortion(uv);
const worst = Math.max(...conformal);
status.textContent = `${mesh.vertexCount} vertices flattened; worst quasi-conformal distortion σ₁/σ₂ = ${worst.toFixed(4)}`;
mesh.free();
