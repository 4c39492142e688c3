// Writes the benchmarks' generated scan-like mesh (Blub subdivided twice,
// noise, three holes; tests/support/generated.mjs) as OBJ.
// Usage: node write-scan-like.mjs out.obj
import { readFileSync, writeFileSync } from "node:fs";
import { init, Mesh } from "../../index.js";
import { scanLikeObj } from "../../tests/support/generated.mjs";

await init();
writeFileSync(process.argv[2], scanLikeObj(Mesh, readFileSync(new URL("../../meshes/blub_quadrangulated.obj", import.meta.url), "utf8")));
