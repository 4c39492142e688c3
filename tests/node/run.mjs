// Packs the npm package, installs the tarball into a fresh temporary app and
// runs the node:test suites there, so the tests see exactly what users get.
import { execFileSync } from "node:child_process";
import { cpSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { gzipSync } from "node:zlib";
import { tmpdir } from "node:os";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const root = join(here, "..", "..");
const app = mkdtempSync(join(tmpdir(), "polyddg-app-"));
const run = (cmd, args, cwd) => execFileSync(cmd, args, { cwd, stdio: ["ignore", "pipe", "inherit"] }).toString();
try {
  const packed = JSON.parse(run("npm", ["pack", "--json", "--pack-destination", app], root));
  const tarball = join(app, packed[0].filename);
  console.log(`packed ${packed[0].filename}: ${packed[0].files.length} files, ${(packed[0].size / 1024).toFixed(0)} KiB`);
  // Exactly the files users need: no tests, sources, meshes or build output.
  const files = packed[0].files.map((f) => f.path).sort();
  const expected = ["CHANGELOG.md", "LICENSE", "README.md", "index.d.ts", "index.js", "package.json", "pkg/polyddg.d.ts", "pkg/polyddg.js", "pkg/polyddg_bg.wasm", "pkg/polyddg_bg.wasm.d.ts"];
  if (JSON.stringify(files) !== JSON.stringify(expected)) throw new Error(`the package holds ${files.join(", ")}; expected ${expected.join(", ")}`);
  for (const f of packed[0].files) console.log(`  ${f.path}: ${(f.size / 1024).toFixed(1)} KiB`);
  // The README states these bounds.
  const wasm = packed[0].files.find((f) => f.path === "pkg/polyddg_bg.wasm").size;
  const gzipped = gzipSync(readFileSync(join(root, "pkg", "polyddg_bg.wasm")), { level: 9 }).length;
  console.log(`  pkg/polyddg_bg.wasm gzipped: ${(gzipped / 1024).toFixed(1)} KiB`);
  if (gzipped > 400 * 1024) throw new Error(`the wasm module is ${(gzipped / 1024).toFixed(0)} KiB gzipped, above the 400 KiB the README promises`);
  if (wasm > 1024 * 1024) throw new Error(`the wasm module is ${(wasm / 1024).toFixed(0)} KiB, above the 1 MiB the README promises`);
  if (packed[0].size > 500 * 1024) throw new Error(`the tarball is ${(packed[0].size / 1024).toFixed(0)} KiB, above the 500 KiB the README promises`);
  writeFileSync(join(app, "package.json"), JSON.stringify({ name: "polyddg-consumer", private: true, type: "module" }));
  run("npm", ["install", "--no-audit", "--no-fund", "--offline", tarball], app);
  const tests = readdirSync(here).filter((f) => f.endsWith(".test.mjs"));
  for (const t of tests) cpSync(join(here, t), join(app, t));
  cpSync(join(root, "meshes"), join(app, "meshes"), { recursive: true });
  // --expose-gc lets the memory test force collection, so FinalizationRegistry frees dropped meshes.
  execFileSync("node", ["--expose-gc", "--test", "--test-reporter=spec", ...tests], { cwd: app, stdio: "inherit" });
} finally {
  rmSync(app, { recursive: true, force: true });
}
