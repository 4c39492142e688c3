// Direction-field mode (§5.3, Figs. 5, 12): strokes drawn on the surface
// constrain the smoothest n-direction field, which is drawn as evenly spaced
// streamlines (the library's fieldStreamlines, spacing in screen pixels, so
// the density follows the zoom) and/or per-vertex glyphs, with singularities
// marked by index. Exports the field as CSV and its lines as OBJ polylines.
import { formatNumber } from "../colormap.js";
import { faceCentroid, fieldGlyphs } from "../overlays.js";

/** Marker colours by index: ±1/n light, larger |index| dark. */
const INDEX_COLORS = { positive: 0xd6453d, strongPositive: 0x8b1e17, negative: 0x3a6fd8, strongNegative: 0x1d3f8f };

export class FieldMode {
  constructor(app) {
    this.app = app;
    this.hint = "Drag on the surface to draw a stroke: its direction constrains the field. Right-drag to orbit.";
    this.orbitWithRight = true;
    this.stroke = null;
    this.tracing = null; // the spacing being traced, while a request is in flight
    const { ui, guarded, view } = app;
    ui.degree.onchange = () => guarded(() => this.solve());
    ui.undo.onclick = () => guarded(async () => (app.state.strokes.pop(), this.updateConstraintCount(), await this.solve()));
    ui.clear.onclick = () => guarded(async () => ((app.state.strokes = []), this.updateConstraintCount(), await this.solve()));
    ui.fieldStyle.onchange = () => guarded(() => this.retrace(true));
    ui.lineSpacing.oninput = () => (ui.lineSpacingValue.textContent = `${ui.lineSpacing.value} px`);
    ui.lineSpacing.onchange = () => guarded(() => this.retrace(true));
    // Zooming changes how many world units a pixel spans: retrace once the camera has settled.
    let settle = null;
    view.controls.addEventListener("change", () => {
      if (ui.mode.value !== "field" || !app.state.field) return;
      clearTimeout(settle);
      settle = setTimeout(() => guarded(() => this.retrace(false)), 250);
    });
  }

  async enter() {
    const { state } = this.app;
    if (!state.values || state.quantity === "geodesic") await this.app.modes.view.computeQuantity();
    await this.solve();
  }

  get drawsLines() {
    return this.app.ui.fieldStyle.value !== "glyphs";
  }

  async solve() {
    const { app } = this;
    const { state, ui } = app;
    const degree = Number(ui.degree.value);
    const constraints = state.strokes.flatMap((s) => s.constraints);
    const result = await app.call("field", { degree, constraints, lambda: 1 });
    state.field = { degree, directions: result.directions, singularFaces: result.singularFaces, singularIndices: result.singularIndices, lines: null };
    const indices = Array.from(result.singularIndices);
    const total = indices.reduce((s, x) => s + x, 0);
    const count = (sign) => indices.filter((i) => Math.sign(i) === sign).length;
    const dot = (color) => Object.assign(document.createElement("span"), { textContent: "● ", style: `color: #${color.toString(16).padStart(6, "0")}` });
    ui.singularityLegend.replaceChildren(
      "Singularities: ", dot(INDEX_COLORS.positive), `index +1/${degree}: ${count(1)}   `,
      dot(INDEX_COLORS.negative), `−1/${degree}: ${count(-1)} (darker: larger |index|); Σ index ${formatNumber(total)}`,
    );
    app.showTiming(`${degree}-direction field, ${constraints.length} constraints, ${indices.length} singularities (Σ index ${formatNumber(total)})`, result.ms);
    await this.retrace(true);
  }

  /** The streamline spacing for the current zoom, in mesh units. */
  spacing() {
    return Number(this.app.ui.lineSpacing.value) * this.app.view.worldPerPixel();
  }

  /** Traces the streamlines again when forced or when the zoom changed the spacing by more than 25%. */
  async retrace(force) {
    const { app } = this;
    const field = app.state.field;
    if (!field) return;
    if (!this.drawsLines) {
      app.overlays.draw();
      return;
    }
    const spacing = this.spacing();
    const last = field.lines?.spacing ?? this.tracing;
    if (!force && last && Math.abs(Math.log(spacing / last)) < Math.log(1.25)) return;
    this.tracing = spacing;
    try {
      const result = await app.call("streamlines", { directions: field.directions.slice(), degree: field.degree, spacing });
      if (app.state.field !== field) return; // a newer field replaced this one
      field.lines = { points: result.points, offsets: result.offsets, spacing };
      app.ui.streamlineInfo.textContent = `${result.offsets.length - 1} streamlines, ${formatNumber(spacing)} apart (${result.ms.toFixed(0)} ms)`;
    } finally {
      this.tracing = null;
    }
    app.overlays.draw();
  }

