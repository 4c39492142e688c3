// Packs the npm package, installs the tarball into a fresh temporary app and
// runs the node:test suites there, so the tests see exactly what users get.
import { execFileSync } from "node:child_process";
import { cpSync, mkdtempSync, readdirSync, rmSync, writeFileSync } from "node:fs";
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
