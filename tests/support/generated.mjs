// Procedural meshes shared by the wasm benchmarks and the demo tests, as flat
// arrays { positions: Float64Array, sizes: Uint32Array, faces: Uint32Array }.

/** OBJ text of flat mesh arrays. */
export function toObj({ positions, sizes, faces }) {
  const lines = [];
  for (let v = 0; v < positions.length; v += 3) lines.push(`v ${positions[v]} ${positions[v + 1]} ${positions[v + 2]}`);
  let k = 0;
  for (const s of sizes) {
    lines.push("f " + Array.from(faces.subarray(k, k + s), (x) => x + 1).join(" "));
    k += s;
  }
  return lines.join("\n") + "\n";
}

/** The unit sphere as a cube of 6 n² quads projected radially (6n² + 2 vertices). */
export function cubeSphere(n) {
  const ids = new Map();
  const positions = [];
  const faces = [];
  const vertex = (p) => {
    const key = p.join(",");
    let id = ids.get(key);
    if (id === undefined) {
      id = positions.length / 3;
      ids.set(key, id);
      const len = Math.hypot(...p);
      positions.push(p[0] / len, p[1] / len, p[2] / len);
    }
    return id;
  };
  for (let axis = 0; axis < 3; axis++)
    for (const sign of [-1, 1]) {
      const at = (a, b) => {
        const p = [0, 0, 0];
        p[axis] = sign * n;
        p[(axis + 1) % 3] = 2 * a - n;
        p[(axis + 2) % 3] = 2 * b - n;
        return vertex(p);
      };
      for (let a = 0; a < n; a++)
        for (let b = 0; b < n; b++) {
          const quad = [at(a, b), at(a + 1, b), at(a + 1, b + 1), at(a, b + 1)];
          faces.push(...(sign > 0 ? quad : quad.reverse()));
        }
    }
  return { positions: Float64Array.from(positions), sizes: new Uint32Array(faces.length / 4).fill(4), faces: Uint32Array.from(faces) };
}

/**
 * A mesh with the defects of real scans, as OBJ text: a cube sphere (n = 12)
 * with `collapsed` quads shrunk to their centroid (zero area, their corners
 * coincident), one vertex in no face, and a separate 6 × 6 quad patch beside
 * the sphere as a second component (a disk). Returns the text with the counts
 * the demo should report.
 */
export function messyScan(collapsed = 4) {
  const sphere = cubeSphere(12);
  const positions = Array.from(sphere.positions);
  const faces = Array.from(sphere.faces);
  const sizes = Array.from(sphere.sizes);
  // Quads far apart from each other (no shared vertex), each collapsed to its centroid.
  for (let k = 0; k < collapsed; k++) {
    const f = 37 + 131 * k;
    const corners = faces.slice(4 * f, 4 * f + 4);
    const c = [0, 1, 2].map((i) => corners.reduce((s, v) => s + positions[3 * v + i], 0) / 4);
    for (const v of corners) positions.splice(3 * v, 3, ...c);
  }
  const sphereVertices = positions.length / 3;
  positions.push(0.1, 0.2, 0.3); // in no face
  const base = positions.length / 3;
  const n = 6;
  for (let j = 0; j <= n; j++) for (let i = 0; i <= n; i++) positions.push(1.6 + (0.8 * i) / n, -0.4 + (0.8 * j) / n, 0.05 * Math.sin(i + j));
  for (let j = 0; j < n; j++)
    for (let i = 0; i < n; i++) {
      const v = base + j * (n + 1) + i;
      faces.push(v, v + 1, v + n + 2, v + n + 1);
      sizes.push(4);
    }
  return {
    text: toObj({ positions: Float64Array.from(positions), sizes: Uint32Array.from(sizes), faces: Uint32Array.from(faces) }),
    degenerateFaces: collapsed,
    isolatedVertex: sphereVertices,
    patchVertices: (n + 1) * (n + 1),
    patchFaces: n * n,
  };
}

/**
 * A large scan-like quad mesh from a polygon mesh `{ positions, sizes, faces }`:
 * `levels` rounds of subdivision without smoothing (each n-gon split into n quads
 * at its centroid and edge midpoints, so every face is non-planar where the
 * base is curved), each vertex displaced along a pseudo-random direction by up
 * to `noise` × the final mean edge (sensor noise), as flat arrays. Used with
 * `Mesh.cutHole` for holes. Deterministic (seeded).
 */
export function scanLike({ positions, sizes, faces }, levels = 2, noise = 0.15, seed = 1) {
  let P = Array.from(positions);
  let S = Array.from(sizes);
  let F = Array.from(faces);
  for (let level = 0; level < levels; level++) {
    const midpoint = new Map();
    const point = (xyz) => (P.push(...xyz), P.length / 3 - 1);
    const mid = (a, b) => {
      const key = a < b ? `${a},${b}` : `${b},${a}`;
      if (!midpoint.has(key)) midpoint.set(key, point([0, 1, 2].map((i) => (P[3 * a + i] + P[3 * b + i]) / 2)));
      return midpoint.get(key);
    };
    const [nextS, nextF] = [[], []];
    let offset = 0;
    for (const n of S) {
      const corners = F.slice(offset, offset + n);
      offset += n;
      const c = point([0, 1, 2].map((i) => corners.reduce((s, v) => s + P[3 * v + i], 0) / n));
      for (let k = 0; k < n; k++) {
        const [prev, v, next] = [corners[(k + n - 1) % n], corners[k], corners[(k + 1) % n]];
        nextF.push(v, mid(v, next), c, mid(prev, v));
        nextS.push(4);
      }
    }
    [S, F] = [nextS, nextF];
  }
  let [edgeSum, edges, offset] = [0, 0, 0];
  for (const n of S) {
    for (let k = 0; k < n; k++) {
      const [a, b] = [F[offset + k], F[offset + ((k + 1) % n)]];
      edgeSum += Math.hypot(P[3 * a] - P[3 * b], P[3 * a + 1] - P[3 * b + 1], P[3 * a + 2] - P[3 * b + 2]);
      edges++;
    }
    offset += n;
  }
  let state = seed >>> 0;
  const random = () => ((state = (Math.imul(state, 1664525) + 1013904223) >>> 0) / 2 ** 32) * 2 - 1;
  const amplitude = (noise * edgeSum) / edges;
  for (let i = 0; i < P.length; i++) P[i] += amplitude * random();
  return { positions: Float64Array.from(P), sizes: Uint32Array.from(S), faces: Uint32Array.from(F) };
}

/**
 * The benchmarks' scan-like mesh as OBJ text: `scanLike` of the OBJ `baseText`
 * (Blub in the benchmarks: 112k vertices) with three holes cut by `cutHole`.
 * `Mesh` is the package's class (this module stays free of the wasm).
 */
export function scanLikeObj(Mesh, baseText) {
  const base = Mesh.fromObj(baseText);
  const scan = scanLike({ positions: base.positions(), sizes: base.faceSizes(), faces: base.faceVertices() });
  base.free();
  let mesh = Mesh.fromArrays(scan.positions, scan.sizes, scan.faces);
  for (const [seed, faces] of [[0, 400], [50000, 900], [90000, 250]]) {
    const { mesh: cut } = mesh.cutHole(seed, faces);
    mesh.free();
    mesh = cut;
  }
  const text = mesh.toObj();
  mesh.free();
  return text;
}
