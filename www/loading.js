// Loading meshes (samples, files, URLs), the statistics panel, and the banner
// that explains a messy mesh's defects and offers `Mesh.cleaned()` (Repair)
// and the way back (Revert).
import { formatNumber } from "./colormap.js";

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

/** Reads a File as text, reporting the share read (large files take a moment). */
function readText(file, onProgress) {
  return new Promise((resolve, reject) => {
    const reader = new FileReader();
    reader.onprogress = (e) => e.lengthComputable && onProgress(e.loaded / e.total);
    reader.onload = () => resolve(reader.result);
    reader.onerror = () => reject(reader.error ?? new Error(`could not read ${file.name}`));
    reader.readAsText(file);
  });
}

export class Loader {
  constructor(app) {
    this.app = app;
    const { ui, guarded } = app;
    ui.repair.onclick = () => guarded(() => this.repair());
    ui.revert.onclick = () => guarded(() => this.revert());
    ui.dismiss.onclick = () => (ui.notice.hidden = true);
  }

  async loadText(text, name) {
    const { app } = this;
    app.clearError();
    const result = await app.call("load", { text, name });
    app.state.original = { text, name };
    app.state.repaired = null;
    await this.show(result, name);
  }

  async loadUrl(url, name) {
    this.app.progress(`downloading ${name}`);
    const response = await fetch(url);
    if (!response.ok) throw new Error(`could not fetch ${url}: HTTP ${response.status}`);
    await this.loadText(await response.text(), name);
  }

  /** A file the user chose or dropped; on failure the current mesh stays and the error says so. */
  async loadFile(file) {
    if (!file) return;
    const { app } = this;
    try {
      const size = file.size > 1e6 ? ` (${(file.size / 1e6).toFixed(1)} MB)` : "";
      app.progress(`reading ${file.name}${size}`);
      const text = await readText(file, (share) => app.progress(`reading ${file.name}${size}: ${Math.round(100 * share)}%`));
      await this.loadText(text, file.name);
      app.ui.sample.value = "";
    } catch (e) {
      app.showError(`${file.name}: ${e.message}\nThe current mesh (${app.state.name || "none"}) is kept.`);
    }
  }

  async repair() {
    const { app } = this;
    app.clearError();
    const result = await app.call("repair");
    app.state.repaired = result.repaired;
    await this.show(result, app.state.name);
    app.showTiming(`repaired ${app.state.name}`, result.ms);
  }

  async revert() {
    const { app } = this;
    const { text, name } = app.state.original;
    app.clearError();
    const result = await app.call("load", { text, name });
    app.state.repaired = null;
    await this.show(result, name);
  }

  /** Shows a mesh the worker has made current (loaded or repaired): resets every view of the previous one. */
  async show(result, name) {
    const { app } = this;
    const { state, view } = app;
    Object.assign(state, {
      geometry: result.geometry, stats: result.stats, name, strokes: [], field: null, sources: [], lines: null,
      contours: null, d1: null, d2: null, values: null, geodesicMax: undefined, param: null,
    });
    app.modes.edit.reset();
    view.removeSurface();
    app.modes.field.updateConstraintCount();
    this.showStats(result.stats, name);
    this.showNotice(result.stats);
    view.frame();
    view.buildWire();
    app.showTiming(`loaded ${name}`, result.ms);
    await app.refreshMode();
    if (!view.surface) await app.modes.view.computeQuantity();
  }

  showStats(s, name) {
    const { ui } = this.app;
    ui.stats.textContent = `${name}: ${s.vertexCount} vertices, ${s.faceCount} faces, ${s.edgeCount} edges, ` +
      `${s.boundaryLoops} boundary loop${s.boundaryLoops === 1 ? "" : "s"}, χ = ${s.eulerCharacteristic}; ` +
      `non-planarity up to ${formatNumber(s.maxNonPlanarity)} × mean edge (${s.nonPlanarFaces} faces)`;
    ui.degrees.replaceChildren(...s.faceDegrees.map(([d, c]) => Object.assign(document.createElement("span"), { textContent: `${d}-gons ${c}` })));
    const problems = s.problems.length ? s.problems : ["No problems: a manifold, consistently oriented polygon mesh."];
    ui.diagnostics.replaceChildren(...problems.map((p) => Object.assign(document.createElement("li"), { textContent: p })));
  }

  /**
   * The banner under the view's top edge: what the mesh's defects mean for the
   * values shown, and the one-button repair when it would change something, or
   * the way back once it did.
   */
  showNotice(s) {
    const { state, ui } = this.app;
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
}
