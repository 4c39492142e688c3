// End-to-end tests of the demo site (dist/demo/, built by scripts/build-demo.sh)
// in headless Chromium through playwright-core, with WebGL on SwiftShader.
// Screenshots of every step go to target/demo-screenshots/ for a human look.
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import assert from "node:assert/strict";
import { serve } from "../../scripts/serve.mjs";
import { checker, launchChromium } from "../support/harness.mjs";
import { cubeSphere, messyScan, toObj } from "../support/generated.mjs";
import { init, Mesh } from "../../index.js";

await init();

const here = dirname(fileURLToPath(import.meta.url));
const root = join(here, "..", "..");
const shots = join(root, "target", "demo-screenshots");
mkdirSync(shots, { recursive: true });

const server = await serve(join(root, "dist", "demo"), 0);
const base = `http://127.0.0.1:${server.address().port}/`;
const browser = await launchChromium(["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist"]);
const page = await browser.newPage({ viewport: { width: 1366, height: 800 } });
const pageErrors = [];
page.on("pageerror", (e) => pageErrors.push(e.message));
page.on("console", (m) => m.type() === "error" && pageErrors.push(m.text()));

let step = 0;
const { check, failures } = checker(async (name) => {
  await page.screenshot({ path: join(shots, `${String(++step).padStart(2, "0")}-${name.replace(/[^\w]+/g, "-").slice(0, 60)}.png`) });
});
const idle = () => page.waitForFunction(() => window.__polyddgDemo?.ready && document.querySelector('[data-testid="status"]').dataset.busy === "false", null, { timeout: 60_000 });
const picture = () => page.evaluate(() => window.__polyddgDemo.picture());
const text = (id) => page.locator(`[data-testid="${id}"]`).innerText();
const canvasBox = async () => page.locator('[data-testid="viewport"]').boundingBox();

