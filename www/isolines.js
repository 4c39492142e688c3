// Level sets of a per-vertex scalar traced per polygon (not per triangle):
// each level crosses a polygon's boundary an even number of times, and
// consecutive crossings around the polygon are joined. Returns line segments
// as a Float32Array of positions (6 per segment).
export function isolines(values, positions, faceOffsets, faceVertices, spacing) {
  const out = [];
  if (!(spacing > 0)) return new Float32Array(0);
  const crossing = [];
  for (let f = 0; f + 1 < faceOffsets.length; f++) {
    const start = faceOffsets[f];
    const n = faceOffsets[f + 1] - start;
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i < n; i++) {
      const d = values[faceVertices[start + i]];
      lo = Math.min(lo, d);
      hi = Math.max(hi, d);
    }
    if (!Number.isFinite(lo) || !Number.isFinite(hi)) continue;
    for (let k = Math.ceil(lo / spacing); k * spacing <= hi; k++) {
      const level = k * spacing;
      crossing.length = 0;
      for (let i = 0; i < n; i++) {
        const a = faceVertices[start + i];
        const b = faceVertices[start + ((i + 1) % n)];
        // Values exactly at the level count as slightly above it.
        const da = values[a] - level || 1e-300;
        const db = values[b] - level || 1e-300;
        if (da < 0 !== db < 0) {
          const t = da / (da - db);
          crossing.push(
            positions[3 * a] + t * (positions[3 * b] - positions[3 * a]),
            positions[3 * a + 1] + t * (positions[3 * b + 1] - positions[3 * a + 1]),
            positions[3 * a + 2] + t * (positions[3 * b + 2] - positions[3 * a + 2]),
          );
        }
      }
      for (let c = 0; c + 5 < crossing.length; c += 6) out.push(...crossing.slice(c, c + 6));
    }
  }
  return Float32Array.from(out);
}
