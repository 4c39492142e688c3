// Suggestive contours and silhouettes (§7.2, Fig. 11), recomputed whenever
// the camera moves: one request in flight, then the latest camera.
export class ContoursMode {
  constructor(app) {
    this.app = app;
    this.hint = "Orbit the camera: suggestive contours and silhouettes are recomputed for every view.";
    this.inFlight = false;
    this.stale = false;
    const { ui, guarded, view } = app;
    ui.threshold.oninput = () => (ui.thresholdValue.textContent = ui.threshold.value);
    ui.threshold.onchange = () => guarded(() => this.compute());
    view.controls.addEventListener("change", () => ui.mode.value === "contours" && guarded(() => this.compute()));
  }

  async enter() {
    const { state } = this.app;
    if (!state.values || state.quantity === "geodesic") await this.app.modes.view.computeQuantity();
    this.app.paint();
    await this.compute();
  }

  async compute() {
    const { app } = this;
    const { state, ui } = app;
    if (ui.mode.value !== "contours" || !state.geometry) return;
    if (this.inFlight) {
      this.stale = true;
      return;
    }
    this.inFlight = true;
    try {
      // The derivative scale grows like curvature over length: scale by the mesh size.
      const threshold = Number(ui.threshold.value) / (state.radius * state.radius);
      const result = await app.call("contours", { camera: app.view.camera.position.toArray(), threshold });
      state.contours = result;
      app.overlays.draw();
      app.showTiming(`contours: ${result.suggestive.length / 6} suggestive, ${result.silhouette.length / 6} silhouette segments`, result.ms);
    } finally {
      this.inFlight = false;
      if (this.stale) {
        this.stale = false;
        this.compute();
      }
    }
  }

  overlay(o) {
    const { contours } = this.app.state;
    if (!contours) return;
    o.segments(contours.silhouette, 0x000000, 1);
    o.segments(contours.suggestive, 0x2a3550, 0.9);
  }
}
