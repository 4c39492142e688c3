// The demo page. One `app` object ties the modules together:
//   view.js      scene, camera, surface, picking          legend.js   colours and legend
//   overlays.js  lines, glyphs and markers over it        loading.js  files, statistics, repair banner
//   compute.js   the worker protocol (cancel, recovery)   exports.js  every download
//   modes/*.js   one module per mode (enter, overlay, pointer events)
//   hooks.js     test hooks for the end-to-end tests
// All mesh computation runs in worker.js. The URL keeps ?mesh=&mode=&quantity=
// so that a view can be shared.
import * as THREE from "three";
import { Cancelled, ComputeWorker } from "./compute.js";
import { Exports } from "./exports.js";
import { installTestHooks } from "./hooks.js";
import { paint } from "./legend.js";
import { Loader } from "./loading.js";
import { ContoursMode } from "./modes/contours.js";
import { CurvatureMode } from "./modes/curvature.js";
import { EditMode } from "./modes/edit.js";
import { FieldMode } from "./modes/field.js";
import { GeodesicMode } from "./modes/geodesic.js";
import { ParamMode } from "./modes/param.js";
import { Overlays } from "./overlays.js";
import { View } from "./view.js";

const $ = (id) => document.getElementById(id);
const camel = (id) => id.replace(/-(\w)/g, (_, c) => c.toUpperCase());
// Every element with an id, by its camel-cased id (ui.rangeMin is #range-min); the canvas is #viewport.
const ui = Object.fromEntries([...document.querySelectorAll("[id]")].map((e) => [camel(e.id), e]));
ui.canvas = $("viewport");

const SAMPLES = [
  ["spot_quadrangulated.obj", "Spot (quads, 2.9k vertices)"],
  ["blub_quadrangulated.obj", "Blub (quads, 7.1k)"],
  ["spot_control_mesh.obj", "Spot control mesh (tri/quad/pentagons)"],
  ["hexaSphere.obj", "Hexagon sphere (pentagons, hexagons, 7+-gons)"],
  ["mixedFaring.obj", "Mixed faring (3- to 8-gons, boundary)"],
  ["quadknot.obj", "Quad knot (torus topology)"],
  ["wingnut.obj", "Wingnut (triangles)"],
  ["mountain.obj", "Mountain (triangles, 25.6k)"],
  ["suzanne-half.obj", "Half Suzanne (quads, boundary)"],
  ["tetris.obj", "Tetris (non-convex polygons)"],
  ["cube_mcguire_negative_indices.obj", "Cube"],
  ["messy/torus3_in.obj", "Torus pieces (3 components, mixed orientation)"],
  ["messy/prout.obj", "Prout (non-manifold edges and vertices)"],
];

const state = {
  geometry: null, stats: null, name: "", meanEdge: 1, center: new THREE.Vector3(), radius: 1,
  values: null, at: "vertex", quantity: "mean", d1: null, d2: null,
  strokes: [], field: null, sources: [], lines: null, renders: 0, contours: null, param: null,
};

const app = { ui, state, frameGaps: { longest: 0 } };

