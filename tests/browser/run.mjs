// The four ways the package is consumed, from the packed tarball installed
// into a temporary app: a plain static page (import map, no bundler), a
// module Web Worker (typed arrays transferred), a Vite production build, all
// in headless Chromium (playwright-core with the system's /usr/bin/chromium);
// and `tsc --noEmit --strict` on an example TypeScript consumer.
import { execFileSync } from "node:child_process";
import { cpSync, mkdtempSync, rmSync, writeFileSync, readdirSync } from "node:fs";
import { tmpdir } from "node:os";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import assert from "node:assert/strict";
import { serve } from "../../scripts/serve.mjs";
import { checker, launchChromium } from "../support/harness.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const root = join(here, "..", "..");
const bin = (name) => join(root, "node_modules", ".bin", name);
const run = (cmd, args, cwd) => execFileSync(cmd, args, { cwd, stdio: ["ignore", "pipe", "inherit"] }).toString();
const app = mkdtempSync(join(tmpdir(), "polyddg-browser-"));
let browser;
let server;
const { check, failures } = checker();

try {
  const packed = JSON.parse(run("npm", ["pack", "--json", "--pack-destination", app], root));
  writeFileSync(join(app, "package.json"), JSON.stringify({ name: "polyddg-browser-consumer", private: true, type: "module" }));
  run("npm", ["install", "--no-audit", "--no-fund", "--offline", join(app, packed[0].filename)], app);
  cpSync(join(here, "app"), app, { recursive: true });
  cpSync(join(root, "meshes", "spot_quadrangulated.obj"), join(app, "spot_quadrangulated.obj"));

  await check("types: tsc --noEmit --strict on the example consumer", async () => {
    run(bin("tsc"), ["-p", join(app, "tsconfig.json")], app);
  });
  await check("vite build of an app that imports the package by name", async () => {
    run(bin("vite"), ["build", join(app, "vite"), "--base", "./", "--outDir", join(app, "vite-dist"), "--emptyOutDir", "--logLevel", "warn"], app);
    const assets = readdirSync(join(app, "vite-dist", "assets"));
    assert.ok(assets.some((f) => f.endsWith(".wasm")), `the wasm is emitted as an asset: ${assets}`);
  });

  server = await serve(app, 0);
  const base = `http://127.0.0.1:${server.address().port}`;
  browser = await launchChromium();
  const visit = async (path) => {
    const page = await browser.newPage();
    const errors = [];
    page.on("pageerror", (e) => errors.push(e.message));
    page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
    await page.goto(`${base}/${path}`);
    await page.waitForFunction(() => window.__result !== undefined, null, { timeout: 60_000 });
    const result = await page.evaluate(() => window.__result);
    await page.close();
    assert.equal(result.failed, undefined, result.failed);
    assert.deepEqual(errors, [], `page errors: ${errors}`);
    return result;
  };
  const common = (r) => {
    assert.equal(r.vertices, 2930);
    assert.equal(r.faces, 2928);
    assert.ok(r.meanH > 0.5 && r.meanH < 5, `mean curvature ${r.meanH}`);
    assert.equal(r.faceMeanLength, 2928);
    assert.equal(r.fieldLength, 3 * 2930);
    assert.ok(r.iterations > 0 && r.iterations < 60 && r.residual <= 1e-10 && r.preparedResidual <= 1e-10);
    assert.equal(r.triangles, 2 * 2928, "quads give two display triangles each");
    assert.equal(r.wireEdges, 5856);
    assert.match(r.error, /vertex/);
    assert.ok(r.stillWorks);
  };
  await check("plain static page with an import map", async () => common(await visit("static.html")));
  await check("module worker with transferable typed arrays", async () => {
    const r = await visit("worker.html");
    common(r);
    assert.ok(r.curvatureIsFloat64Array && r.curvatureLength === 2930 && r.sentBufferDetached);
    assert.ok(Math.abs(r.quadArea - Math.sqrt(1.02)) < 1e-12, `quad area ${r.quadArea}`);
  });
  await check("Vite production build, served from a subfolder", async () => common(await visit("vite-dist/index.html")));
} finally {
  await browser?.close();
  server?.close();
  rmSync(app, { recursive: true, force: true });
}
console.log(failures() === 0 ? "browser tests: all passed" : `browser tests: ${failures()} failed`);
process.exit(failures() === 0 ? 0 : 1);
