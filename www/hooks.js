// Test hooks for the end-to-end tests (tests/demo/run.mjs); they change nothing on the page.
import * as THREE from "three";
import { faceCentroid } from "./overlays.js";

export function installTestHooks(app) {
  const { state, view, compute, modes, ui } = app;
  window.__polyddgDemo = {
    get renders() {
      return state.renders;
    },
    get ready() {
      return !compute.busy && view.surface !== null && !modes.edit.solving && modes.field.tracing === null;
    },
    /** Largest distance of a drawn vertex from its rest position (0 unless edit mode shows a deformation). */
    displacement() {
      const a = view.surface.geometry.attributes.position.array;
      const g = state.geometry;
      const vertexOf = view.surface.userData.flat ? (i) => g.flatVertexOf[i] : (i) => i;
      let largest = 0;
      for (let i = 0; i < a.length / 3; i++) {
        const v = vertexOf(i);
        largest = Math.max(largest, Math.hypot(a[3 * i] - g.position[3 * v], a[3 * i + 1] - g.position[3 * v + 1], a[3 * i + 2] - g.position[3 * v + 2]));
      }
      return largest;
    },
    /** The streamlines drawn in field mode: line count, point count and their spacing (mesh units), or null. */
    streamlines() {
      const lines = state.field?.lines;
      return lines ? { lines: lines.offsets.length - 1, points: lines.points.length / 3, spacing: lines.spacing } : null;
    },
    /** The singularity markers drawn: their radii, the mean edge of each one's face, and the mesh's mean edge. */
    singularityMarkers() {
      const radii = [];
      app.overlays.group.traverse((o) => {
        if (o.userData.kind !== "singularities") return;
        const m = new THREE.Matrix4();
        const s = new THREE.Vector3();
        for (let i = 0; i < o.count; i++) {
          o.getMatrixAt(i, m);
          m.decompose(new THREE.Vector3(), new THREE.Quaternion(), s);
          radii.push(s.x);
        }
      });
      const faceEdges = Array.from(state.field?.singularFaces ?? [], (f) => faceCentroid(state.geometry, f).edge);
      return { radii, faceEdges, meanEdge: state.meanEdge, singularities: faceEdges.length };
    },
    /** The geodesic sources and the shown per-vertex values. */
    geodesic() {
      return { sources: [...state.sources], values: state.values ? Array.from(state.values) : null };
    },
    /** Makes the worker fail outside any request, as a trap would. */
    crashWorker() {
      compute.worker.postMessage({ type: "test-crash" });
    },
    /** A hash and the share of non-background pixels of the current picture. */
    picture() {
      return view.picture();
    },
    /** Screen position (client pixels) of a vertex, for scripted clicks and strokes. */
    screenOf(vertex) {
      const p = new THREE.Vector3().fromArray(state.geometry.position, 3 * vertex).project(view.camera);
      const rect = ui.canvas.getBoundingClientRect();
      return { x: rect.left + ((p.x + 1) / 2) * rect.width, y: rect.top + ((1 - p.y) / 2) * rect.height };
    },
    /** Main-thread responsiveness: the longest gap between animation frames since the last call, in ms. */
    longestFrameGap() {
      const gap = app.frameGaps.longest;
      app.frameGaps.longest = 0;
      return gap;
    },
  };
}
