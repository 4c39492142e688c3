// What is drawn over the surface: line segments, polylines, glyphs of
// n-direction fields and marker spheres. `draw()` rebuilds the overlay group
// from the current mode's `overlay(overlays)`.
import * as THREE from "three";

export class Overlays {
  constructor(app) {
    this.app = app;
    this.group = new THREE.Group();
    app.view.group.add(this.group);
  }

  /** Rebuilds everything from the current mode. */
  draw() {
    const { app } = this;
    this.clear();
    const mode = app.ui.mode.value;
    app.modes[mode]?.overlay?.(this);
    app.view.wireMaterial.opacity = mode === "field" || mode === "contours" ? 0.12 : 0.28;
    app.updateExports();
    app.view.requestRender();
  }

  clear() {
    this.group.traverse((o) => o.geometry?.dispose());
    this.app.view.group.remove(this.group);
    this.group = new THREE.Group();
    this.app.view.group.add(this.group);
  }

  add(object) {
    this.group.add(object);
    return object;
  }

  /** Line segments from a flat array of end points (6 per segment). */
  segments(positions, color, opacity = 1) {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute("position", new THREE.BufferAttribute(positions, 3));
    return this.add(new THREE.LineSegments(geometry, new THREE.LineBasicMaterial({ color, transparent: opacity < 1, opacity })));
  }

  /** Polylines given as points (3 per point) and offsets (line k: points offsets[k]..offsets[k+1]), as one draw call. */
  polylines(points, offsets, color, opacity = 1) {
    let count = 0;
    for (let k = 0; k + 1 < offsets.length; k++) count += Math.max(0, offsets[k + 1] - offsets[k] - 1);
    const out = new Float32Array(6 * count);
    let j = 0;
    for (let k = 0; k + 1 < offsets.length; k++) {
      for (let i = offsets[k]; i + 1 < offsets[k + 1]; i++) {
        out.set(points.subarray(3 * i, 3 * i + 6), j);
        j += 6;
      }
    }
    return this.segments(out, color, opacity);
  }

  /** Spheres at `points` (THREE.Vector3), each with its colour and radius (a number or one per point). */
  markers(points, colors, radius) {
    const mesh = new THREE.InstancedMesh(new THREE.SphereGeometry(1, 12, 8), new THREE.MeshStandardMaterial({ roughness: 0.5 }), points.length);
    const m = new THREE.Matrix4();
    const scale = new THREE.Vector3();
    const identity = new THREE.Quaternion();
    points.forEach((p, i) => {
      const r = typeof radius === "number" ? radius : radius[i];
      mesh.setMatrixAt(i, m.compose(p, identity, scale.set(r, r, r)));
      mesh.setColorAt(i, new THREE.Color(colors[i]));
    });
    return this.add(mesh);
  }

  /** A drawn stroke: its polyline and a small sphere per point. */
  stroke(points) {
    const object = new THREE.Group();
    object.add(new THREE.Line(new THREE.BufferGeometry().setFromPoints(points), new THREE.LineBasicMaterial({ color: 0xf08c00 })));
    this.add(object);
    this.markers(points, points.map(() => 0xf08c00), 0.22 * this.app.state.meanEdge);
  }
}

/**
 * Glyphs of an n-direction field on the displayed positions: n rays for odd n,
 * n/2 centred segments for even n, at most about 20,000 vertices.
 */
export function fieldGlyphs(geometry, directions, degree, length) {
  const count = geometry.position.length / 3;
  const stride = Math.max(1, Math.ceil(count / 20000));
  const rays = degree % 2 === 1 ? degree : degree / 2;
  const out = new Float32Array(Math.ceil(count / stride) * rays * 6);
  let k = 0;
  const p = new THREE.Vector3(), n = new THREE.Vector3(), d = new THREE.Vector3(), b = new THREE.Vector3(), r = new THREE.Vector3();
  for (let v = 0; v < count; v += stride) {
    p.fromArray(geometry.position, 3 * v);
    n.fromArray(geometry.normal, 3 * v);
    d.fromArray(directions, 3 * v);
    // No direction at vertices in no face (NaN): no glyph.
    if (!Number.isFinite(d.x + d.y + d.z + n.x + n.y + n.z)) continue;
    b.crossVectors(n, d);
    p.addScaledVector(n, 0.02 * length);
    for (let j = 0; j < rays; j++) {
      const angle = (2 * Math.PI * j) / degree;
      r.copy(d).multiplyScalar(Math.cos(angle)).addScaledVector(b, Math.sin(angle)).multiplyScalar(length);
      const from = degree % 2 === 1 ? p : p.clone().addScaledVector(r, -0.5);
      const to = degree % 2 === 1 ? p.clone().add(r) : p.clone().addScaledVector(r, 0.5);
      out.set([from.x, from.y, from.z, to.x, to.y, to.z], 6 * k++);
    }
  }
  return out.subarray(0, 6 * k);
}

/** Face f's centroid lifted along its vertices' mean normal, and its mean edge length. */
export function faceCentroid(geometry, f, lift = 0) {
  const c = new THREE.Vector3();
  const normal = new THREE.Vector3();
  const [start, end] = [geometry.faceOffsets[f], geometry.faceOffsets[f + 1]];
  let perimeter = 0;
  const a = new THREE.Vector3(), b = new THREE.Vector3();
  for (let i = start; i < end; i++) {
    a.fromArray(geometry.position, 3 * geometry.faceVertices[i]);
    b.fromArray(geometry.position, 3 * geometry.faceVertices[i + 1 < end ? i + 1 : start]);
    perimeter += a.distanceTo(b);
    c.add(a);
    normal.add(new THREE.Vector3().fromArray(geometry.normal, 3 * geometry.faceVertices[i]));
  }
  const edge = perimeter / (end - start);
  return { point: c.multiplyScalar(1 / (end - start)).addScaledVector(normal.normalize(), lift * edge), edge };
}