try {
  await page.goto(base);
  await check("the default mesh renders with its statistics and legend", async () => {
    await idle();
    const stats = await text("mesh-stats");
    assert.match(stats, /2930 vertices/);
    assert.match(stats, /2928 faces/);
    const { covered } = await picture();
    assert.ok(covered > 0.05, `the mesh covers ${(100 * covered).toFixed(1)}% of the view`);
    assert.match(await text("legend"), /\d/);
    assert.equal(await page.locator('[data-testid="error"]').isVisible(), false);
  });

  await check("uploading an OBJ updates the statistics", async () => {
    await page.locator('[data-testid="mesh-file"]').setInputFiles(join(root, "meshes", "hexaSphere.obj"));
    await page.waitForFunction(() => /1760 vertices/.test(document.querySelector('[data-testid="mesh-stats"]').textContent));
    await idle();
    assert.match(await text("mesh-stats"), /882 faces/);
  });

  await check("switching the quantity changes the picture and the legend", async () => {
    const before = await picture();
    const legendBefore = await text("legend");
    await page.locator('[data-testid="quantity"]').selectOption("gaussian");
    await idle();
    const after = await picture();
    assert.notEqual(after.hash, before.hash);
    assert.notEqual(await text("legend"), legendBefore);
    assert.match(await text("legend"), /Gaussian/);
  });

  await check("a stroke in field mode adds constraints and changes the picture", async () => {
    await page.locator('[data-testid="mode"]').selectOption("field");
    await idle();
    assert.match(await text("constraint-count"), /^0 constraints/);
    const before = await picture();
    const box = await canvasBox();
    const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
    await page.mouse.move(cx - 90, cy + 10);
    await page.mouse.down();
    for (let i = 1; i <= 12; i++) await page.mouse.move(cx - 90 + 15 * i, cy + 10 - 4 * i);
    await page.mouse.up();
    await idle();
    const count = Number((await text("constraint-count")).match(/^(\d+)/)[1]);
    assert.ok(count > 0, `constraints: ${count}`);
    assert.notEqual((await picture()).hash, before.hash);
    for (const degree of ["1", "2", "6", "4"]) {
      await page.locator('[data-testid="field-degree"]').selectOption(degree);
      await idle();
    }
  });

  await check("re-solving the field on a 10k-vertex mesh after a stroke", async () => {
    // A 10k-vertex quad sphere (the target's size), Blub (7.1k) and the 25.6k-vertex mountain.
    const sphere = join(root, "target", "cube-sphere-10k.obj");
    writeFileSync(sphere, toObj(cubeSphere(41)));
    for (const file of [sphere, join(root, "meshes", "blub_quadrangulated.obj"), join(root, "meshes", "mountain.obj")]) {
      await page.locator('[data-testid="mesh-file"]').setInputFiles(file);
      // The statistics name the new file once it is loaded (idle alone can race the file read).
      const name = file.split("/").pop();
      await page.waitForFunction((n) => document.querySelector('[data-testid="mesh-stats"]').textContent.startsWith(n), name, { timeout: 60_000 });
      await idle();
      const box = await canvasBox();
      const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
      const times = [];
      for (let s = 0; s < 3; s++) {
        // Strokes across the middle of the view, where every mesh is.
        const before = await text("constraint-count");
        const picturedBefore = await picture();
        await page.mouse.move(cx - 50, cy - 20 + 20 * s);
        await page.mouse.down();
        for (let i = 1; i <= 8; i++) await page.mouse.move(cx - 50 + 12 * i, cy - 20 + 20 * s + 2 * i);
        await page.mouse.up();
        await idle();
        assert.notEqual(await text("constraint-count"), before, `stroke ${s + 1} on ${file} adds constraints`);
        // The stroke re-solved the field (the drawing changed) and the worker reported that re-solve.
        assert.notEqual((await picture()).hash, picturedBefore.hash, `stroke ${s + 1} on ${file} changes the field`);
        const timing = await page.locator("#timing").innerText();
        const [, value, unit] = timing.match(/: ([\d.]+) (ms|s) \(in the worker\)/) ?? [];
        const ms = Number(value) * (unit === "s" ? 1000 : 1);
        assert.ok(Number.isFinite(ms) && ms > 0, `stroke ${s + 1} on ${file}: the worker reports its re-solve time (got "${timing}")`);
        times.push(ms);
      }
      const vertices = (await text("mesh-stats")).match(/(\d+) vertices/)[1];
      console.log(`  ${file.split("/").pop()} (${vertices} vertices): field re-solve after a stroke ${times.map((t) => `${t} ms`).join(", ")} (worker time)`);
    }
  });

  await check("a click in geodesic mode changes the picture", async () => {
    await page.locator('[data-testid="mesh-file"]').setInputFiles(join(root, "meshes", "spot_quadrangulated.obj"));
    await page.locator('[data-testid="mode"]').selectOption("geodesic");
    await idle();
    const before = await picture();
    const box = await canvasBox();
    await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
    await idle();
    const one = await picture();
    assert.notEqual(one.hash, before.hash);
    assert.match(await text("legend"), /Geodesic/);
    // Shift-click adds a second source: a new picture, and the page says so.
    await page.keyboard.down("Shift");
    await page.mouse.click(box.x + box.width / 2 + 60, box.y + box.height / 2 - 40);
    await page.keyboard.up("Shift");
    await idle();
    assert.notEqual((await picture()).hash, one.hash, "a second source changes the distance");
    assert.match(await page.locator("#source-info").innerText(), /^2 sources/);
    // Spot is closed: there is no boundary to measure from.
    assert.equal(await page.locator("#from-boundary").isDisabled(), true);
  });

  await check("geodesic mode measures the distance to the boundary", async () => {
    await page.locator("#sample").selectOption("suzanne-half.obj");
    await idle();
    await page.locator('[data-testid="mode"]').selectOption("geodesic");
    await idle();
    const before = await picture();
    await page.locator("#from-boundary").click();
    await idle();
    assert.notEqual((await picture()).hash, before.hash);
    const { sources, values } = await page.evaluate(() => window.__polyddgDemo.geodesic());
    // The boundary from the file itself: the polygon sides that no other polygon shares.
    const sides = new Map();
    for (const line of readFileSync(join(root, "meshes", "suzanne-half.obj"), "utf8").split("\n")) {
      if (!line.startsWith("f ")) continue;
      const ids = line.trim().split(/\s+/).slice(1).map((c) => parseInt(c, 10) - 1);
      ids.forEach((a, i) => {
        const key = [a, ids[(i + 1) % ids.length]].sort((x, y) => x - y).join(" ");
        sides.set(key, (sides.get(key) ?? 0) + 1);
      });
    }
    const expected = new Set([...sides].filter(([, n]) => n === 1).flatMap(([key]) => key.split(" ").map(Number)));
    assert.deepEqual([...sources].sort((x, y) => x - y), [...expected].sort((x, y) => x - y));
    assert.match(await page.locator("#source-info").innerText(), new RegExp(`^${expected.size} boundary vertices`));
    assert.ok(values.every((d, v) => (expected.has(v) ? d === 0 : d > 0)), "0 exactly on the boundary");
  });

  await check("contours mode draws suggestive contours and silhouettes that follow the camera", async () => {
    await page.locator('[data-testid="mode"]').selectOption("contours");
    await idle();
    const first = await page.locator("#timing").innerText();
    assert.match(first, /contours: \d+ suggestive, [1-9]\d* silhouette segments/);
    const before = await picture();
    const box = await canvasBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 + 120, box.y + box.height / 2, { steps: 6 });
    await page.mouse.up();
    await page.waitForTimeout(300);
    await idle();
    assert.notEqual((await picture()).hash, before.hash);
    assert.notEqual(await page.locator("#timing").innerText(), first, "new contours for the new view");
  });

  await check("parameterization mode: checkerboard on the surface and the flattened mesh coloured by distortion", async () => {
    await page.locator("#sample").selectOption("spot_quadrangulated.obj");
    await idle();
    const before = await picture();
    await page.locator('[data-testid="mode"]').selectOption("param");
    await idle();
    assert.equal(await page.locator('[data-testid="uv-inset"]').isVisible(), true);
    const info = await page.locator("#param-info").innerText();
    const mean = Number(/mean σ₁\/σ₂ = ([\d.]+)/.exec(info)?.[1]);
    assert.ok(mean >= 1 && mean < 1.05, `spectral conformal mean distortion ${mean} (${info})`);
    console.log(`  ${info}`);
    assert.match(info, /hole of \d+ faces/);
    assert.match(await text("legend"), /σ₁\/σ₂[\s\S]*\d/);
    const spotted = await picture();
    assert.notEqual(spotted.hash, before.hash);
    // The inset is drawn: many distinct colours, not a blank square.
    const colours = await page.evaluate(() => {
      const c = document.querySelector('[data-testid="uv-inset"]');
      const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
      const seen = new Set();
      for (let i = 0; i < d.length; i += 16) seen.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      return seen.size;
    });
    assert.ok(colours > 20, `the flattened mesh shows ${colours} colours`);
    await page.locator("#param-method").selectOption("arap");
    await idle();
    assert.notEqual((await picture()).hash, spotted.hash, "ARAP gives another picture");
    const arap = await page.locator("#param-info").innerText();
    assert.match(arap, /ARAP/);
    console.log(`  ${arap}`);
    // Leave the spectral map on screen for the screenshot.
    await page.locator("#param-method").selectOption("spectral");
    await idle();
  });

  /** Clicks an export button and returns the downloaded file's name and text. */
  const exported = async (testid) => {
    const [download] = await Promise.all([page.waitForEvent("download"), page.locator(`[data-testid="${testid}"]`).click()]);
    return { name: download.suggestedFilename(), text: readFileSync(await download.path(), "utf8") };
  };

  await check("exports: the mesh, the UV-mapped mesh and the field parse back", async () => {
    // Parameterization mode on Spot (the previous step): the map as vt records.
    const uv = await exported("export-uv-obj");
    assert.match(uv.name, /^Spot.*-spectral-uv\.obj$/);
    const withUv = Mesh.fromObj(uv.text);
    assert.equal(withUv.vertexCount, 2930);
    assert.equal(withUv.faceCount, 2928);
    withUv.free();
    assert.equal(uv.text.match(/^vt /gm).length, 2930, "one texture coordinate per vertex");
    const mapped = uv.text.match(/^f \d+\/\d+/gm).length;
    assert.ok(mapped > 2700 && mapped < 2928, `faces with texture coordinates: ${mapped} (all but the hole)`);
    const obj = await exported("export-obj");
    const again = Mesh.fromObj(obj.text);
    assert.deepEqual([again.vertexCount, again.faceCount], [2930, 2928]);
    again.free();
    await page.locator('[data-testid="mode"]').selectOption("field");
    await idle();
    const field = await exported("export-field");
    assert.match(field.name, /-4-direction-field\.csv$/);
    const rows = field.text.trim().split("\n");
    assert.equal(rows.length, 1 + 2930);
    const unit = rows.slice(1).map((r) => r.split(",").slice(4).map(Number)).every(([x, y, z]) => Math.abs(Math.hypot(x, y, z) - 1) < 1e-6);
    assert.ok(unit, "unit directions");
    // The field's lines: one OBJ polyline per streamline drawn, as the library reads it back.
    const drawn = await page.evaluate(() => window.__polyddgDemo.streamlines());
    const lines = await exported("export-field-lines");
    assert.match(lines.name, /-4-direction-field-streamlines\.obj$/);
    const polylines = lines.text.match(/^l( \d+)+$/gm);
    assert.equal(polylines.length, drawn.lines);
    assert.ok(polylines.every((l) => l.split(" ").length >= 3), "every polyline has at least two points");
    assert.equal(lines.text.match(/^v /gm).length, drawn.points);
    await page.locator('[data-testid="field-style"]').selectOption("glyphs");
    await idle();
    const glyphs = await exported("export-field-lines");
    assert.match(glyphs.name, /-4-direction-field-glyphs\.obj$/);
    assert.equal(glyphs.text.match(/^l \d+ \d+$/gm).length, 2 * 2930, "two segments (a cross) per vertex");
    await page.locator('[data-testid="field-style"]').selectOption("streamlines");
    await idle();
  });

  await check("a coarse cage shows its field as streamlines with small singularity markers, denser when zoomed in", async () => {
    await page.locator("#sample").selectOption("spot_control_mesh.obj");
    await page.waitForFunction(() => /188 vertices/.test(document.querySelector('[data-testid="mesh-stats"]').textContent));
    await page.locator('[data-testid="mode"]').selectOption("field");
    await idle();
    const far = await page.evaluate(() => window.__polyddgDemo.streamlines());
    assert.ok(far && far.lines >= 20, `streamlines on the cage: ${JSON.stringify(far)}`);
    // Markers scale with the face they sit in (0.18 of its mean edge), not with the mesh.
    const { radii, faceEdges, meanEdge, singularities } = await page.evaluate(() => window.__polyddgDemo.singularityMarkers());
    assert.ok(singularities > 0 && radii.length === singularities, `${radii.length} markers for ${singularities} singularities`);
    const relative = radii.map((r, i) => r / faceEdges[i]);
    assert.ok(relative.every((x) => x > 0.15 && x < 0.21), `marker radius / face edge: ${relative.map((x) => x.toFixed(2))}`);
    assert.ok(Math.max(...radii) < 0.75 * meanEdge, `the largest marker's radius is ${(Math.max(...radii) / meanEdge).toFixed(2)} mean edges`);
    assert.match(await text("singularity-legend"), /index \+1\/4: \d+/);
    const before = await picture();
    const box = await canvasBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    for (let i = 0; i < 4; i++) await page.mouse.wheel(0, -300);
    await page.waitForFunction((s) => (window.__polyddgDemo.streamlines()?.spacing ?? s) < 0.8 * s, far.spacing, { timeout: 20_000 });
    await idle();
    const near = await page.evaluate(() => window.__polyddgDemo.streamlines());
    console.log(`  Spot cage: ${far.lines} streamlines ${far.spacing.toFixed(4)} apart; zoomed in: ${near.lines}, ${near.spacing.toFixed(4)} apart`);
    assert.ok(near.lines > far.lines, `more lines when zoomed in (${far.lines} → ${near.lines})`);
    assert.notEqual((await picture()).hash, before.hash);
  });

  await check("the URL keeps the mesh, the mode and the quantity, and a shared URL opens that view", async () => {
    const url = new URL(page.url());
    assert.equal(url.searchParams.get("mesh"), "spot_control_mesh.obj");
    assert.equal(url.searchParams.get("mode"), "field");
    const shared = await browser.newPage({ viewport: { width: 1000, height: 700 } });
    shared.on("pageerror", (e) => pageErrors.push(e.message));
    await shared.goto(`${base}?mesh=hexaSphere.obj&mode=view&quantity=gaussian`);
    await shared.waitForFunction(() => window.__polyddgDemo?.ready && /1760 vertices/.test(document.querySelector('[data-testid="mesh-stats"]').textContent), null, { timeout: 60_000 });
    assert.equal(await shared.locator('[data-testid="mode"]').inputValue(), "view");
    assert.equal(await shared.locator('[data-testid="quantity"]').inputValue(), "gaussian");
    assert.match(await shared.locator('[data-testid="legend"]').innerText(), /Gaussian/);
    await shared.close();
    await page.locator("#sample").selectOption("spot_quadrangulated.obj");
    await page.waitForFunction(() => /2930 vertices/.test(document.querySelector('[data-testid="mesh-stats"]').textContent));
    await idle();
  });

  await check("edit mode: pick a handle, drag it, the surface follows; the edited mesh exports", async () => {
    await page.locator('[data-testid="mode"]').selectOption("edit");
    await idle();
    const rest = await picture();
    const box = await canvasBox();
    const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];
    await page.mouse.click(cx, cy);
    await idle();
    assert.match(await text("edit-info"), /^Handle: \d+ vertices around vertex \d+; \d+ anchored/);
    const picked = await picture();
    assert.notEqual(picked.hash, rest.hash, "the handle and anchors are marked");
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    for (let i = 1; i <= 6; i++) await page.mouse.move(cx + 12 * i, cy - 6 * i);
    await page.mouse.up();
    await idle();
    assert.notEqual((await picture()).hash, picked.hash, "the surface follows the drag");
    const shown = await page.evaluate(() => window.__polyddgDemo.displacement());
    assert.ok(shown > 0.05, `the drawn surface moved by ${shown}`);
    await page.screenshot({ path: join(shots, "edit-mode-dragged.png") });
    const timing = await page.locator("#timing").innerText();
    const [, value, unit] = timing.match(/Poisson editing re-solve \(\d+ fixed vertices\): ([\d.]+) (ms|s)/) ?? [];
    assert.ok(value, `the worker reports the re-solve (${timing})`);
    console.log(`  Spot (2930 vertices): Poisson editing re-solve during a drag: ${value} ${unit} (worker time)`);
    const edited = await exported("export-obj");
    assert.match(edited.name, /-edited\.obj$/);
    const moved = Mesh.fromObj(edited.text);
    const before = Mesh.fromObj(readFileSync(join(root, "meshes", "spot_quadrangulated.obj"), "utf8"));
    const [p, q] = [moved.positions(), before.positions()];
    let largest = 0;
    let unchanged = 0;
    for (let v = 0; v < p.length / 3; v++) {
      const d = Math.hypot(p[3 * v] - q[3 * v], p[3 * v + 1] - q[3 * v + 1], p[3 * v + 2] - q[3 * v + 2]);
      largest = Math.max(largest, d);
      if (d < 1e-9) unchanged++;
    }
    assert.equal(moved.faceCount, 2928);
    assert.ok(largest > 0.05, `the handle moved (largest displacement ${largest})`);
    assert.ok(unchanged > 500, `the anchored side stays (${unchanged} vertices unchanged)`);
    moved.free();
    before.free();
    // Reset brings the rest shape back (compared vertex by vertex: the picture also depends on the camera).
    await page.locator("#edit-reset").click();
    await idle();
    assert.equal(await page.evaluate(() => window.__polyddgDemo.displacement()), 0, "the rest shape after Reset");
  });

  await check("cancel stops a long computation and the page stays usable", async () => {
    // Projected Newton on the 25.6k-vertex mountain (a disk): many seconds, on any machine.
    await page.locator('[data-testid="mesh-file"]').setInputFiles(join(root, "meshes", "mountain.obj"));
    await page.waitForFunction(() => document.querySelector('[data-testid="mesh-stats"]').textContent.startsWith("mountain.obj"), null, { timeout: 60_000 });
    await idle();
    await page.locator('[data-testid="mode"]').selectOption("param");
    await idle();
    await page.locator("#param-method").selectOption("dirichlet");
    // Cancel once the Newton iteration is under way, checked and clicked in
    // one step in the page: a round trip per step would leave the iteration
    // (3 s in Chromium here) time to finish on a loaded machine first.
    await page.waitForFunction(
      () => {
        const cancel = document.querySelector('[data-testid="cancel"]');
        const running = document.querySelector('[data-testid="status"]').dataset.busy === "true" &&
          /projected Newton/.test(document.querySelector("#status-text").textContent);
        if (!running || cancel.disabled) return false;
        cancel.click();
        return true;
      },
      null,
      { timeout: 30_000, polling: 20 },
    );
    await page.waitForFunction(() => /cancelled/.test(document.querySelector("#timing").textContent), null, { timeout: 30_000 });
    await idle();
    assert.equal(await page.locator('[data-testid="error"]').isVisible(), false);
    assert.equal(await page.locator('[data-testid="cancel"]').isEnabled(), false);
    // The fresh worker has the mesh: another map works.
    await page.locator("#param-method").selectOption("tutte");
    await idle();
    assert.match(await page.locator("#param-info").innerText(), /Tutte/);
  });

  await check("a crashed worker shows the error, restarts and keeps the mesh", async () => {
    await page.locator('[data-testid="mode"]').selectOption("view");
    await idle();
    await page.evaluate(() => window.__polyddgDemo.crashWorker());
    await page.locator('[data-testid="error"]').waitFor({ state: "visible" });
    assert.match(await text("error"), /worker failed \(.*deliberate worker crash.*\); it was restarted and the mesh reloaded/);
    await idle();
    const before = await text("legend");
    const other = (await page.locator('[data-testid="quantity"]').inputValue()) === "mean" ? "gaussian" : "mean";
    await page.locator('[data-testid="quantity"]').selectOption(other);
    await idle();
    assert.notEqual(await text("legend"), before, "a computation after the crash");
    // The deliberate crash is reported on the console; nothing else may be.
    pageErrors.splice(0, pageErrors.length, ...pageErrors.filter((e) => !/deliberate worker crash/.test(e)));
  });

  const messy = messyScan(4);
  const messyFile = join(root, "target", "messy-scan.obj");
  writeFileSync(messyFile, messy.text);
  const loadAndWait = async (file) => {
    await page.locator('[data-testid="mesh-file"]').setInputFiles(file);
    const name = file.split("/").pop();
    await page.waitForFunction((n) => document.querySelector('[data-testid="mesh-stats"]').textContent.startsWith(n), name, { timeout: 60_000 });
    await idle();
  };

  /** Field mode, then a click on vertex 0 in geodesic mode: the picture must change. */
  const fieldThenGeodesic = async (what) => {
    await page.locator('[data-testid="mode"]').selectOption("field");
    await idle();
    assert.match(await page.locator("#timing").innerText(), /4-direction field, 0 constraints, \d+ singularities/, `${what}: a field`);
    await page.locator('[data-testid="mode"]').selectOption("geodesic");
    await idle();
    const before = await picture();
    const spot = await page.evaluate(() => window.__polyddgDemo.screenOf(0));
    await page.mouse.click(spot.x, spot.y);
    await idle();
    assert.notEqual((await picture()).hash, before.hash, `${what}: a geodesic`);
    assert.match(await text("legend"), /Geodesic/);
  };

  await check("a messy scan shows its surface, counts the faces without a value and says what was skipped", async () => {
    await page.locator('[data-testid="mode"]').selectOption("view");
    await page.locator('[data-testid="quantity"]').selectOption("mean");
    await loadAndWait(messyFile);
    assert.equal(await page.locator('[data-testid="error"]').isVisible(), false, "no error for a mesh that loads");
    assert.ok((await picture()).covered > 0.05, "the surface is drawn");
    assert.equal(await text("legend-missing"), `${messy.degenerateFaces} faces without a value (NaN)`);
    const notice = await text("notice");
    assert.match(notice, new RegExp(`${messy.degenerateFaces} faces have zero area`));
    assert.match(notice, /1 vertex is in no face/);
    assert.match(notice, /2 separate components/);
    assert.match(await text("repair"), /^Repair: merge \d+ duplicate vertices, remove \d+ zero-area faces?, remove 1 unused vertex/);
    // Vertex mean curvature: NaN only at the vertex in no face.
    await page.locator('[data-testid="quantity"]').selectOption("mean-vertex");
    await idle();
    assert.equal(await text("legend-missing"), "1 vertex without a value (NaN)");
  });

  await check("on the messy scan a field, a geodesic and a two-chart parameterization work", async () => {
    await fieldThenGeodesic("messy scan");
    // The patch is another component (not reached); the vertex in no face has no value.
    assert.equal(await text("legend-missing"), `1 vertex without a value (NaN); ${messy.patchVertices} vertices not reached (another component)`);
    await page.locator('[data-testid="mode"]').selectOption("param");
    await idle();
    const info = await page.locator("#param-info").innerText();
    assert.match(info, /2 charts/);
    assert.match(info, /hole of \d+ faces/);
    assert.doesNotMatch(info, /skipped/);
    console.log(`  messy scan: ${info}`);
  });

  await check("the repair button cleans the messy scan, and revert brings the file back", async () => {
    const stats = await text("mesh-stats");
    await page.locator('[data-testid="mode"]').selectOption("view");
    await page.locator('[data-testid="quantity"]').selectOption("mean");
    await idle();
    await page.locator('[data-testid="repair"]').click();
    await page.waitForFunction((s) => document.querySelector('[data-testid="mesh-stats"]').textContent !== s, stats);
    await idle();
    assert.match(await text("notice"), /^Repaired: merged \d+ duplicate vertices, removed \d+ zero-area faces?, removed 1 unused vertex/);
    assert.equal(await page.locator('[data-testid="legend-missing"]').isVisible(), false, "every face has a value after the repair");
    assert.equal(await page.locator('[data-testid="repair"]').isVisible(), false);
    await page.locator('[data-testid="revert"]').click();
    await page.waitForFunction((s) => document.querySelector('[data-testid="mesh-stats"]').textContent === s, stats);
    await idle();
    assert.equal(await text("legend-missing"), `${messy.degenerateFaces} faces without a value (NaN)`);
  });

  await check("a real file with three components and mixed orientation shows curvature, a field and a geodesic", async () => {
    await loadAndWait(join(root, "meshes", "messy", "torus3_in.obj"));
    assert.ok((await picture()).covered > 0.02, "the surface is drawn");
    assert.equal(await page.locator('[data-testid="legend-missing"]').isVisible(), false, "every face has a value");
    assert.match(await text("notice"), /edges join faces of opposite orientation/);
    assert.match(await text("repair"), /flip \d+ faces/);
    await fieldThenGeodesic("torus3_in.obj");
    assert.match(await text("legend-missing"), /vertices not reached \(another component\)/);
    await page.locator('[data-testid="mode"]').selectOption("view");
    await idle();
  });

  await check("a broken OBJ shows an error and keeps the mesh", async () => {
    const stats = await text("mesh-stats");
    const broken = join(root, "target", "broken.obj");
    writeFileSync(broken, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    await page.locator('[data-testid="mesh-file"]').setInputFiles(broken);
    await page.locator('[data-testid="error"]').waitFor({ state: "visible" });
    const message = await text("error");
    assert.match(message, /line 4/);
    assert.match(message, /vertex/);
    assert.equal(await text("mesh-stats"), stats, "the statistics still describe the current mesh");
    await page.locator('[data-testid="mode"]').selectOption("view");
    await idle();
    assert.ok((await picture()).covered > 0.05, "the current mesh still renders");
  });

  await check("a 200k-face OBJ loads with its steps shown while the page stays responsive", async () => {
    await page.locator('[data-testid="mode"]').selectOption("view");
    await idle();
    const big = join(root, "target", "cube-sphere-200k.obj");
    writeFileSync(big, toObj(cubeSphere(183)));
    await page.evaluate(() => window.__polyddgDemo.longestFrameGap());
    const steps = new Set();
    let gapWhileWorking = 0;
    await page.locator('[data-testid="mesh-file"]').setInputFiles(big);
    const started = Date.now();
    while (Date.now() - started < 120_000) {
      const [status, busy] = await page.evaluate(() => [document.getElementById("status-text").textContent, document.querySelector('[data-testid="status"]').dataset.busy]);
      if (busy === "true" && status !== "ready") steps.add(status.replace(/….*$/, ""));
      // While the worker parses and builds, the page's own frames keep coming.
      if (/parsing|building|repair would change/.test(status)) gapWhileWorking = Math.max(gapWhileWorking, await page.evaluate(() => window.__polyddgDemo.longestFrameGap()));
      if (/200934 faces/.test(await text("mesh-stats")) && (await page.evaluate(() => window.__polyddgDemo.ready))) break;
      await page.waitForTimeout(50);
    }
    await idle();
    const seen = [...steps];
    console.log(`  200,934 faces: steps shown ${seen.map((s) => `"${s}"`).join(", ")}; longest frame gap while the worker parsed and built: ${gapWhileWorking.toFixed(0)} ms`);
    assert.match(await text("mesh-stats"), /200934 faces/);
    assert.ok(seen.some((s) => /^parsing cube-sphere-200k\.obj \(\d+\.\d MB\)/.test(s)), `a parsing step with the file's size: ${seen}`);
    assert.ok(seen.some((s) => /^building display geometry \(200,934 faces\)/.test(s)), `a geometry step: ${seen}`);
    assert.ok(gapWhileWorking < 500, `the page froze for ${gapWhileWorking} ms while the worker parsed`);
    assert.ok((await picture()).covered > 0.05, "the big mesh is drawn");
  });

  await check("the documentation link opens the reference site", async () => {
    const href = await page.locator('[data-testid="docs-link"]').getAttribute("href");
    const docs = await browser.newPage();
    await docs.goto(new URL(href, base).href);
    assert.match(await docs.title(), /polyddg documentation/);
    await docs.locator('a[href="api/index.html"]').click();
    await docs.waitForLoadState();
    assert.match(await docs.locator("body").innerText(), /solveSymmetric/);
    await docs.close();
  });

  await check("the figures page reruns the paper's experiments with rates within the paper's bounds", async () => {
    const href = await page.locator('[data-testid="figures-link"]').getAttribute("href");
    const figures = await browser.newPage({ viewport: { width: 1100, height: 900 } });
    const errors = [];
    figures.on("pageerror", (e) => errors.push(e.message));
    await figures.goto(new URL(href, base).href);
    await figures.waitForFunction(() => document.querySelector('[data-testid="status"]').dataset.busy === "false", null, { timeout: 120_000 });
    const names = await figures.locator('[data-testid="figure"]').evaluateAll((els) => els.map((e) => e.dataset.name));
    assert.deepEqual(names, ["fig2-mean-curvature", "fig3-gradient", "fig3-covariant-derivative", "fig4-poisson", "fig8-shape-operator"]);
    const slopes = (await figures.locator('[data-testid="slope"]').allInnerTexts()).map(Number);
    assert.equal(slopes.length, 4 + 3 + 2 + 8);
    assert.equal(await figures.locator("td.fail").count(), 0, "every rate reaches its bound");
    // Fig. 4's rates are second order; Fig. 2's polygon errors are below the paper's 0.2.
    const poisson = (await figures.locator('[data-name="fig4-poisson"] [data-testid="slope"]').allInnerTexts()).map(Number);
    assert.ok(poisson.every((s) => s > 1.85 && s < 2.2), `Poisson rates ${poisson}`);
    const fig2 = (await figures.locator('[data-name="fig2-mean-curvature"] [data-testid="error"]').allInnerTexts()).map(Number);
    assert.ok(fig2.length === 2 && fig2.every((e) => e < 0.2), `Fig. 2 errors ${fig2}`);
    assert.ok((await figures.locator('[data-name="fig8-shape-operator"] svg polyline').count()) === 8, "one line per series in the plot");
    await figures.screenshot({ path: join(shots, "figures-page.png"), fullPage: false });
    assert.deepEqual(errors, []);
    await figures.close();
  });

  await check("no uncaught page errors", async () => {
    assert.deepEqual(pageErrors, []);
  });
} finally {
  await browser.close();
  server.close();
}
console.log(failures() === 0 ? `demo tests: all passed (screenshots in ${shots})` : `demo tests: ${failures()} failed`);
process.exit(failures() === 0 ? 0 : 1);
