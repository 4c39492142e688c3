// Colouring the surface by the current values, and the legend beside it:
// title, histogram, colour bar with ticks, and the count of elements drawn in
// the "no value" grey.
import { colorMap, drawColorBar, drawHistogram, formatNumber, robustRange } from "./colormap.js";

export const QUANTITIES = {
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

const NO_VALUE = [0.55, 0.57, 0.6];
const PLAIN = [0.86, 0.87, 0.9];

/** Modes that draw lines or glyphs over a plain surface. */
const PLAIN_MODES = new Set(["field", "contours", "edit"]);

/** The colour range: robust percentiles of the values, or what the user typed. */
export function currentRange(app) {
  const { state, ui } = app;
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

/** Colours the surface by `state.values` (per vertex or per face) and redraws the legend. */
export function paint(app) {
  const { state, ui, view } = app;
  const surface = view.surface;
  if (!surface || !state.values) return;
  const colors = surface.geometry.attributes.color;
  if (PLAIN_MODES.has(ui.mode.value)) {
    for (let i = 0; i < colors.count; i++) colors.setXYZ(i, ...PLAIN);
    colors.needsUpdate = true;
    ui.legend.hidden = true;
    view.requestRender();
    return;
  }
  const [lo, hi, kind] = currentRange(app);
  const map = colorMap(kind);
  const g = state.geometry;
  const valueAt = surface.userData.flat
    ? state.at === "face" ? (i) => state.values[g.flatFaceOf[i]] : (i) => state.values[g.flatVertexOf[i]]
    : (i) => state.values[i];
  for (let i = 0; i < colors.count; i++) {
    const value = valueAt(i);
    colors.setXYZ(i, ...(Number.isFinite(value) ? map((value - lo) / (hi - lo)) : NO_VALUE));
  }
  colors.needsUpdate = true;
  if (ui.mode.value === "param" && state.param) app.param.drawInset(map, lo, hi);
  ui.legend.hidden = false;
  ui.legendTitle.textContent = `${QUANTITIES[state.quantity].label}, per ${state.at}`;
  drawColorBar(ui.colorbar, map);
  drawHistogram(ui.histogram, state.values, lo, hi, map);
  ui.tickLo.textContent = formatNumber(lo, hi - lo);
  ui.tickMid.textContent = formatNumber((lo + hi) / 2, hi - lo);
  ui.tickHi.textContent = formatNumber(hi, hi - lo);
  showMissing(app);
  view.requestRender();
}

/** The legend's count of elements drawn in the "no value" grey. */
function showMissing({ state, ui }) {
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
