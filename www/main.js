// The demo page: three.js view, controls, legend; all mesh computation runs
// in worker.js. Modes: curvature colouring, direction-field strokes, geodesic
// distance from a clicked point.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { colorMap, drawColorBar, drawHistogram, formatNumber, robustRange } from "./colormap.js";
import { Cancelled, ComputeWorker } from "./compute.js";
import { EditMode } from "./edit.js";

const $ = (id) => document.getElementById(id);
const ui = {
  status: $("status"), statusText: $("status-text"), stats: $("stats"), degrees: $("degrees"), diagnostics: $("diagnostics"),
  sample: $("sample"), file: $("file"), mode: $("mode"), hint: $("hint"), quantity: $("quantity"), lambda: $("lambda"),
  lambdaValue: $("lambda-value"), directions: $("directions"), degree: $("degree"), constraintCount: $("constraint-count"),
  undo: $("undo"), clear: $("clear"), isolines: $("isolines"), isolinesValue: $("isolines-value"), sourceInfo: $("source-info"),
  threshold: $("threshold"), thresholdValue: $("threshold-value"),
  flat: $("flat"), wire: $("wire"), clip: $("clip"), rangeMin: $("range-min"), rangeMax: $("range-max"), png: $("png"),
  csv: $("csv"), timing: $("timing"), canvas: $("viewport"), legend: $("legend"), legendTitle: $("legend-title"),
  histogram: $("histogram"), colorbar: $("colorbar"), tickLo: $("tick-lo"), tickMid: $("tick-mid"), tickHi: $("tick-hi"),
  error: $("error"), drop: $("drop"), stage: $("stage"),
  paramMethod: $("param-method"), paramColor: $("param-color"), checker: $("checker"), checkerValue: $("checker-value"),
  paramInfo: $("param-info"), uvBox: $("uv-box"), uvInset: $("uv-inset"), uvCaption: $("uv-caption"),
  legendMissing: $("legend-missing"), legendMissingText: $("legend-missing-text"),
  notice: $("notice"), noticeItems: $("notice-items"), repair: $("repair"), revert: $("revert"), dismiss: $("dismiss"),
  handleRadius: $("handle-radius"), handleRadiusValue: $("handle-radius-value"), anchorDistance: $("anchor-distance"),
  anchorDistanceValue: $("anchor-distance-value"), editUndo: $("edit-undo"), editReset: $("edit-reset"), editInfo: $("edit-info"),
  cancel: $("cancel"), exportObj: $("export-obj"), exportUvObj: $("export-uv-obj"), exportField: $("export-field"), exportFieldLines: $("export-field-lines"),
};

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

const QUANTITIES = {
  mean: { label: "Mean curvature H (shape operator)", kind: "diverging" },
  gaussian: { label: "Gaussian curvature K (shape operator)", kind: "diverging" },
  "mean-vertex": { label: "Mean curvature H (Laplacian)", kind: "diverging" },
  k1: { label: "Principal curvature k₁ (adjoint)", kind: "diverging" },
  k2: { label: "Principal curvature k₂ (adjoint)", kind: "diverging" },
  area: { label: "Face area", kind: "sequential" },
  geodesic: { label: "Geodesic distance", kind: "sequential" },
  qc: { label: "Quasi-conformal distortion σ₁/σ₂", kind: "sequential" },
  "area-distortion": { label: "Area distortion log₂ σ₁σ₂", kind: "diverging" },
};

// ---------------------------------------------------------------- worker ---
const compute = new ComputeWorker(new URL("./worker.js", import.meta.url), {
  onBusy(busy) {
    ui.status.dataset.busy = String(busy);
    ui.cancel.disabled = !busy;
    if (!busy) ui.statusText.textContent = "ready";
  },
  onProgress(text) {
    ui.statusText.textContent = `${text}…`;
  },
  onCrash(message) {
    showError(`The compute worker failed (${message}); it was restarted and the mesh reloaded.`);
  },
  // A fresh worker holds no mesh: load the one the page shows (repaired again if it was).
  async restore() {
    if (!state.original) return;
    await compute.call("load", { text: state.original.text });
    if (state.repaired) await compute.call("repair");
  },
});
const call = (type, args, transfer) => compute.call(type, args, transfer);

function showError(message) {
  ui.error.textContent = message;
  ui.error.hidden = false;
}

function clearError() {
  ui.error.hidden = true;
  ui.error.textContent = "";
}

// ----------------------------------------------------------------- scene ---
const renderer = new THREE.WebGLRenderer({ canvas: ui.canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(Math.min(2, window.devicePixelRatio));
renderer.setClearColor(0xeef0f4);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
const controls = new OrbitControls(camera, ui.canvas);
controls.enableDamping = true;
scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 1.6));
const keyLight = new THREE.DirectionalLight(0xffffff, 1.4);
camera.add(keyLight);
keyLight.position.set(1, 1.5, 2);
scene.add(camera);

const material = new THREE.MeshStandardMaterial({
  vertexColors: true, roughness: 0.75, metalness: 0.0, side: THREE.DoubleSide,
  polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
});
// Checkerboard for the parameterization view: vertex colours × texture.
const checkerTexture = (() => {
  const c = document.createElement("canvas");
  c.width = c.height = 128;
  const g = c.getContext("2d");
  g.fillStyle = "#ffffff";
  g.fillRect(0, 0, 128, 128);
  g.fillStyle = "#5b6270";
  g.fillRect(0, 0, 64, 64);
  g.fillRect(64, 64, 64, 64);
  const t = new THREE.CanvasTexture(c);
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  t.colorSpace = THREE.SRGBColorSpace;
  t.anisotropy = 4;
  return t;
})();
const checkerMaterial = material.clone();
checkerMaterial.map = checkerTexture;
const wireMaterial = new THREE.LineBasicMaterial({ color: 0x1c2330, transparent: true, opacity: 0.28 });
const group = new THREE.Group();
scene.add(group);
let surface = null; // THREE.Mesh
let wire = null;
let overlays = new THREE.Group();
group.add(overlays);

const state = {
  geometry: null, stats: null, name: "", meanEdge: 1, center: new THREE.Vector3(), radius: 1,
  values: null, at: "vertex", quantity: "mean", d1: null, d2: null,
  strokes: [], field: null, source: null, lines: null, renders: 0, contours: null,
};
const edit = new EditMode({
  state, ui, camera, canvas: ui.canvas,
  call: (type, args, transfer) => call(type, args, transfer),
  guarded: (action) => guarded(action),
  showTiming: (what, ms) => showTiming(what, ms),
  updateShape: (positions) => updateShape(positions),
  drawMarkers: () => drawOverlays(),
});


