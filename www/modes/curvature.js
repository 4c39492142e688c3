// Curvature mode: the surface coloured by a quantity (curvatures, areas) per
// vertex or per face, optionally with the principal directions.
import { QUANTITIES } from "../legend.js";
import { fieldGlyphs } from "../overlays.js";

export class CurvatureMode {
  constructor(app) {
    this.app = app;
    this.hint = "Drag to orbit, scroll to zoom, right-drag to pan.";
    const { ui, guarded } = app;
    ui.quantity.onchange = () => guarded(() => this.computeQuantity());
    ui.lambda.oninput = () => (ui.lambdaValue.textContent = ui.lambda.value);
    ui.lambda.onchange = () => guarded(() => this.computeQuantity());
    ui.directions.onchange = () => guarded(async () => (ui.directions.checked && (await this.ensureDirections()), app.overlays.draw()));
  }

  async enter() {
    await this.computeQuantity();
  }

  /** Asks the worker for the selected quantity and shows it. */
  async computeQuantity() {
    const { app } = this;
    const { state, ui, view } = app;
    const quantity = ui.quantity.value;
    const result = await app.call("quantity", { quantity, lambda: Number(ui.lambda.value) });
    state.quantity = quantity;
    state.values = result.values;
    state.d1 = result.d1 ?? state.d1;
    state.d2 = result.d2 ?? state.d2;
    const rebuild = state.at !== result.at || !view.surface || view.showsChecker;
    state.at = result.at;
    if (rebuild) view.buildSurface();
    else app.paint();
    app.overlays.draw();
    app.showTiming(QUANTITIES[quantity].label, result.ms);
  }

  async ensureDirections() {
    const { state } = this.app;
    if (state.d1) return;
    const result = await this.app.call("quantity", { quantity: "k1", lambda: 1 });
    state.d1 = result.d1;
    state.d2 = result.d2;
  }

  overlay(o) {
    const { state, ui } = this.app;
    if (!ui.directions.checked || !state.d1) return;
    const length = 0.8 * state.meanEdge;
    o.segments(fieldGlyphs(state.geometry, state.d1, 2, length), 0x1c2330, 0.85);
    o.segments(fieldGlyphs(state.geometry, state.d2, 2, 0.6 * length), 0x7a8496, 0.7);
  }
}
