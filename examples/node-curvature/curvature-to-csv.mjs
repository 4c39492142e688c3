// Loads an OBJ file and prints its per-vertex mean curvature as CSV:
//   node curvature-to-csv.mjs mesh.obj > curvature.csv
// Vertices where the curvature is undefined (in no face, or touching only
// zero-area faces) get an empty value.
import { readFileSync } from "node:fs";
import { init, Mesh } from "polyddg";

const file = process.argv[2];
if (!file) {
  console.error("usage: node curvature-to-csv.mjs mesh.obj");
  process.exit(2);
}
await init();
let mesh;
try {
  mesh = Mesh.fromObj(readFileSync(file, "utf8"));
} catch (e) {
  console.error(`${file}: ${e.message}`); // e.g. "line 12: face refers to vertex 40, …"
  process.exit(1);
}
const positions = mesh.positions();
const H = mesh.meanCurvature();
const rows = ["vertex,x,y,z,mean_curvature"];
for (let v = 0; v < mesh.vertexCount; v++) {
  const [x, y, z] = positions.subarray(3 * v, 3 * v + 3);
  rows.push(`${v},${x},${y},${z},${Number.isFinite(H[v]) ? H[v] : ""}`);
}
process.stdout.write(rows.join("\n") + "\n");
console.error(`${file}: ${mesh.vertexCount} vertices, ${mesh.faceCount} faces; ${mesh.diagnostics().problems.length} problems`);
mesh.free();