function resize() {
  const { clientWidth: w, clientHeight: h } = ui.stage;
  renderer.setSize(w, h, false);
  camera.aspect = w / Math.max(1, h);
  camera.updateProjectionMatrix();
  requestRender();
}
new ResizeObserver(resize).observe(ui.stage);

// Render on demand (orbiting, damping, new colours or overlays), not every
// frame: an idle page then costs nothing, and the worker keeps the CPU.
let scheduled = false;
function requestRender() {
  if (scheduled) return;
  scheduled = true;
  requestAnimationFrame(() => {
    scheduled = false;
    const moving = controls.update();
    renderer.render(scene, camera);
    state.renders++;
    if (moving) requestRender();
  });
}
controls.addEventListener("change", requestRender);

// -------------------------------------------------------------- geometry ---
function buildSurface() {
  const g = state.geometry;
  const flat = ui.flat.checked || state.at === "face";
  const geometry = new THREE.BufferGeometry();
  if (flat) {
    // Copies: edit mode moves the drawn vertices, and the rest shape must survive it.
    geometry.setAttribute("position", new THREE.BufferAttribute(g.flatPosition.slice(), 3));
    geometry.setAttribute("normal", new THREE.BufferAttribute(ui.flat.checked ? g.flatNormal : smoothNormalsForFlat(g), 3));
  } else {
    geometry.setAttribute("position", new THREE.BufferAttribute(g.position.slice(), 3));
    geometry.setAttribute("normal", new THREE.BufferAttribute(g.normal, 3));
    geometry.setIndex(new THREE.BufferAttribute(g.index, 1));
  }
  geometry.setAttribute("color", new THREE.BufferAttribute(new Float32Array(geometry.attributes.position.count * 3).fill(0.8), 3));
  const param = ui.mode.value === "param" && state.param;
  if (param) geometry.setAttribute("uv", new THREE.BufferAttribute(checkerCoordinates(flat ? g.flatVertexOf : null), 2));
  if (surface) {
    group.remove(surface);
    surface.geometry.dispose();
  }
  surface = new THREE.Mesh(geometry, param ? checkerMaterial : material);
  surface.userData.flat = flat;
  group.add(surface);
  if (ui.mode.value === "edit" && edit.positions) updateShape(edit.positions);
  paint();
  requestRender();
}

/** Texture coordinates from the parameterization, one checker square per 1/n of its extent. */
function checkerCoordinates(vertexOf) {
  const { uv, box } = state.param;
  const n = Number(ui.checker.value) / 2;
  const count = vertexOf ? vertexOf.length : uv.length / 2;
  const out = new Float32Array(2 * count);
  const size = Math.max(box[2] - box[0], box[3] - box[1]) || 1;
  for (let i = 0; i < count; i++) {
    const v = vertexOf ? vertexOf[i] : i;
    const [u, w] = [uv[2 * v], uv[2 * v + 1]];
    out[2 * i] = Number.isFinite(u) ? ((u - box[0]) / size) * n : 0;
    out[2 * i + 1] = Number.isFinite(w) ? ((w - box[1]) / size) * n : 0;
  }
  return out;
}

function smoothNormalsForFlat(g) {
  const out = new Float32Array(g.flatPosition.length);
  for (let i = 0; i < g.flatVertexOf.length; i++) out.set(g.normal.subarray(3 * g.flatVertexOf[i], 3 * g.flatVertexOf[i] + 3), 3 * i);
  return out;
}

function buildWire() {
  if (wire) {
    group.remove(wire);
    wire.geometry.dispose();
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.BufferAttribute(state.geometry.edgePositions.slice(), 3));
  wire = new THREE.LineSegments(geometry, wireMaterial);
  wire.visible = ui.wire.checked;
  group.add(wire);
  requestRender();
}

function frame() {
  const p = state.geometry.position;
  const box = new THREE.Box3();
  const v = new THREE.Vector3();
  for (let i = 0; i < p.length; i += 3) box.expandByPoint(v.set(p[i], p[i + 1], p[i + 2]));
  box.getCenter(state.center);
  state.radius = Math.max(1e-9, box.getSize(v).length() / 2);
  const e = state.geometry.edgePositions;
  let total = 0;
  for (let i = 0; i < e.length; i += 6) total += Math.hypot(e[i + 3] - e[i], e[i + 4] - e[i + 1], e[i + 5] - e[i + 2]);
  state.meanEdge = total / Math.max(1, e.length / 6);
  controls.target.copy(state.center);
  camera.near = state.radius / 100;
  camera.far = state.radius * 100;
  camera.position.copy(state.center).add(new THREE.Vector3(-0.55, 0.3, -1).normalize().multiplyScalar(state.radius * 3.1));
  camera.updateProjectionMatrix();
  controls.update();
  requestRender();
}

// ---------------------------------------------------------------- colour ---
function currentRange() {
  const kind = QUANTITIES[state.quantity].kind;
  let [lo, hi] = robustRange(state.values, Number(ui.clip.value) || 0, kind);
  if (state.quantity === "geodesic") lo = 0;
  const userLo = parseFloat(ui.rangeMin.value);
  const userHi = parseFloat(ui.rangeMax.value);
  if (Number.isFinite(userLo)) lo = userLo;
  if (Number.isFinite(userHi)) hi = userHi;
  if (!(hi > lo)) hi = lo + 1e-12;
  return [lo, hi, kind];
}

function paint() {
  if (!surface || !state.values) return;
  const [lo, hi, kind] = currentRange();
  const map = colorMap(kind);
  const colors = surface.geometry.attributes.color;
  const g = state.geometry;
  if (ui.mode.value === "field" || ui.mode.value === "contours" || ui.mode.value === "edit") {
    // Glyphs and lines read best on a plain surface.
    for (let i = 0; i < colors.count; i++) colors.setXYZ(i, 0.86, 0.87, 0.9);
    colors.needsUpdate = true;
    ui.legend.hidden = true;
    requestRender();
    return;
  }
  const valueAt = surface.userData.flat
    ? state.at === "face" ? (i) => state.values[g.flatFaceOf[i]] : (i) => state.values[g.flatVertexOf[i]]
    : (i) => state.values[i];
  for (let i = 0; i < colors.count; i++) {
    const value = valueAt(i);
    const [r, gr, b] = Number.isFinite(value) ? map((value - lo) / (hi - lo)) : [0.55, 0.57, 0.6];
    colors.setXYZ(i, r, gr, b);
  }
  if (ui.mode.value === "param" && state.param) drawInset(map, lo, hi);
  colors.needsUpdate = true;
  // Legend.
  ui.legend.hidden = false;
  ui.legendTitle.textContent = `${QUANTITIES[state.quantity].label}, per ${state.at}`;
  drawColorBar(ui.colorbar, map);
  drawHistogram(ui.histogram, state.values, lo, hi, map);
  ui.tickLo.textContent = formatNumber(lo, hi - lo);
  ui.tickMid.textContent = formatNumber((lo + hi) / 2, hi - lo);
  ui.tickHi.textContent = formatNumber(hi, hi - lo);
  showMissing();
  requestRender();
}

