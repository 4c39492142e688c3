// Parameterization mode (§7.2, Figs. 10, 13): one chart per disk-like or
// closed genus-0 component, a checkerboard on the surface, the flattened mesh
// in the inset, both coloured by distortion; exports the mesh with `vt`.
export class ParamMode {
  constructor(app) {
    this.app = app;
    this.hint = "The checkerboard follows the parameterization; the inset shows the flattened mesh, coloured by distortion.";
    const { ui, guarded } = app;
    ui.paramMethod.onchange = () => guarded(() => this.enter());
    ui.paramColor.onchange = () => guarded(() => this.enter());
    ui.checker.oninput = () => {
      ui.checkerValue.textContent = ui.checker.value;
      if (ui.mode.value === "param" && app.state.param) app.view.buildSurface();
    };
  }

  async enter() {
    const { app } = this;
    const { state, ui } = app;
    const method = ui.paramMethod.value;
    if (!state.param || state.param.method !== method) {
      const result = await app.call("parameterize", { method });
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
      const skipped = result.skipped.length
        ? `; ${result.skipped.length} component${result.skipped.length === 1 ? "" : "s"} skipped (grey): ${result.skipped.join("; ")}`
        : "";
      ui.paramInfo.textContent = `${label}: ${result.detail}. Area-weighted mean σ₁/σ₂ = ${result.meanConformal.toFixed(4)}` +
        (result.removed ? `; opened by a hole of ${result.removed} faces (grey)` : "") + skipped + ".";
      ui.uvCaption.textContent = `parameter domain — ${label}`;
      app.showTiming(`${label} (${result.detail})`, result.ms);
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
    app.view.buildSurface();
    app.overlays.draw();
  }

  /** The flattened mesh, each polygon filled with the current colour. */
  drawInset(map, lo, hi) {
    const { state, ui } = this.app;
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

  /** The mesh as OBJ with the parameterization as texture coordinates; faces with a corner outside the map (a hole, a skipped component) keep no vt. */
  uvObj() {
    const { state } = this.app;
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
}
