// Geodesic distance (heat method, §7.2) from clicked vertices, coloured, with
// isolines traced per polygon by the library. A click picks one source;
// shift-click adds a source or removes one already picked.
import * as THREE from "three";

export class GeodesicMode {
  constructor(app) {
    this.app = app;
    this.hint = "Click a point on the surface: colour and isolines show the distance from it. Shift-click adds or removes a source.";
    const { ui, guarded } = app;
    ui.isolines.oninput = () => (ui.isolinesValue.textContent = ui.isolines.value);
    ui.isolines.onchange = () => guarded(() => this.compute());
    ui.fromBoundary.onclick = () => guarded(() => this.fromBoundary());
    // The page's own prompt, shown again whenever no source is picked.
    this.prompt = ui.sourceInfo.textContent;
  }

  /** Every boundary vertex a source: the distance to the boundary. */
  async fromBoundary() {
    const { state, ui } = this.app;
    const { vertices } = await this.app.call("boundary-vertices", {});
    if (!vertices.length) {
      ui.sourceInfo.textContent = "This mesh has no boundary.";
      return;
    }
    state.sources = Array.from(vertices);
    ui.sourceInfo.textContent = `${vertices.length} boundary vertices are the sources.`;
    await this.compute();
  }

  async enter() {
    const { state, ui } = this.app;
    ui.fromBoundary.disabled = !state.stats?.boundaryLoops;
    if (!state.sources.length) ui.sourceInfo.textContent = this.prompt;
    if (state.sources.length) await this.compute();
    else this.app.overlays.draw();
  }

  pointerdown(event, hit) {
    if (!hit) return;
    const { state, ui } = this.app;
    const picked = state.sources.indexOf(hit.vertex);
    if (!event.shiftKey) state.sources = [hit.vertex];
    else if (picked < 0) state.sources = [...state.sources, hit.vertex];
    else if (state.sources.length > 1) state.sources = state.sources.filter((v) => v !== hit.vertex);
    const n = state.sources.length;
    ui.sourceInfo.textContent = n === 1 ? `Source: vertex ${state.sources[0]}.` : `${n} sources (shift-click adds or removes one).`;
    this.app.guarded(() => this.compute());
  }

  async compute() {
    const { app } = this;
    const { state, ui } = app;
    if (!state.sources.length) return;
    const count = Number(ui.isolines.value);
    // Isoline spacing from the farthest distance seen so far (or the mesh size).
    const spacing = count > 0 ? (state.geodesicMax ?? 2 * state.radius) / count : 0;
    const result = await app.call("geodesic", { sources: state.sources, spacing });
    state.geodesicMax = result.values.reduce((m, x) => (Number.isFinite(x) && x > m ? x : m), 0);
    if (count > 0 && Math.abs(state.geodesicMax / count - spacing) > 0.05 * spacing) {
      return this.compute(); // first click: redo with the right spacing
    }
    state.quantity = "geodesic";
    state.values = result.values;
    state.lines = result.lines;
    if (state.at !== "vertex") {
      state.at = "vertex";
      app.view.buildSurface();
    } else app.paint();
    app.overlays.draw();
    app.showTiming("geodesic distance (heat method) + isolines", result.ms);
  }

  overlay(o) {
    const { state } = this.app;
    if (state.lines?.length) o.segments(state.lines, 0x1c2330, 0.8);
    const { position } = state.geometry;
    const points = state.sources.map((v) => new THREE.Vector3().fromArray(position, 3 * v));
    // Many sources (a whole boundary) get smaller markers.
    const radius = (points.length > 16 ? 0.3 : 0.6) * state.meanEdge;
    if (points.length) o.markers(points, points.map(() => 0xf08c00), radius);
  }
}
