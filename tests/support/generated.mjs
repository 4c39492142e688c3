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