/** The legend's count of elements drawn in the "no value" grey. */
function showMissing() {
  let undefinedCount = 0;
  let unreachable = 0;
  for (const v of state.values) {
    if (Number.isNaN(v)) undefinedCount++;
    else if (!Number.isFinite(v)) unreachable++;
  }
  const noun = (n) => `${n} ${state.at === "face" ? "face" : "vertex"}${n === 1 ? "" : state.at === "face" ? "s" : "es"}`.replace("vertexes", "vertices");
  const parts = [];
  if (undefinedCount) parts.push(`${noun(undefinedCount)} without a value (NaN)`);
  if (unreachable) parts.push(`${noun(unreachable)} not reached (another component)`);
  ui.legendMissing.hidden = parts.length === 0;
  ui.legendMissingText.textContent = parts.join("; ");
}

// -------------------------------------------------------------- overlays ---
function clearOverlays() {
  overlays.traverse((o) => o.geometry?.dispose());
  group.remove(overlays);
  overlays = new THREE.Group();
  group.add(overlays);
}

function segments(positions, color, opacity = 1) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute("position", new THREE.BufferAttribute(positions, 3));
  return new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity }));
}

/** Glyphs of an n-direction field: n rays for odd n, n/2 centred segments for even n. */
function fieldGlyphs(directions, degree, length) {
  const g = state.geometry;
  const count = g.position.length / 3;
  const stride = Math.max(1, Math.ceil(count / 20000));
  const rays = degree % 2 === 1 ? degree : degree / 2;
  const out = new Float32Array(Math.ceil(count / stride) * rays * 6);
  let k = 0;
  const p = new THREE.Vector3(), n = new THREE.Vector3(), d = new THREE.Vector3(), b = new THREE.Vector3(), r = new THREE.Vector3();
  for (let v = 0; v < count; v += stride) {
    p.fromArray(g.position, 3 * v);
    n.fromArray(g.normal, 3 * v);
    d.fromArray(directions, 3 * v);
    // No direction at vertices in no face (NaN): no glyph.
    if (!Number.isFinite(d.x + d.y + d.z + n.x + n.y + n.z)) continue;
    b.crossVectors(n, d);
    p.addScaledVector(n, 0.02 * length);
    for (let j = 0; j < rays; j++) {
      const angle = (2 * Math.PI * j) / degree;
      r.copy(d).multiplyScalar(Math.cos(angle)).addScaledVector(b, Math.sin(angle)).multiplyScalar(length);
      const from = degree % 2 === 1 ? p : p.clone().addScaledVector(r, -0.5);
      const to = degree % 2 === 1 ? p.clone().add(r) : p.clone().addScaledVector(r, 0.5);
      out.set([from.x, from.y, from.z, to.x, to.y, to.z], 6 * k++);
    }
  }
  return out.subarray(0, 6 * k);
}

/** The centroid of face f, lifted a little along its vertices' mean normal. */
function faceCentroid(f, lift = 0) {
  const g = state.geometry;
  const c = new THREE.Vector3();
  const normal = new THREE.Vector3();
  const n = g.faceOffsets[f + 1] - g.faceOffsets[f];
  for (let i = g.faceOffsets[f]; i < g.faceOffsets[f + 1]; i++) {
    c.add(new THREE.Vector3().fromArray(g.position, 3 * g.faceVertices[i]));
    normal.add(new THREE.Vector3().fromArray(g.normal, 3 * g.faceVertices[i]));
  }
  return c.multiplyScalar(1 / n).addScaledVector(normal.normalize(), lift);
}

function markers(points, colors, size) {
  const mesh = new THREE.InstancedMesh(new THREE.SphereGeometry(size, 12, 8), new THREE.MeshStandardMaterial({ roughness: 0.5 }), points.length);
  const m = new THREE.Matrix4();
  points.forEach((p, i) => {
    mesh.setMatrixAt(i, m.makeTranslation(p.x, p.y, p.z));
    mesh.setColorAt(i, new THREE.Color(colors[i]));
  });
  return mesh;
}

function strokeObject(points) {
  const object = new THREE.Group();
  object.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), new THREE.LineBasicMaterial({ color: 0xf08c00 })));
  object.add(markers(points, points.map(() => 0xf08c00), 0.22 * state.meanEdge));
  return object;
}

function drawOverlays() {
  clearOverlays();
  const mode = ui.mode.value;
  const length = 0.8 * state.meanEdge;
  if (mode === "view" && ui.directions.checked && state.d1) {
    overlays.add(segments(fieldGlyphs(state.d1, 2, length), 0x1c2330, 0.85));
    overlays.add(segments(fieldGlyphs(state.d2, 2, 0.6 * length), 0x7a8496, 0.7));
  }
  if (mode === "field") {
    if (state.field) {
      overlays.add(segments(fieldGlyphs(state.field.directions, state.field.degree, length), 0x1c2330, 0.9));
      const points = Array.from(state.field.singularFaces, (f) => faceCentroid(f, 0.3 * state.meanEdge));
      const colors = Array.from(state.field.singularIndices, (i) => (i > 0 ? 0xd6453d : 0x3a6fd8));
      if (points.length) overlays.add(markers(points, colors, 0.9 * state.meanEdge));
    }
    for (const stroke of state.strokes) overlays.add(strokeObject(stroke.points));
  }
  if (mode === "geodesic") {
    if (state.lines?.length) overlays.add(segments(state.lines, 0x1c2330, 0.8));
    if (state.source !== null) overlays.add(markers([new THREE.Vector3().fromArray(state.geometry.position, 3 * state.source)], [0xf08c00], 0.6 * state.meanEdge));
  }
  if (mode === "edit" && edit.handle) {
    const p = edit.currentPositions();
    const sample = (list) => list.filter((_, i) => i % Math.max(1, Math.ceil(list.length / 1500)) === 0);
    const handle = sample(edit.handle.inHandle).map((v) => new THREE.Vector3().fromArray(p, 3 * v));
    const anchors = sample(edit.handle.anchored).map((v) => new THREE.Vector3().fromArray(p, 3 * v));
    if (handle.length) overlays.add(markers(handle, handle.map(() => 0xf08c00), 0.25 * state.meanEdge));
    if (anchors.length) overlays.add(markers(anchors, anchors.map(() => 0x5d6778), 0.18 * state.meanEdge));
  }
  if (mode === "contours" && state.contours) {
    overlays.add(segments(state.contours.silhouette, 0x000000, 1));
    overlays.add(segments(state.contours.suggestive, 0x2a3550, 0.9));
  }
  wireMaterial.opacity = mode === "field" || mode === "contours" ? 0.12 : 0.28;
  updateExports();
  requestRender();
}