  updateConstraintCount() {
    const { state, ui } = this.app;
    const n = state.strokes.reduce((s, k) => s + k.constraints.length, 0);
    ui.constraintCount.textContent = `${n} constraint${n === 1 ? "" : "s"} in ${state.strokes.length} stroke${state.strokes.length === 1 ? "" : "s"}`;
  }

  overlay(o) {
    const { state, ui } = this.app;
    const field = state.field;
    if (field) {
      if (this.drawsLines && field.lines) o.polylines(field.lines.points, field.lines.offsets, 0x18202c, 0.9);
      if (ui.fieldStyle.value !== "streamlines") {
        o.segments(fieldGlyphs(state.geometry, field.directions, field.degree, 0.8 * state.meanEdge), 0x1c2330, this.drawsLines ? 0.45 : 0.9);
      }
      // Singularities: spheres sized by the face they sit in, coloured by index.
      const points = [];
      const radii = [];
      const colors = [];
      field.singularFaces.forEach((f, k) => {
        const { point, edge } = faceCentroid(state.geometry, f, 0.15);
        const index = field.singularIndices[k];
        const strong = Math.abs(index) > 1.5 / field.degree;
        points.push(point);
        radii.push(0.18 * edge);
        colors.push(index > 0 ? (strong ? INDEX_COLORS.strongPositive : INDEX_COLORS.positive) : strong ? INDEX_COLORS.strongNegative : INDEX_COLORS.negative);
      });
      if (points.length) o.markers(points, colors, radii).userData.kind = "singularities";
    }
    for (const stroke of state.strokes) o.stroke(stroke.points);
    if (this.stroke) o.stroke(this.stroke.points);
  }

  pointerdown(event, hit) {
    if (!hit) return;
    this.stroke = { points: [hit.point], hits: [hit] };
    this.app.ui.canvas.setPointerCapture(event.pointerId);
  }

  pointermove(event) {
    if (!this.stroke) return;
    const hit = this.app.pick(event);
    if (hit && hit.point.distanceTo(this.stroke.points.at(-1)) > 0.25 * this.app.state.meanEdge) {
      this.stroke.points.push(hit.point);
      this.stroke.hits.push(hit);
      this.app.overlays.draw();
    }
  }

  pointerup() {
    if (!this.stroke) return;
    const { points, hits } = this.stroke;
    this.stroke = null;
    if (points.length < 2) return;
    // One constraint per vertex the stroke passes, along the stroke.
    const byVertex = new Map();
    for (let i = 0; i < hits.length; i++) {
      const d = points[Math.min(points.length - 1, i + 1)].clone().sub(points[Math.max(0, i - 1)]);
      if (d.lengthSq() > 0) byVertex.set(hits[i].vertex, d.normalize().toArray());
    }
    const constraints = [...byVertex].map(([vertex, direction]) => ({ vertex, direction }));
    this.app.state.strokes.push({ points, constraints });
    this.updateConstraintCount();
    this.app.guarded(() => this.solve());
  }

  /** The field as CSV: one row per vertex, its position and unit direction. */
  csv() {
    const { directions } = this.app.state.field;
    const p = this.app.state.geometry.restPositions;
    const rows = ["vertex,x,y,z,dx,dy,dz"];
    for (let v = 0; v < p.length / 3; v++) rows.push([v, ...p.subarray(3 * v, 3 * v + 3), ...directions.subarray(3 * v, 3 * v + 3)].join(","));
    return rows.join("\n") + "\n";
  }

  /** The drawn lines as OBJ: one `l` record per streamline, or one per glyph ray when only glyphs are drawn. */
  linesObj() {
    const { state } = this.app;
    const field = state.field;
    const out = [`# ${field.degree}-direction field of ${state.name}`];
    if (this.drawsLines && field.lines) {
      const { points, offsets } = field.lines;
      out[0] += `: ${offsets.length - 1} streamlines, ${field.lines.spacing} apart`;
      for (let i = 0; i < points.length; i += 3) out.push(`v ${points[i]} ${points[i + 1]} ${points[i + 2]}`);
      for (let k = 0; k + 1 < offsets.length; k++) {
        out.push("l " + Array.from({ length: offsets[k + 1] - offsets[k] }, (_, i) => offsets[k] + i + 1).join(" "));
      }
    } else {
      const segments = fieldGlyphs(state.geometry, field.directions, field.degree, 0.8 * state.meanEdge);
      out[0] += ": one segment per glyph ray";
      for (let i = 0; i < segments.length; i += 3) out.push(`v ${segments[i]} ${segments[i + 1]} ${segments[i + 2]}`);
      for (let k = 1; k <= segments.length / 3; k += 2) out.push(`l ${k} ${k + 1}`);
    }
    return out.join("\n") + "\n";
  }

  /** A file name for `linesObj()`. */
  linesName() {
    return `${this.app.state.field.degree}-direction-field-${this.drawsLines && this.app.state.field.lines ? "streamlines" : "glyphs"}.obj`;
  }
}