// ---------------------------------------------------------------- status ---
// While the worker is busy the status names the step and counts the seconds,
// and a frame-gap monitor measures how responsive the page stays.
let step = "working";
let started = 0;
let ticker = null;
function showStep() {
  const seconds = (performance.now() - started) / 1000;
  ui.statusText.textContent = `${step}…${seconds >= 1 ? ` ${seconds.toFixed(0)} s` : ""}`;
}
function monitorFrames() {
  let last = performance.now();
  const tick = (now) => {
    app.frameGaps.longest = Math.max(app.frameGaps.longest, now - last);
    last = now;
    if (ticker) requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}
app.progress = (text) => {
  step = text;
  if (!started) started = performance.now();
  showStep();
};

app.compute = new ComputeWorker(new URL("./worker.js", import.meta.url), {
  onBusy(busy) {
    ui.status.dataset.busy = String(busy);
    ui.cancel.disabled = !busy;
    if (busy && !ticker) {
      started ||= performance.now();
      ticker = setInterval(showStep, 500);
      monitorFrames();
    }
    if (!busy) {
      clearInterval(ticker);
      ticker = null;
      started = 0;
      ui.statusText.textContent = "ready";
    }
  },
  onProgress: (text) => app.progress(text),
  onCrash(message) {
    app.showError(`The compute worker failed (${message}); it was restarted and the mesh reloaded.`);
  },
  // A fresh worker holds no mesh: load the one the page shows (repaired again if it was).
  async restore() {
    if (!state.original) return;
    await app.compute.call("load", { text: state.original.text });
    if (state.repaired) await app.compute.call("repair");
  },
});
app.call = (type, args, transfer) => app.compute.call(type, args, transfer);

app.showError = (message) => {
  ui.error.textContent = message;
  ui.error.hidden = false;
};
app.clearError = () => {
  ui.error.hidden = true;
  ui.error.textContent = "";
};
app.showTiming = (what, ms) => {
  ui.timing.textContent = `${what}: ${ms < 1000 ? `${ms.toFixed(1)} ms` : `${(ms / 1000).toFixed(2)} s`} (in the worker)`;
};
app.guarded = async (action) => {
  try {
    await action();
  } catch (e) {
    if (e instanceof Cancelled) ui.timing.textContent = "cancelled: the last result stays on screen";
    else app.showError(e instanceof Error ? e.message : String(e));
  }
};

// ----------------------------------------------------------------- parts ---
app.view = new View(app);
app.paint = () => paint(app);
app.overlays = new Overlays(app);
app.updateExports = () => app.exports?.update();
app.modes = {};
app.modes.view = new CurvatureMode(app);
app.modes.field = new FieldMode(app);
app.modes.geodesic = new GeodesicMode(app);
app.modes.contours = new ContoursMode(app);
app.modes.param = new ParamMode(app);
app.modes.edit = new EditMode(app);
app.param = app.modes.param;
app.edit = app.modes.edit;
app.loader = new Loader(app);
app.exports = new Exports(app);
/** The displayed positions (3V): the edit, or the rest shape. */
app.displayedPositions = () => (ui.mode.value === "edit" && app.edit.positions ? app.edit.positions : state.geometry.position);
app.pick = (event) => app.view.pick(event, app.displayedPositions());

/** Shows the current mode's controls and computes what it shows. */
app.refreshMode = async () => {
  const mode = ui.mode.value;
  const current = app.modes[mode];
  for (const s of document.querySelectorAll("section[data-mode]")) s.hidden = s.dataset.mode !== mode;
  ui.hint.textContent = current.hint;
  ui.uvBox.hidden = mode !== "param";
  app.view.controls.mouseButtons = current.orbitWithRight
    ? { LEFT: null, MIDDLE: THREE.MOUSE.DOLLY, RIGHT: THREE.MOUSE.ROTATE }
    : { LEFT: THREE.MOUSE.ROTATE, MIDDLE: THREE.MOUSE.DOLLY, RIGHT: THREE.MOUSE.PAN };
  writeUrl();
  if (!state.geometry) return;
  // Other modes compute on the rest shape, so they show it; edit mode shows its deformation.
  app.view.updateShape(app.displayedPositions());
  if (mode !== "param" && app.view.showsChecker) {
    // Leaving the parameterization view: plain material, values recomputed.
    state.values = null;
    app.view.buildSurface();
  }
  app.paint();
  await current.enter();
};

// ------------------------------------------------------------------ url ---
/** ?mesh= (a sample's file or a URL), &mode=, &quantity=: the view to share. */
function writeUrl() {
  const params = new URLSearchParams(location.search);
  if (state.meshParam) params.set("mesh", state.meshParam);
  else params.delete("mesh");
  params.set("mode", ui.mode.value);
  params.set("quantity", ui.quantity.value);
  history.replaceState(null, "", `${location.pathname}?${params}`);
}

// ---------------------------------------------------------------- events ---
for (const [file, label] of SAMPLES) ui.sample.append(new Option(label, file));
ui.sample.append(new Option("(your file)", ""));
const loadSample = (file) => {
  state.meshParam = file;
  const label = SAMPLES.find(([f]) => f === file)?.[1] ?? file.split("/").pop();
  const url = SAMPLES.some(([f]) => f === file) ? `./meshes/${file}` : file;
  return app.guarded(() => app.loader.loadUrl(url, label));
};
ui.sample.onchange = () => ui.sample.value && loadSample(ui.sample.value);
ui.file.onchange = () => {
  state.meshParam = null;
  app.loader.loadFile(ui.file.files[0]).finally(() => ((ui.file.value = ""), writeUrl()));
};
ui.mode.onchange = () => app.guarded(app.refreshMode);
ui.quantity.addEventListener("change", writeUrl);
ui.flat.onchange = () => state.geometry && app.view.buildSurface();
ui.wire.onchange = () => app.view.wire && ((app.view.wire.visible = ui.wire.checked), app.view.requestRender());
for (const input of [ui.clip, ui.rangeMin, ui.rangeMax]) input.oninput = app.paint;
ui.cancel.onclick = () => app.guarded(() => app.compute.cancel());

// Drag and drop anywhere on the view.
ui.stage.addEventListener("dragover", (e) => (e.preventDefault(), (ui.drop.hidden = false)));
ui.stage.addEventListener("dragleave", () => (ui.drop.hidden = true));
ui.stage.addEventListener("drop", (e) => {
  e.preventDefault();
  ui.drop.hidden = true;
  state.meshParam = null;
  app.loader.loadFile(e.dataTransfer.files[0]).finally(writeUrl);
});

// Pointer events go to the current mode.
ui.canvas.addEventListener("pointerdown", (event) => {
  if (event.button !== 0 || !state.geometry) return;
  app.modes[ui.mode.value].pointerdown?.(event, app.pick(event));
});
ui.canvas.addEventListener("pointermove", (event) => app.modes[ui.mode.value].pointermove?.(event));
ui.canvas.addEventListener("pointerup", () => {
  app.modes.edit.pointerup();
  app.modes.field.pointerup();
});

installTestHooks(app);

// ----------------------------------------------------------------- start ---
const params = new URLSearchParams(location.search);
if ([...ui.mode.options].some((o) => o.value === params.get("mode"))) ui.mode.value = params.get("mode");
if ([...ui.quantity.options].some((o) => o.value === params.get("quantity"))) ui.quantity.value = params.get("quantity");
app.view.resize();
app.refreshMode();
const requested = params.get("mesh") ?? SAMPLES[0][0];
ui.sample.value = SAMPLES.some(([f]) => f === requested) ? requested : "";
loadSample(requested);
