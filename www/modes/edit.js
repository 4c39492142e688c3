// Edit mode: Poisson shape editing (Eq. 21, Fig. 9). A click picks a handle
// (the vertices within a geodesic radius of the clicked one); vertices beyond
// the anchor distance stay fixed; dragging the handle moves it in the view
// plane (Shift-drag turns it about the view axis). Each face's target J_f is
// the handle's rotation scaled by a smooth falloff of the geodesic distance,
// and the worker's poissonEditing (editor and its factor kept) re-solves the
// shape for every drag step.
import * as THREE from "three";

/** R^w for a rotation R (3×3, column vectors), by scaling its axis-angle. */
function rotationPower(q, w) {
  return new THREE.Quaternion().slerpQuaternions(new THREE.Quaternion(), q, w);
}

export class EditMode {
  constructor(app) {
    this.app = app;
    this.hint = "Click the surface to pick a handle, then drag it (Shift-drag turns it); the far side stays anchored. Right-drag to orbit.";
    this.orbitWithRight = true;
    this.solving = false;
    this.reset();
    const { ui, guarded } = app;
    ui.handleRadius.oninput = () => (ui.handleRadiusValue.textContent = ui.handleRadius.value);
    ui.anchorDistance.oninput = () => (ui.anchorDistanceValue.textContent = `${ui.anchorDistance.value}×`);
    ui.editUndo.onclick = () => guarded(() => this.undo());
    ui.editReset.onclick = () => {
      this.reset();
      ui.editInfo.textContent = "Click the surface to pick a handle.";
      app.view.updateShape(app.state.geometry.position);
      app.overlays.draw();
    };
  }

  async enter() {
    this.app.overlays.draw();
  }

  pointerdown(event, hit) {
    if (!hit) return;
    this.app.ui.canvas.setPointerCapture(event.pointerId);
    if (this.handle && this.handle.inHandle.includes(hit.vertex)) this.startDrag(event);
    else this.app.guarded(() => this.choose(hit.vertex));
  }

  pointermove(event) {
    this.moveDrag(event);
  }

  pointerup() {
    this.endDrag();
  }

  /** The handle (orange) and the anchors (grey), at most about 1,500 markers each. */
  overlay(o) {
    if (!this.handle) return;
    const p = this.currentPositions();
    const sample = (list) => list.filter((_, i) => i % Math.max(1, Math.ceil(list.length / 1500)) === 0);
    const at = (v) => new THREE.Vector3().fromArray(p, 3 * v);
    const handle = sample(this.handle.inHandle).map(at);
    const anchors = sample(this.handle.anchored).map(at);
    const edge = this.app.state.meanEdge;
    if (handle.length) o.markers(handle, handle.map(() => 0xf08c00), 0.25 * edge);
    if (anchors.length) o.markers(anchors, anchors.map(() => 0x5d6778), 0.18 * edge);
  }

  /** The mesh's polygons at the edited positions, as OBJ. */
  editedObj() {
    const { state } = this.app;
    const positions = this.positions;
    const { faceOffsets, faceVertices } = state.geometry;
    const lines = [`# ${state.name}, edited by Poisson editing (Eq. 21)`];
    for (let v = 0; v < positions.length / 3; v++) lines.push(`v ${positions[3 * v]} ${positions[3 * v + 1]} ${positions[3 * v + 2]}`);
    for (let f = 0; f + 1 < faceOffsets.length; f++) lines.push("f " + Array.from(faceVertices.subarray(faceOffsets[f], faceOffsets[f + 1]), (v) => v + 1).join(" "));
    return lines.join("\n") + "\n";
  }

  /** Forgets the handle and the deformation (a new mesh, or Reset). */
  reset() {
    // Results of solves still in flight belong to an older generation and are dropped.
    this.generation = (this.generation ?? 0) + 1;
    this.pending = false;
    this.handle = null; // { vertex, distance, weights, inHandle, anchored }
    this.rotation = new THREE.Quaternion();
    this.translation = new THREE.Vector3();
    this.history = [];
    this.positions = null; // the deformed positions (Float64Array 3V), null = rest
    this.drag = null;
  }

  /** The shape on screen: deformed or rest. */
  currentPositions() {
    return this.positions ?? this.app.state.geometry.restPositions.slice();
  }

  /** Picks the handle around `vertex`: geodesic distances from it set the handle, the falloff and the anchors. */
  async choose(vertex) {
    const { ui, call } = this.app;
    const radius = Number(ui.handleRadius.value) * this.app.state.radius;
    const anchor = radius * Number(ui.anchorDistance.value);
    const { values: distance } = await call("geodesic", { sources: [vertex], spacing: 0 });
    const n = distance.length;
    const weights = new Float64Array(n);
    const inHandle = [];
    const anchored = [];
    for (let v = 0; v < n; v++) {
      const d = distance[v];
      if (!Number.isFinite(d)) continue; // another component or no face: stays put, free
      if (d <= radius) inHandle.push(v);
      if (d >= anchor) anchored.push(v);
      const t = Math.min(1, Math.max(0, (anchor - d) / (anchor - radius)));
      weights[v] = t * t * (3 - 2 * t); // smoothstep falloff
    }
    if (anchored.length === 0) throw new Error("nothing is anchored: lower the anchor distance or pick a point farther from the rest of the mesh");
    // A new handle starts from the current shape as its rest: earlier edits are kept.
    this.history.push({ handle: this.handle, rotation: this.rotation.clone(), translation: this.translation.clone(), positions: this.positions });
    this.base = this.currentPositions();
    this.generation++;
    this.restVersion = (this.restVersion ?? 0) + 1;
    this.handle = { vertex, weights, inHandle, anchored };
    this.rotation = new THREE.Quaternion();
    this.translation = new THREE.Vector3();
    this.app.overlays.draw();
    this.app.ui.editInfo.textContent = `Handle: ${inHandle.length} vertices around vertex ${vertex}; ${anchored.length} anchored. Drag it (Shift-drag turns it).`;
  }

