// The 3D view: renderer, camera and orbit controls, the surface and wireframe
// built from the worker's display arrays, picking, and on-demand rendering.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const BACKGROUND = 0xeef0f4;

/** A checkerboard texture for the parameterization view (vertex colours × texture). */
function checkerTexture() {
  const c = document.createElement("canvas");
  c.width = c.height = 128;
  const g = c.getContext("2d");
  g.fillStyle = "#ffffff";
  g.fillRect(0, 0, 128, 128);
  g.fillStyle = "#5b6270";
  g.fillRect(0, 0, 64, 64);
  g.fillRect(64, 64, 64, 64);
  const t = new THREE.CanvasTexture(c);
  t.wrapS = t.wrapT = THREE.RepeatWrapping;
  t.colorSpace = THREE.SRGBColorSpace;
  t.anisotropy = 4;
  return t;
}

export class View {
  /** @param app the page context: `ui`, `state`, `edit` and `paint()` are used */
  constructor(app) {
    this.app = app;
    const { ui } = app;
    this.renderer = new THREE.WebGLRenderer({ canvas: ui.canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, window.devicePixelRatio));
    this.renderer.setClearColor(BACKGROUND);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
    this.controls = new OrbitControls(this.camera, ui.canvas);
    this.controls.enableDamping = true;
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 1.6));
    const keyLight = new THREE.DirectionalLight(0xffffff, 1.4);
    this.camera.add(keyLight);
    keyLight.position.set(1, 1.5, 2);
    this.scene.add(this.camera);
    this.material = new THREE.MeshStandardMaterial({
      vertexColors: true, roughness: 0.75, metalness: 0.0, side: THREE.DoubleSide,
      polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1,
    });
    this.checkerMaterial = this.material.clone();
    this.checkerMaterial.map = checkerTexture();
    this.wireMaterial = new THREE.LineBasicMaterial({ color: 0x1c2330, transparent: true, opacity: 0.28 });
    this.group = new THREE.Group();
    this.scene.add(this.group);
    this.surface = null;
    this.wire = null;
    this.scheduled = false;
    this.raycaster = new THREE.Raycaster();
    this.controls.addEventListener("change", () => this.requestRender());
    new ResizeObserver(() => this.resize()).observe(ui.stage);
  }

  resize() {
    const { clientWidth: w, clientHeight: h } = this.app.ui.stage;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / Math.max(1, h);
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  // Render on demand (orbiting, damping, new colours or overlays), not every
  // frame: an idle page then costs nothing, and the worker keeps the CPU.
  requestRender() {
    if (this.scheduled) return;
    this.scheduled = true;
    requestAnimationFrame(() => {
      this.scheduled = false;
      const moving = this.controls.update();
      this.renderer.render(this.scene, this.camera);
      this.app.state.renders++;
      if (moving) this.requestRender();
    });
  }

  /** Points the camera at the mesh; sets `state.center`, `radius` and `meanEdge`. */
  frame() {
    const { state } = this.app;
    const p = state.geometry.position;
    const box = new THREE.Box3();
    const v = new THREE.Vector3();
    for (let i = 0; i < p.length; i += 3) box.expandByPoint(v.set(p[i], p[i + 1], p[i + 2]));
    box.getCenter(state.center);
    state.radius = Math.max(1e-9, box.getSize(v).length() / 2);
    const e = state.geometry.edgePositions;
    let total = 0;
    for (let i = 0; i < e.length; i += 6) total += Math.hypot(e[i + 3] - e[i], e[i + 4] - e[i + 1], e[i + 5] - e[i + 2]);
    state.meanEdge = total / Math.max(1, e.length / 6);
    this.controls.target.copy(state.center);
    this.camera.near = state.radius / 100;
    this.camera.far = state.radius * 100;
    this.camera.position.copy(state.center).add(new THREE.Vector3(-0.55, 0.3, -1).normalize().multiplyScalar(state.radius * 3.1));
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.requestRender();
  }

  /** World units per screen pixel at the orbit target: what the zoom-following densities scale with. */
  worldPerPixel() {
    const distance = this.camera.position.distanceTo(this.controls.target);
    const height = this.app.ui.canvas.clientHeight || 1;
    return (2 * distance * Math.tan((this.camera.fov * Math.PI) / 360)) / height;
  }

  /** (Re)builds the surface: indexed and smooth, or one vertex per polygon corner when flat or coloured per face. */
  buildSurface() {
    const { state, ui, edit } = this.app;
    const g = state.geometry;
    const flat = ui.flat.checked || state.at === "face";
    const geometry = new THREE.BufferGeometry();
    if (flat) {
      // Copies: edit mode moves the drawn vertices, and the rest shape must survive it.
      geometry.setAttribute("position", new THREE.BufferAttribute(g.flatPosition.slice(), 3));
      geometry.setAttribute("normal", new THREE.BufferAttribute(ui.flat.checked ? g.flatNormal : this.smoothNormalsForFlat(), 3));
    } else {
      geometry.setAttribute("position", new THREE.BufferAttribute(g.position.slice(), 3));
      geometry.setAttribute("normal", new THREE.BufferAttribute(g.normal, 3));
      geometry.setIndex(new THREE.BufferAttribute(g.index, 1));
    }
    geometry.setAttribute("color", new THREE.BufferAttribute(new Float32Array(geometry.attributes.position.count * 3).fill(0.8), 3));
    const param = ui.mode.value === "param" && state.param;
    if (param) geometry.setAttribute("uv", new THREE.BufferAttribute(this.checkerCoordinates(flat ? g.flatVertexOf : null), 2));
    this.removeSurface();
    this.surface = new THREE.Mesh(geometry, param ? this.checkerMaterial : this.material);
    this.surface.userData.flat = flat;
    this.group.add(this.surface);
    if (ui.mode.value === "edit" && edit.positions) this.updateShape(edit.positions);
    this.app.paint();
    this.requestRender();
  }

  removeSurface() {
    if (!this.surface) return;
    this.group.remove(this.surface);
    this.surface.geometry.dispose();
    this.surface = null;
  }

  /** True while the surface wears the parameterization's checkerboard. */
  get showsChecker() {
    return this.surface?.material === this.checkerMaterial;
  }

  /** Texture coordinates from the parameterization, one checker square per 1/n of its extent. */
  checkerCoordinates(vertexOf) {
    const { uv, box } = this.app.state.param;
    const n = Number(this.app.ui.checker.value) / 2;
    const count = vertexOf ? vertexOf.length : uv.length / 2;
    const out = new Float32Array(2 * count);
    const size = Math.max(box[2] - box[0], box[3] - box[1]) || 1;
    for (let i = 0; i < count; i++) {
      const v = vertexOf ? vertexOf[i] : i;
      const [u, w] = [uv[2 * v], uv[2 * v + 1]];
      out[2 * i] = Number.isFinite(u) ? ((u - box[0]) / size) * n : 0;
      out[2 * i + 1] = Number.isFinite(w) ? ((w - box[1]) / size) * n : 0;
    }
    return out;
  }

  smoothNormalsForFlat() {
    const g = this.app.state.geometry;
    const out = new Float32Array(g.flatPosition.length);
    for (let i = 0; i < g.flatVertexOf.length; i++) out.set(g.normal.subarray(3 * g.flatVertexOf[i], 3 * g.flatVertexOf[i] + 3), 3 * i);
    return out;
  }

  buildWire() {
    if (this.wire) {
      this.group.remove(this.wire);
      this.wire.geometry.dispose();
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(this.app.state.geometry.edgePositions.slice(), 3));
    this.wire = new THREE.LineSegments(geometry, this.wireMaterial);
    this.wire.visible = this.app.ui.wire.checked;
    this.group.add(this.wire);
    this.requestRender();
  }

  /** Moves the drawn surface and wireframe to `positions` (3V): the rest shape or an edit. */
  updateShape(positions) {
    const surface = this.surface;
    if (!surface) return;
    const g = this.app.state.geometry;
    const attribute = surface.geometry.attributes.position;
    if (surface.userData.flat) {
      for (let i = 0; i < g.flatVertexOf.length; i++) attribute.setXYZ(i, positions[3 * g.flatVertexOf[i]], positions[3 * g.flatVertexOf[i] + 1], positions[3 * g.flatVertexOf[i] + 2]);
    } else {
      for (let v = 0; v < positions.length / 3; v++) attribute.setXYZ(v, positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]);
    }
    attribute.needsUpdate = true;
    if (positions === g.position) {
      const normal = surface.userData.flat ? (this.app.ui.flat.checked ? g.flatNormal : this.smoothNormalsForFlat()) : g.normal;
      surface.geometry.setAttribute("normal", new THREE.BufferAttribute(normal, 3));
    } else {
      // A fresh attribute: the shared one holds the rest normals.
      surface.geometry.deleteAttribute("normal");
      surface.geometry.computeVertexNormals();
    }
    surface.geometry.computeBoundingSphere();
    const edges = this.wire?.geometry.attributes.position;
    if (edges && g.edges) {
      for (let e = 0; e < g.edges.length / 2; e++) {
        const [a, b] = [g.edges[2 * e], g.edges[2 * e + 1]];
        edges.setXYZ(2 * e, positions[3 * a], positions[3 * a + 1], positions[3 * a + 2]);
        edges.setXYZ(2 * e + 1, positions[3 * b], positions[3 * b + 1], positions[3 * b + 2]);
      }
      edges.needsUpdate = true;
    }
    this.requestRender();
  }

  /** The polygon under the pointer and its corner nearest to the hit: `{ point, vertex }`, or null. */
  pick(event, positions) {
    if (!this.surface) return null;
    const rect = this.app.ui.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const hit = this.raycaster.intersectObject(this.surface, false)[0];
    if (!hit) return null;
    const g = this.app.state.geometry;
    const f = g.triangleFaces[hit.faceIndex];
    let best = -1;
    let bestDistance = Infinity;
    for (let i = g.faceOffsets[f]; i < g.faceOffsets[f + 1]; i++) {
      const v = g.faceVertices[i];
      const d = hit.point.distanceToSquared(new THREE.Vector3().fromArray(positions, 3 * v));
      if (d < bestDistance) [best, bestDistance] = [v, d];
    }
    return { point: hit.point.clone(), vertex: best };
  }

  /** A hash and the share of non-background pixels of the current picture. */
  picture() {
    this.renderer.render(this.scene, this.camera);
    const gl = this.renderer.getContext();
    const { drawingBufferWidth: w, drawingBufferHeight: h } = gl;
    const pixels = new Uint8Array(w * h * 4);
    gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    let hash = 0;
    let covered = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      const background = Math.abs(pixels[i] - 0xee) + Math.abs(pixels[i + 1] - 0xf0) + Math.abs(pixels[i + 2] - 0xf4) < 6;
      if (!background) covered++;
      hash = (hash * 31 + pixels[i] * 7 + pixels[i + 1] * 3 + pixels[i + 2]) >>> 0;
    }
    return { hash, covered: covered / (w * h) };
  }
}