// ------------------------------------------------------------- computing ---
function showTiming(what, ms) {
  ui.timing.textContent = `${what}: ${ms < 1000 ? `${ms.toFixed(1)} ms` : `${(ms / 1000).toFixed(2)} s`} (in the worker)`;
}

async function computeQuantity() {
  const quantity = ui.quantity.value;
  const result = await call("quantity", { quantity, lambda: Number(ui.lambda.value) });
  state.quantity = quantity;
  state.values = result.values;
  state.d1 = result.d1 ?? state.d1;
  state.d2 = result.d2 ?? state.d2;
  const rebuild = state.at !== result.at || !surface || surface.material === checkerMaterial;
  state.at = result.at;
  if (rebuild) buildSurface();
  else paint();
  drawOverlays();
  showTiming(QUANTITIES[quantity].label, result.ms);
}

async function ensureDirections() {
  if (state.d1) return;
  const result = await call("quantity", { quantity: "k1", lambda: 1 });
  state.d1 = result.d1;
  state.d2 = result.d2;
}

async function solveField() {
  const degree = Number(ui.degree.value);
  const constraints = state.strokes.flatMap((s) => s.constraints);
  const result = await call("field", { degree, constraints, lambda: 1 });
  state.field = { degree, directions: result.directions, singularFaces: result.singularFaces, singularIndices: result.singularIndices };
  drawOverlays();
  const total = Array.from(result.singularIndices).reduce((s, x) => s + x, 0);
  showTiming(`${degree}-direction field, ${constraints.length} constraints, ${result.singularFaces.length} singularities (Σ index ${formatNumber(total)})`, result.ms);
}

async function computeGeodesic() {
  if (state.source === null) return;
  const count = Number(ui.isolines.value);
  // Isoline spacing from the farthest distance seen so far (or the mesh size).
  const spacing = count > 0 ? (state.geodesicMax ?? 2 * state.radius) / count : 0;
  const result = await call("geodesic", { source: state.source, lambda: 1, spacing });
  state.geodesicMax = result.values.reduce((m, x) => (Number.isFinite(x) && x > m ? x : m), 0);
  if (count > 0 && Math.abs(state.geodesicMax / count - spacing) > 0.05 * spacing) {
    return computeGeodesic(); // first click: redo with the right spacing
  }
  state.quantity = "geodesic";
  state.values = result.values;
  state.lines = result.lines;
  if (state.at !== "vertex") {
    state.at = "vertex";
    buildSurface();
  } else paint();
  drawOverlays();
  showTiming("geodesic distance (heat method) + isolines", result.ms);
}

async function computeParameterization() {
  const method = ui.paramMethod.value;
  if (!state.param || state.param.method !== method) {
    const result = await call("parameterize", { method });
    const box = [Infinity, Infinity, -Infinity, -Infinity];
    for (let i = 0; i < result.uv.length; i += 2) {
      if (!Number.isFinite(result.uv[i])) continue;
      box[0] = Math.min(box[0], result.uv[i]);
      box[1] = Math.min(box[1], result.uv[i + 1]);
      box[2] = Math.max(box[2], result.uv[i]);
      box[3] = Math.max(box[3], result.uv[i + 1]);
    }
    state.param = { ...result, method, box };
    const label = ui.paramMethod.selectedOptions[0].textContent;
    ui.paramInfo.textContent = `${label}: ${result.detail}. Area-weighted mean σ₁/σ₂ = ${result.meanConformal.toFixed(4)}` +
      (result.removed ? `; opened by a hole of ${result.removed} faces (grey)` : "") +
      (result.skipped.length ? `; ${result.skipped.length} component${result.skipped.length === 1 ? "" : "s"} skipped (grey): ${result.skipped.join("; ")}` : "") + ".";
    ui.uvCaption.textContent = `parameter domain — ${label}`;
    showTiming(`${label} (${result.detail})`, result.ms);
  }
  const { conformal, area } = state.param;
  if (ui.paramColor.value === "qc") {
    state.quantity = "qc";
    state.values = conformal;
  } else {
    state.quantity = "area-distortion";
    state.values = area.map((a) => Math.log2(a));
  }
  state.at = "face";
  buildSurface();
  drawOverlays();
}

/** The flattened mesh, each polygon filled with the current colour. */
function drawInset(map, lo, hi) {
  const canvas = ui.uvInset;
  const g = canvas.getContext("2d");
  const { uv, box } = state.param;
  const { faceOffsets, faceVertices } = state.geometry;
  const size = Math.max(box[2] - box[0], box[3] - box[1]) || 1;
  const pad = 10;
  const scale = (canvas.width - 2 * pad) / size;
  const x = (u) => pad + (u - box[0]) * scale + ((size - (box[2] - box[0])) * scale) / 2;
  const y = (w) => canvas.height - pad - (w - box[1]) * scale - ((size - (box[3] - box[1])) * scale) / 2;
  g.fillStyle = "#ffffff";
  g.fillRect(0, 0, canvas.width, canvas.height);
  const faces = faceOffsets.length - 1;
  g.lineWidth = 0.4;
  g.strokeStyle = faces < 12000 ? "rgba(20, 25, 35, 0.35)" : "rgba(0, 0, 0, 0)";
  for (let f = 0; f < faces; f++) {
    const value = state.values[f];
    if (!Number.isFinite(value)) continue;
    g.beginPath();
    for (let k = faceOffsets[f]; k < faceOffsets[f + 1]; k++) {
      const v = faceVertices[k];
      if (k === faceOffsets[f]) g.moveTo(x(uv[2 * v]), y(uv[2 * v + 1]));
      else g.lineTo(x(uv[2 * v]), y(uv[2 * v + 1]));
    }
    g.closePath();
    const [r, gr, b] = map((value - lo) / (hi - lo));
    g.fillStyle = `rgb(${Math.round(255 * r)}, ${Math.round(255 * gr)}, ${Math.round(255 * b)})`;
    g.fill();
    g.stroke();
  }
}

