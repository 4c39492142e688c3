// Everything the page can hand back as a file: the picture (PNG), the values
// shown (CSV), the mesh as loaded, repaired or edited (OBJ), the UV-mapped mesh
// (OBJ with vt), the direction field (CSV) and its lines (OBJ polylines).
// File names say what they hold.

export function download(blob, name) {
  const a = Object.assign(document.createElement("a"), { href: URL.createObjectURL(blob), download: name });
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

const text = (s) => new Blob([s], { type: "text/plain" });

export class Exports {
  constructor(app) {
    this.app = app;
    const { ui, guarded, modes, view } = app;
    ui.png.onclick = () => {
      view.renderer.render(view.scene, view.camera);
      ui.canvas.toBlob((blob) => download(blob, `${this.baseName()}-${app.state.quantity}.png`));
    };
    ui.csv.onclick = () => app.state.values && download(new Blob([this.valuesCsv()], { type: "text/csv" }), `${this.baseName()}-${this.valuesName()}.csv`);
    ui.exportObj.onclick = () =>
      guarded(async () => {
        if (ui.mode.value === "edit" && modes.edit.positions) {
          download(text(modes.edit.editedObj()), `${this.baseName()}-edited.obj`);
          return;
        }
        const { text: obj } = await app.call("export-obj");
        download(text(obj), `${this.baseName()}${app.state.repaired ? "-repaired" : ""}.obj`);
      });
    ui.exportUvObj.onclick = () => app.state.param && download(text(modes.param.uvObj()), `${this.baseName()}-${app.state.param.method}-uv.obj`);
    ui.exportField.onclick = () =>
      app.state.field && download(new Blob([modes.field.csv()], { type: "text/csv" }), `${this.baseName()}-${app.state.field.degree}-direction-field.csv`);
    ui.exportFieldLines.onclick = () => app.state.field && download(text(modes.field.linesObj()), `${this.baseName()}-${modes.field.linesName()}`);
  }

  baseName() {
    return (this.app.state.name || "mesh").replace(/\.obj$/i, "").replace(/[^\w.-]+/g, "_");
  }

  /** What the CSV of the shown values holds, for its name. */
  valuesName() {
    const { state } = this.app;
    return state.quantity === "geodesic" ? (state.sources.length === 1 ? `geodesic-from-vertex-${state.sources[0]}` : `geodesic-from-${state.sources.length}-vertices`) : `${state.quantity}-per-${state.at}`;
  }

  valuesCsv() {
    const { state } = this.app;
    const rows = [state.at === "vertex" ? `vertex,x,y,z,${state.quantity}` : `face,${state.quantity}`];
    const p = state.geometry.restPositions;
    state.values.forEach((v, i) => rows.push(state.at === "vertex" ? `${i},${p[3 * i]},${p[3 * i + 1]},${p[3 * i + 2]},${v}` : `${i},${v}`));
    return rows.join("\n") + "\n";
  }

  /** Shows the export buttons that have something to export in this mode. */
  update() {
    const { ui, state } = this.app;
    const mode = ui.mode.value;
    ui.exportUvObj.hidden = !(mode === "param" && state.param);
    ui.exportField.hidden = ui.exportFieldLines.hidden = !(mode === "field" && state.field);
  }
}
