// Writes polyddg's Laplacian (λ = 1) and gradient of an OBJ file as JSON (CSR
// arrays), for compare_lagrange.py. Usage: node export-operators.mjs mesh.obj
import { readFileSync } from "node:fs";
import { init, Mesh } from "../../index.js";

await init();
const mesh = Mesh.fromObj(readFileSync(process.argv[2], "utf8"));
const csr = (m) => ({ rows: m.rows, cols: m.cols, indptr: Array.from(m.indptr), indices: Array.from(m.indices), values: Array.from(m.values) });
process.stdout.write(JSON.stringify({ laplacian: csr(mesh.laplacian(1)), gradient: csr(mesh.gradient()), meanCurvature: Array.from(mesh.meanCurvature()) }));
mesh.free();