// Contours follow the camera: one request in flight, then the latest camera.
let contoursInFlight = false;
let contoursStale = false;
async function computeContours() {
  if (ui.mode.value !== "contours" || !state.geometry) return;
  if (contoursInFlight) {
    contoursStale = true;
    return;
  }
  contoursInFlight = true;
  try {
    // The derivative scale grows like curvature over length: scale by the mesh size.
    const threshold = Number(ui.threshold.value) / (state.radius * state.radius);
    const result = await call("contours", { camera: camera.position.toArray(), threshold });
    state.contours = result;
    drawOverlays();
    showTiming(`contours: ${result.suggestive.length / 6} suggestive, ${result.silhouette.length / 6} silhouette segments`, result.ms);
  } finally {
    contoursInFlight = false;
    if (contoursStale) {
      contoursStale = false;
      computeContours();
    }
  }
}
controls.addEventListener("change", () => ui.mode.value === "contours" && guarded(computeContours));

function updateConstraintCount() {
  const n = state.strokes.reduce((s, k) => s + k.constraints.length, 0);
  ui.constraintCount.textContent = `${n} constraint${n === 1 ? "" : "s"} in ${state.strokes.length} stroke${state.strokes.length === 1 ? "" : "s"}`;
}

async function refreshMode() {
  const mode = ui.mode.value;
  for (const s of document.querySelectorAll("section[data-mode]")) s.hidden = s.dataset.mode !== mode;
  ui.hint.textContent = {
    view: "Drag to orbit, scroll to zoom, right-drag to pan.",
    field: "Drag on the surface to draw a stroke: its direction constrains the field. Right-drag to orbit.",
    geodesic: "Click a point on the surface: colour and isolines show the distance from it.",
    contours: "Orbit the camera: suggestive contours and silhouettes are recomputed for every view.",
    param: "The checkerboard follows the parameterization; the inset shows the flattened mesh, coloured by distortion.",
    edit: "Click the surface to pick a handle, then drag it (Shift-drag turns it); the far side stays anchored. Right-drag to orbit.",
  }[mode];
  ui.uvBox.hidden = mode !== "param";
  controls.mouseButtons = mode === "field" || mode === "edit"
    ? { LEFT: null, MIDDLE: THREE.MOUSE.DOLLY, RIGHT: THREE.MOUSE.ROTATE }
    : { LEFT: THREE.MOUSE.ROTATE, MIDDLE: THREE.MOUSE.DOLLY, RIGHT: THREE.MOUSE.PAN };
  if (!state.geometry) return;
  // Other modes compute on the rest shape, so they show it; edit mode shows its deformation.
  updateShape(mode === "edit" && edit.positions ? edit.positions : state.geometry.position);
  if (mode !== "param" && surface?.material === checkerMaterial) {
    // Leaving the parameterization view: plain material, values recomputed.
    state.values = null;
    buildSurface();
  }
  paint();
  if (mode === "view") await computeQuantity();
  if (mode === "field") {
    if (!state.values || state.quantity === "geodesic") await computeQuantity();
    await solveField();
  }
  if (mode === "geodesic") {
    if (state.source !== null) await computeGeodesic();
    else drawOverlays();
  }
  if (mode === "contours") {
    if (!state.values || state.quantity === "geodesic") await computeQuantity();
    paint();
    await computeContours();
  }
  if (mode === "param") await computeParameterization();
  if (mode === "edit") drawOverlays();
}

// --------------------------------------------------------------- loading ---
async function loadText(text, name) {
  clearError();
  const result = await call("load", { text });
  state.original = { text, name };
  state.repaired = null;
  await show(result, name);
}

/** Shows a mesh the worker has made current (loaded or repaired): resets every view of the previous one. */
async function show(result, name) {
  state.geometry = result.geometry;
  state.stats = result.stats;
  state.name = name;
  state.strokes = [];
  state.field = null;
  state.source = null;
  state.lines = null;
  state.contours = null;
  state.d1 = state.d2 = null;
  state.values = null;
  state.geodesicMax = undefined;
  state.param = null;
  edit.reset();
  surface && group.remove(surface);
  surface = null;
  updateConstraintCount();
  showStats(result.stats, name);
  showNotice(result.stats);
  frame();
  buildWire();
  showTiming(`loaded ${name}`, result.ms);
  await refreshMode();
  if (!surface) await computeQuantity();
}

function showStats(s, name) {
  ui.stats.textContent = `${name}: ${s.vertexCount} vertices, ${s.faceCount} faces, ${s.edgeCount} edges, ` +
    `${s.boundaryLoops} boundary loop${s.boundaryLoops === 1 ? "" : "s"}, χ = ${s.eulerCharacteristic}; ` +
    `non-planarity up to ${formatNumber(s.maxNonPlanarity)} × mean edge (${s.nonPlanarFaces} faces)`;
  ui.degrees.replaceChildren(...s.faceDegrees.map(([d, c]) => Object.assign(document.createElement("span"), { textContent: `${d}-gons ${c}` })));
  const problems = s.problems.length ? s.problems : ["No problems: a manifold, consistently oriented polygon mesh."];
  ui.diagnostics.replaceChildren(...problems.map((p) => Object.assign(document.createElement("li"), { textContent: p })));
}

/**
 * The banner under the view's top edge: what the mesh's defects mean for the
 * values shown, and the one-button repair (`Mesh.cleaned()`) when it would
 * change something, or the way back once it did.
 */