  /** The handle's centroid in the current (base) shape. */
  centre() {
    const c = new THREE.Vector3();
    for (const v of this.handle.inHandle) c.x += this.base[3 * v], c.y += this.base[3 * v + 1], c.z += this.base[3 * v + 2];
    return c.multiplyScalar(1 / this.handle.inHandle.length);
  }

  startDrag(event) {
    if (!this.handle) return false;
    this.drag = { x: event.clientX, y: event.clientY, rotation: this.rotation.clone(), translation: this.translation.clone(), turn: event.shiftKey };
    return true;
  }

  moveDrag(event) {
    if (!this.drag) return;
    const { camera } = this.app.view;
    const canvas = this.app.ui.canvas;
    const rect = canvas.getBoundingClientRect();
    const [dx, dy] = [event.clientX - this.drag.x, event.clientY - this.drag.y];
    const viewAxis = new THREE.Vector3();
    camera.getWorldDirection(viewAxis);
    if (this.drag.turn) {
      const angle = (dx / rect.width) * 2 * Math.PI;
      this.rotation = new THREE.Quaternion().setFromAxisAngle(viewAxis, -angle).multiply(this.drag.rotation);
    } else {
      // Screen pixels to world units at the handle's depth.
      const depth = this.centre().sub(camera.position).dot(viewAxis);
      const perPixel = (2 * depth * Math.tan(THREE.MathUtils.degToRad(camera.fov / 2))) / rect.height;
      const right = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 0);
      const up = new THREE.Vector3().setFromMatrixColumn(camera.matrixWorld, 1);
      this.translation = this.drag.translation.clone().addScaledVector(right, dx * perPixel).addScaledVector(up, -dy * perPixel);
    }
    this.requestSolve();
  }

  endDrag() {
    if (!this.drag) return false;
    this.drag = null;
    return true;
  }

  /** One solve at a time; the latest drag state wins. */
  requestSolve() {
    this.pending = true;
    if (!this.solving) this.app.guarded(() => this.solveLoop());
  }

  async solveLoop() {
    this.solving = true;
    try {
      while (this.pending) {
        this.pending = false;
        await this.solve();
      }
    } finally {
      this.solving = false;
    }
  }

  /** The targets J_f and the fixed vertices for the current handle transform, then Eq. 21. */
  async solve() {
    const { state, call } = this.app;
    const generation = this.generation;
    if (!this.handle) return;
    const { faceOffsets, faceVertices } = state.geometry;
    const faces = faceOffsets.length - 1;
    const jacobians = new Float64Array(9 * faces);
    const m = new THREE.Matrix4();
    for (let f = 0; f < faces; f++) {
      let w = 0;
      for (let k = faceOffsets[f]; k < faceOffsets[f + 1]; k++) w += this.handle.weights[faceVertices[k]];
      w /= faceOffsets[f + 1] - faceOffsets[f];
      m.makeRotationFromQuaternion(rotationPower(this.rotation, w));
      // Row-vector convention of the library (x ↦ xᵗ J_f): J_f = R_fᵗ, row-major.
      const e = m.elements; // column-major 4×4: e[col * 4 + row]
      jacobians.set([e[0], e[1], e[2], e[4], e[5], e[6], e[8], e[9], e[10]], 9 * f);
    }
    const centre = this.centre();
    const fixed = [...this.handle.inHandle, ...this.handle.anchored];
    const positions = new Float64Array(3 * fixed.length);
    const p = new THREE.Vector3();
    this.handle.inHandle.forEach((v, i) => {
      p.fromArray(this.base, 3 * v).sub(centre).applyQuaternion(this.rotation).add(centre).add(this.translation);
      positions.set([p.x, p.y, p.z], 3 * i);
    });
    this.handle.anchored.forEach((v, i) => positions.set(this.base.subarray(3 * v, 3 * v + 3), 3 * (this.handle.inHandle.length + i)));
    const result = await call("edit", { jacobians, fixedVertices: Uint32Array.from(fixed), fixedPositions: positions, rest: this.base, restVersion: this.restVersion }, [jacobians.buffer]);
    if (generation !== this.generation) return;
    this.positions = result.positions;
    this.app.view.updateShape(this.positions);
    this.app.showTiming(`Poisson editing re-solve (${fixed.length} fixed vertices)`, result.ms);
  }

  /** Back to the shape before the last handle (or before the last drag of it). */
  async undo() {
    const last = this.history.pop();
    if (!last) return;
    this.generation++;
    Object.assign(this, { handle: last.handle, rotation: last.rotation, translation: last.translation, positions: last.positions });
    this.base = last.positions ?? this.app.state.geometry.restPositions.slice();
    this.restVersion = (this.restVersion ?? 0) + 1;
    this.app.view.updateShape(this.currentPositions());
    this.app.overlays.draw();
  }
}
