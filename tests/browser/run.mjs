// The ways the package is consumed, from the packed tarball installed into a
// temporary app: a plain static page (import map, no bundler), a module Web
// Worker (typed arrays transferred), a Vite production build, all in headless
// Chromium (playwright-core with the system's /usr/bin/chromium);
// `tsc --noEmit --strict` on an example TypeScript consumer; and every
// example of examples/ (Node script, three.js static page, worker, Vite app),
// run as a user would and checked on what it shows.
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
  // The examples, laid out as in the repository: examples/ with the package and three.js in examples/node_modules.
  const examples = join(app, "examples");
  cpSync(join(root, "examples"), examples, { recursive: true, filter: (src) => !src.endsWith(".rs") });
  writeFileSync(join(examples, "package.json"), JSON.stringify({ name: "polyddg-examples", private: true, type: "module" }));
  run("npm", ["install", "--no-audit", "--no-fund", "--offline", join(app, packed[0].filename)], examples);
  cpSync(join(root, "node_modules", "three"), join(examples, "node_modules", "three"), { recursive: true });

  await check("types: tsc --noEmit --strict on the example consumer", async () => {
    run(bin("tsc"), ["-p", join(app, "tsconfig.json")], app);
  });
  await check("vite build of an app that imports the package by name", async () => {
    run(bin("vite"), ["build", join(app, "vite"), "--base", "./", "--outDir", join(app, "vite-dist"), "--emptyOutDir", "--logLevel", "warn"], app);
    const assets = readdirSync(join(app, "vite-dist", "assets"));
    assert.ok(assets.some((f) => f.endsWith(".wasm")), `the wasm is emitted as an asset: ${assets}`);
  });

  await check("example: the Node script writes the curvature CSV", async () => {
    const csv = run("node", [join("node-curvature", "curvature-to-csv.mjs"), "spot_control_mesh.obj"], examples);
    const rows = csv.trim().split("\n");
    assert.equal(rows[0], "vertex,x,y,z,mean_curvature");
    assert.equal(rows.length, 1 + 188);
    const h = rows.slice(1).map((r) => Number(r.split(",")[4]));
    assert.ok(h.every(Number.isFinite), "a value at every vertex");
    assert.ok(h.reduce((a, b) => a + b, 0) / h.length > 0.5, "positive on average on a closed, outward mesh");
  });
  await check("example: the Vite app builds with the wasm as an asset", async () => {
    run(bin("vite"), ["build", join(examples, "vite-app"), "--base", "./", "--outDir", join(examples, "vite-app-dist"), "--emptyOutDir", "--logLevel", "warn"], examples);
    assert.ok(readdirSync(join(examples, "vite-app-dist", "assets")).some((f) => f.endsWith(".wasm")));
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

  /** Opens an example page and waits until its status line changes from its initial text; returns it. */
  const example = async (path, initial) => {
    const page = await browser.newPage();
    const errors = [];
    page.on("pageerror", (e) => errors.push(e.message));
    page.on("console", (m) => m.type() === "error" && errors.push(m.text()));
    await page.goto(`${base}/examples/${path}`);
    await page.waitForFunction((t) => document.getElementById("status")?.textContent !== t, initial, { timeout: 60_000 });
    const status = await page.locator("#status").innerText();
    const extra = await page.evaluate(() => ({ canvas: !!document.querySelector("canvas"), ticks: document.getElementById("ticks")?.textContent ?? "" }));
    await page.close();
    assert.deepEqual(errors, [], `page errors: ${errors}`);
    return { status, ...extra };
  };
  await check("example: the three.js static page colours the mesh", async () => {
    const { status, canvas } = await example("static-three/index.html", "loading…");
    assert.match(status, /^188 vertices, 180 faces; mean curvature ±[\d.]+/);
    assert.ok(canvas, "a WebGL canvas is drawn");
  });
  await check("example: the worker computes while the page keeps drawing", async () => {
    const { status, ticks } = await example("worker/index.html", "computing in the worker…");
    assert.match(status, /^188 vertices: mean curvature from -?[\d.]+ to [\d.]+; a 4-direction field \(188 directions\) with \d+ singularities/);
    assert.match(ticks, /[1-9]\d* frames drawn/);
  });
  await check("example: the Vite app flattens its disk", async () => {
    const { status } = await example("vite-app-dist/index.html", "loading…");
    const worst = Number(/σ₁\/σ₂ = ([\d.]+)/.exec(status)?.[1]);
    assert.ok(worst >= 1 && worst < 1.5, status);
  });
} finally {
  await browser?.close();
  server?.close();
  rmSync(app, { recursive: true, force: true });
}
console.log(failures() === 0 ? "browser tests: all passed" : `browser tests: ${failures()} failed`);
process.exit(failures() === 0 ? 0 : 1);