function showNotice(s) {
  const items = [];
  if (state.repaired) {
    const done = repairChanges(state.repaired, { merge: "merged", remove: "removed", flip: "flipped", orientation: " to a consistent orientation" });
    items.push(`Repaired: ${done.join(", ")}.`);
  }
  if (s.degenerateFaces) items.push(`${plural(s.degenerateFaces, "face has", "faces have")} zero area: per-face values there are undefined (grey).`);
  if (s.verticesWithoutArea) items.push(`${plural(s.verticesWithoutArea, "vertex touches", "vertices touch")} only zero-area faces: no curvature there (grey).`);
  if (s.isolatedVertices) items.push(`${plural(s.isolatedVertices, "vertex is", "vertices are")} in no face: left out of every solve.`);
  if (s.verticesWithoutNormal) items.push(`${plural(s.verticesWithoutNormal, "vertex uses", "vertices use")} a fallback normal (the vector areas of its faces cancel).`);
  if (s.nonManifoldEdges || s.nonManifoldVertices) {
    items.push(`${plural(s.nonManifoldEdges, "non-manifold edge", "non-manifold edges")} and ${plural(s.nonManifoldVertices, "non-manifold vertex", "non-manifold vertices")}: operators work there; parameterization skips those components.`);
  }
  if (s.inconsistentlyOrientedEdges) items.push(`${plural(s.inconsistentlyOrientedEdges, "edge joins", "edges join")} faces of opposite orientation: signs of curvature flip across them.`);
  if (s.faceComponents > 1 && items.length) items.push(`${s.faceComponents} separate components: each is solved by itself.`);
  const fixes = repairChanges(s.repair, { merge: "merge", remove: "remove", flip: "flip", orientation: "" });
  if (fixes.length && !items.length) items.push("The mesh has duplicate vertices.");
  ui.repair.hidden = fixes.length === 0;
  ui.repair.textContent = fixes.length ? `Repair: ${fixes.join(", ")}` : "";
  ui.revert.hidden = !state.repaired;
  ui.noticeItems.replaceChildren(...items.map((t) => Object.assign(document.createElement("li"), { textContent: t })));
  ui.notice.hidden = items.length === 0;
}

const plural = (n, one, many) => `${n} ${n === 1 ? one : many}`;

/** What a repair changes (`cleaned()`'s counts), in the given verbs. */
function repairChanges(r, { merge, remove, flip, orientation }) {
  return [
    r.mergedVertices && `${merge} ${plural(r.mergedVertices, "duplicate vertex", "duplicate vertices")}`,
    r.removedFaces && `${remove} ${plural(r.removedFaces, "zero-area face", "zero-area faces")}`,
    r.removedVertices && `${remove} ${plural(r.removedVertices, "unused vertex", "unused vertices")}`,
    r.flippedFaces && `${flip} ${plural(r.flippedFaces, "face", "faces")}${orientation}`,
  ].filter(Boolean);
}

async function repairMesh() {
  clearError();
  const result = await call("repair");
  state.repaired = result.repaired;
  await show(result, state.name);
  showTiming(`repaired ${state.name}`, result.ms);
}

async function revertMesh() {
  const { text, name } = state.original;
  clearError();
  const result = await call("load", { text });
  state.repaired = null;
  await show(result, name);
}

async function loadUrl(url, name) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`could not fetch ${url}: HTTP ${response.status}`);
  await loadText(await response.text(), name);
}

async function guarded(action) {
  try {
    await action();
  } catch (e) {
    if (e instanceof Cancelled) ui.timing.textContent = "cancelled: the last result stays on screen";
    else showError(e instanceof Error ? e.message : String(e));
  }
}

async function loadFile(file) {
  if (!file) return;
  const text = await file.text();
  try {
    await loadText(text, file.name);
    ui.sample.value = "";
  } catch (e) {
    showError(`${file.name}: ${e.message}\nThe current mesh (${state.name || "none"}) is kept.`);
  }
}

// ---------------------------------------------------------------- events ---
for (const [file, label] of SAMPLES) ui.sample.append(new Option(label, file));
ui.sample.append(new Option("(your file)", ""));
ui.sample.onchange = () => ui.sample.value && guarded(() => loadUrl(`./meshes/${ui.sample.value}`, ui.sample.selectedOptions[0].textContent));
ui.file.onchange = () => loadFile(ui.file.files[0]).finally(() => (ui.file.value = ""));
ui.mode.onchange = () => guarded(refreshMode);
ui.quantity.onchange = () => guarded(computeQuantity);
ui.lambda.oninput = () => (ui.lambdaValue.textContent = ui.lambda.value);
ui.lambda.onchange = () => guarded(computeQuantity);
ui.directions.onchange = () => guarded(async () => (ui.directions.checked && (await ensureDirections()), drawOverlays()));
ui.degree.onchange = () => guarded(solveField);
ui.undo.onclick = () => guarded(async () => (state.strokes.pop(), updateConstraintCount(), await solveField()));
ui.clear.onclick = () => guarded(async () => ((state.strokes = []), updateConstraintCount(), await solveField()));
ui.isolines.oninput = () => (ui.isolinesValue.textContent = ui.isolines.value);
ui.threshold.oninput = () => (ui.thresholdValue.textContent = ui.threshold.value);
ui.threshold.onchange = () => guarded(computeContours);
ui.isolines.onchange = () => guarded(computeGeodesic);
ui.flat.onchange = () => state.geometry && buildSurface();
ui.paramMethod.onchange = () => guarded(computeParameterization);
ui.paramColor.onchange = () => guarded(computeParameterization);
ui.checker.oninput = () => {
  ui.checkerValue.textContent = ui.checker.value;
  if (ui.mode.value === "param" && state.param) buildSurface();
};
ui.repair.onclick = () => guarded(repairMesh);
ui.revert.onclick = () => guarded(revertMesh);
ui.dismiss.onclick = () => (ui.notice.hidden = true);
ui.wire.onchange = () => wire && ((wire.visible = ui.wire.checked), requestRender());
for (const input of [ui.clip, ui.rangeMin, ui.rangeMax]) input.oninput = paint;

ui.png.onclick = () => {
  renderer.render(scene, camera);
  ui.canvas.toBlob((blob) => download(blob, `${baseName()}-${state.quantity}.png`));
};
ui.csv.onclick = () => {
  if (!state.values) return;
  const rows = [state.at === "vertex" ? `vertex,x,y,z,${state.quantity}` : `face,${state.quantity}`];
  const p = state.geometry.position;
  state.values.forEach((v, i) => rows.push(state.at === "vertex" ? `${i},${p[3 * i]},${p[3 * i + 1]},${p[3 * i + 2]},${v}` : `${i},${v}`));
  const what = state.quantity === "geodesic" ? `geodesic-from-vertex-${state.source}` : `${state.quantity}-per-${state.at}`;
  download(new Blob([rows.join("\n") + "\n"], { type: "text/csv" }), `${baseName()}-${what}.csv`);
};
ui.exportObj.onclick = () =>
  guarded(async () => {
    if (ui.mode.value === "edit" && edit.positions) {
      download(new Blob([editedObj(edit.positions)], { type: "text/plain" }), `${baseName()}-edited.obj`);
      return;
    }
    const { text } = await call("export-obj");
    download(new Blob([text], { type: "text/plain" }), `${baseName()}${state.repaired ? "-repaired" : ""}.obj`);
  });
