// Geodesic distance (heat method, §7.2) from a clicked vertex, coloured, with
// isolines traced per polygon by the library.
import * as THREE from "three";

export class GeodesicMode {
  constructor(app) {
    this.app = app;
    this.hint = "Click a point on the surface: colour and isolines show the distance from it.";
    const { ui, guarded } = app;
    ui.isolines.oninput = () => (ui.isolinesValue.textContent = ui.isolines.value);
    ui.isolines.onchange = () => guarded(() => this.compute());
  }

  async enter() {
    if (this.app.state.source !== null) await this.compute();
    else this.app.overlays.draw();
  }

  pointerdown(event, hit) {
    if (!hit) return;
    this.app.state.source = hit.vertex;
    this.app.ui.sourceInfo.textContent = `Source: vertex ${hit.vertex}.`;
    this.app.guarded(() => this.compute());
  }

  async compute() {
    const { app } = this;
    const { state, ui } = app;
    if (state.source === null) return;
    const count = Number(ui.isolines.value);
    // Isoline spacing from the farthest distance seen so far (or the mesh size).
    const spacing = count > 0 ? (state.geodesicMax ?? 2 * state.radius) / count : 0;
    const result = await app.call("geodesic", { source: state.source, lambda: 1, spacing });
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
    if (state.source !== null) o.markers([new THREE.Vector3().fromArray(state.geometry.position, 3 * state.source)], [0xf08c00], 0.6 * state.meanEdge);
  }
}