ui.exportUvObj.onclick = () => {
  if (!state.param) return;
  download(new Blob([uvObj()], { type: "text/plain" }), `${baseName()}-${state.param.method}-uv.obj`);
};
ui.exportField.onclick = () => {
  if (!state.field) return;
  const { directions, degree } = state.field;
  const p = state.geometry.position;
  const rows = ["vertex,x,y,z,dx,dy,dz"];
  for (let v = 0; v < p.length / 3; v++) rows.push([v, ...p.subarray(3 * v, 3 * v + 3), ...directions.subarray(3 * v, 3 * v + 3)].join(","));
  download(new Blob([rows.join("\n") + "\n"], { type: "text/csv" }), `${baseName()}-${degree}-direction-field.csv`);
};
ui.exportFieldLines.onclick = () => {
  if (!state.field) return;
  const segments = fieldGlyphs(state.field.directions, state.field.degree, 0.8 * state.meanEdge);
  const lines = [`# ${state.field.degree}-direction field of ${state.name}: one segment per glyph ray`];
  for (let i = 0; i < segments.length; i += 3) lines.push(`v ${segments[i]} ${segments[i + 1]} ${segments[i + 2]}`);
  for (let k = 1; k <= segments.length / 3; k += 2) lines.push(`l ${k} ${k + 1}`);
  download(new Blob([lines.join("\n") + "\n"], { type: "text/plain" }), `${baseName()}-${state.field.degree}-direction-field-lines.obj`);
};

/** The mesh as OBJ with the parameterization as texture coordinates; faces with a corner outside the map (a hole, a skipped component) keep no vt. */
function uvObj() {
  const { position, faceOffsets, faceVertices } = state.geometry;
  const { uv, box } = state.param;
  const size = Math.max(box[2] - box[0], box[3] - box[1]) || 1;
  const lines = [`# ${state.name}, ${state.param.method} parameterization (vt in [0, 1])`];
  for (let v = 0; v < position.length / 3; v++) lines.push(`v ${position[3 * v]} ${position[3 * v + 1]} ${position[3 * v + 2]}`);
  for (let v = 0; v < position.length / 3; v++) {
    const [u, w] = [uv[2 * v], uv[2 * v + 1]];
    lines.push(Number.isFinite(u) && Number.isFinite(w) ? `vt ${(u - box[0]) / size} ${(w - box[1]) / size}` : "vt 0 0");
  }
  for (let f = 0; f + 1 < faceOffsets.length; f++) {
    const corners = Array.from(faceVertices.subarray(faceOffsets[f], faceOffsets[f + 1]));
    const mapped = corners.every((v) => Number.isFinite(uv[2 * v]));
    lines.push("f " + corners.map((v) => (mapped ? `${v + 1}/${v + 1}` : `${v + 1}`)).join(" "));
  }
  return lines.join("\n") + "\n";
}

/** The mesh's polygons at the edited positions, as OBJ. */
function editedObj(positions) {
  const { faceOffsets, faceVertices } = state.geometry;
  const lines = [`# ${state.name}, edited by Poisson editing (Eq. 21)`];
  for (let v = 0; v < positions.length / 3; v++) lines.push(`v ${positions[3 * v]} ${positions[3 * v + 1]} ${positions[3 * v + 2]}`);
  for (let f = 0; f + 1 < faceOffsets.length; f++) lines.push("f " + Array.from(faceVertices.subarray(faceOffsets[f], faceOffsets[f + 1]), (v) => v + 1).join(" "));
  return lines.join("\n") + "\n";
}

/** The vertex positions the surface shows (3V). */
function displayedPositions() {
  return ui.mode.value === "edit" && edit.positions ? edit.positions : state.geometry.position;
}

/** Moves the drawn surface and wireframe to `positions` (3V): the rest shape or an edit. */
function updateShape(positions) {
  if (!surface) return;
  const g = state.geometry;
  const attribute = surface.geometry.attributes.position;
  if (surface.userData.flat) {
    for (let i = 0; i < g.flatVertexOf.length; i++) attribute.setXYZ(i, positions[3 * g.flatVertexOf[i]], positions[3 * g.flatVertexOf[i] + 1], positions[3 * g.flatVertexOf[i] + 2]);
  } else {
    for (let v = 0; v < positions.length / 3; v++) attribute.setXYZ(v, positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
  }
  attribute.needsUpdate = true;
  if (positions === g.position) {
    surface.geometry.setAttribute("normal", new THREE.BufferAttribute(surface.userData.flat ? (ui.flat.checked ? g.flatNormal : smoothNormalsForFlat(g)) : g.normal, 3));
  } else {
    // A fresh attribute: the shared one holds the rest normals.
    surface.geometry.deleteAttribute("normal");
    surface.geometry.computeVertexNormals();
  }
  surface.geometry.computeBoundingSphere();
  const edges = wire?.geometry.attributes.position;
  if (edges && g.edges) {
    for (let e = 0; e < g.edges.length / 2; e++) {
      const [a, b] = [g.edges[2 * e], g.edges[2 * e + 1]];
      edges.setXYZ(2 * e, positions[3 * a], positions[3 * a + 1], positions[3 * a + 2]);
      edges.setXYZ(2 * e + 1, positions[3 * b], positions[3 * b + 1], positions[3 * b + 2]);
    }
    edges.needsUpdate = true;
  }
  requestRender();
}

/** Shows the export buttons that have something to export in this mode. */
function updateExports() {
  const mode = ui.mode.value;
  ui.exportUvObj.hidden = !(mode === "param" && state.param);
  ui.exportField.hidden = ui.exportFieldLines.hidden = !(mode === "field" && state.field);
}
ui.cancel.onclick = () => guarded(() => compute.cancel());
ui.handleRadius.oninput = () => (ui.handleRadiusValue.textContent = ui.handleRadius.value);
ui.anchorDistance.oninput = () => (ui.anchorDistanceValue.textContent = `${ui.anchorDistance.value}×`);
ui.editUndo.onclick = () => guarded(() => edit.undo());
ui.editReset.onclick = () => {
  edit.reset();
  ui.editInfo.textContent = "Click the surface to pick a handle.";
  updateShape(state.geometry.position);
  drawOverlays();
};
function baseName() {
  return (state.name || "mesh").replace(/\.obj$/i, "").replace(/[^\w.-]+/g, "_");
}
function download(blob, name) {
  const a = Object.assign(document.createElement("a"), { href: URL.createObjectURL(blob), download: name });
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

// Drag and drop anywhere on the view.
ui.stage.addEventListener("dragover", (e) => (e.preventDefault(), (ui.drop.hidden = false)));
ui.stage.addEventListener("dragleave", () => (ui.drop.hidden = true));
ui.stage.addEventListener("drop", (e) => {
  e.preventDefault();
  ui.drop.hidden = true;
  loadFile(e.dataTransfer.files[0]);
});

// Picking: the polygon under the pointer, then its nearest vertex.
const raycaster = new THREE.Raycaster();
function pick(event) {
  if (!surface) return null;
  const rect = ui.canvas.getBoundingClientRect();
  const ndc = new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(ndc, camera);
  const hit = raycaster.intersectObject(surface, false)[0];
  if (!hit) return null;
  const g = state.geometry;
  const f = g.triangleFaces[hit.faceIndex];
  let best = -1;
  let bestDistance = Infinity;
  for (let i = g.faceOffsets[f]; i < g.faceOffsets[f + 1]; i++) {
    const v = g.faceVertices[i];
    const d = hit.point.distanceToSquared(new THREE.Vector3().fromArray(displayedPositions(), 3 * v));
    if (d < bestDistance) [best, bestDistance] = [v, d];
  }
  return { point: hit.point.clone(), vertex: best };
}

let stroke = null;
ui.canvas.addEventListener("pointerdown", (event) => {
  if (event.button !== 0 || !state.geometry) return;
  const mode = ui.mode.value;
  const hit = pick(event);
  if (mode === "edit") {
    if (!hit) return;
    ui.canvas.setPointerCapture(event.pointerId);
    if (edit.handle && edit.handle.inHandle.includes(hit.vertex)) edit.startDrag(event);
    else guarded(() => edit.choose(hit.vertex));
    return;
  }
  if (mode === "geodesic") {
    if (!hit) return;
    state.source = hit.vertex;
    ui.sourceInfo.textContent = `Source: vertex ${hit.vertex}.`;
    guarded(computeGeodesic);
  } else if (mode === "field" && hit) {
    stroke = { points: [hit.point], hits: [hit] };
    ui.canvas.setPointerCapture(event.pointerId);
  }
});
ui.canvas.addEventListener("pointermove", (event) => {
  if (ui.mode.value === "edit") edit.moveDrag(event);
  if (!stroke) return;
  const hit = pick(event);
  if (hit && hit.point.distanceTo(stroke.points.at(-1)) > 0.25 * state.meanEdge) {
    stroke.points.push(hit.point);
    stroke.hits.push(hit);
    drawOverlays();
    overlays.add(strokeObject(stroke.points));
  }
});
ui.canvas.addEventListener("pointerup", () => {
  edit.endDrag();
  if (!stroke) return;
  const { points, hits } = stroke;
  stroke = null;
  if (points.length < 2) return;
  // One constraint per vertex the stroke passes, along the stroke.
  const byVertex = new Map();
  for (let i = 0; i < hits.length; i++) {
    const a = points[Math.max(0, i - 1)];
    const b = points[Math.min(points.length - 1, i + 1)];
    const d = b.clone().sub(a);
    if (d.lengthSq() > 0) byVertex.set(hits[i].vertex, d.normalize().toArray());
  }
  const constraints = [...byVertex].map(([vertex, direction]) => ({ vertex, direction }));
  state.strokes.push({ points, constraints });
  updateConstraintCount();
  guarded(solveField);
});

// Test hooks for the end-to-end tests (no effect on the page).
window.__polyddgDemo = {
  get renders() {
    return state.renders;
  },
  get ready() {
    return !compute.busy && surface !== null && !edit.solving;
  },
  /** Largest distance of a drawn vertex from its rest position (0 unless edit mode shows a deformation). */
  displacement() {
    const a = surface.geometry.attributes.position.array;
    const g = state.geometry;
    const vertexOf = surface.userData.flat ? (i) => g.flatVertexOf[i] : (i) => i;
    let largest = 0;
    for (let i = 0; i < a.length / 3; i++) {
      const v = vertexOf(i);
      largest = Math.max(largest, Math.hypot(a[3 * i] - g.position[3 * v], a[3 * i + 1] - g.position[3 * v + 1], a[3 * i + 2] - g.position[3 * v + 2]));
    }
    return largest;
  },
  /** Makes the worker fail outside any request, as a trap would. */
  crashWorker() {
    compute.worker.postMessage({ type: "test-crash" });
  },
  /** A hash and the share of non-background pixels of the current picture. */
  picture() {
    renderer.render(scene, camera);
    const gl = renderer.getContext();
    const { drawingBufferWidth: w, drawingBufferHeight: h } = gl;
    const pixels = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    let hash = 0;
    let covered = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      const background = Math.abs(pixels[i] - 0xee) + Math.abs(pixels[i + 1] - 0xf0) + Math.abs(pixels[i + 2] - 0xf4) < 6;
      if (!background) covered++;
      hash = (hash * 31 + pixels[i] * 7 + pixels[i + 1] * 3 + pixels[i + 2]) >>> 0;
    }
    return { hash, covered: covered / (w * h) };
  },
  /** Screen position (client pixels) of a vertex, for scripted clicks and strokes. */
  screenOf(vertex) {
    const p = new THREE.Vector3().fromArray(state.geometry.position, 3 * vertex).project(camera);
    const rect = ui.canvas.getBoundingClientRect();
    return { x: rect.left + ((p.x + 1) / 2) * rect.width, y: rect.top + ((1 - p.y) / 2) * rect.height };
  },
};

// ----------------------------------------------------------------- start ---
resize();
refreshMode();
const params = new URLSearchParams(location.search);
const requested = params.get("mesh");
ui.sample.value = requested ? "" : SAMPLES[0][0];
guarded(() => (requested ? loadUrl(requested, requested.split("/").pop()) : loadUrl(`./meshes/${SAMPLES[0][0]}`, SAMPLES[0][1])));
