// Colour maps and robust ranges for the legend and the mesh colours.
// Diverging: a blue–white–red map centred at zero for signed quantities
// (after Moreland's "cool to warm"); sequential: viridis samples.

const coolWarm = [
  [0.0, [0.230, 0.299, 0.754]],
  [0.25, [0.552, 0.690, 0.996]],
  [0.5, [0.965, 0.965, 0.965]],
  [0.75, [0.957, 0.604, 0.482]],
  [1.0, [0.706, 0.016, 0.150]],
];
const viridis = [
  [0.0, [0.267, 0.005, 0.329]],
  [0.125, [0.283, 0.141, 0.458]],
  [0.25, [0.254, 0.265, 0.530]],
  [0.375, [0.207, 0.372, 0.553]],
  [0.5, [0.164, 0.471, 0.558]],
  [0.625, [0.128, 0.567, 0.551]],
  [0.75, [0.135, 0.659, 0.518]],
  [0.875, [0.478, 0.821, 0.318]],
  [1.0, [0.993, 0.906, 0.144]],
];

function sample(stops, t) {
  const x = Math.min(1, Math.max(0, Number.isFinite(t) ? t : 0.5));
  for (let i = 1; i < stops.length; i++) {
    if (x <= stops[i][0]) {
      const [t0, c0] = stops[i - 1];
      const [t1, c1] = stops[i];
      const s = (x - t0) / (t1 - t0);
      return [c0[0] + s * (c1[0] - c0[0]), c0[1] + s * (c1[1] - c0[1]), c0[2] + s * (c1[2] - c0[2])];
    }
  }
  return stops[stops.length - 1][1];
}

/** A colour map: `diverging` maps [−m, m] symmetric about 0, `sequential` maps [lo, hi]. */
export function colorMap(kind) {
  return kind === "diverging" ? (t) => sample(coolWarm, t) : (t) => sample(viridis, t);
}

/** The value at fraction p of the sorted finite values. */
function quantile(sorted, p) {
  if (sorted.length === 0) return 0;
  const x = p * (sorted.length - 1);
  const i = Math.floor(x);
  const j = Math.min(sorted.length - 1, i + 1);
  return sorted[i] + (x - i) * (sorted[j] - sorted[i]);
}

/**
 * Range of `values` with `clip` percent cut at each end. For diverging maps
 * the range is symmetric about zero, so white always means zero.
 */
export function robustRange(values, clip, kind) {
  const sorted = Float64Array.from(values).filter(Number.isFinite).sort();
  let lo = quantile(sorted, clip / 100);
  let hi = quantile(sorted, 1 - clip / 100);
  if (kind === "diverging") {
    const m = Math.max(Math.abs(lo), Math.abs(hi)) || 1;
    return [-m, m];
  }
  if (!(hi > lo)) hi = lo + (Math.abs(lo) || 1);
  return [lo, hi];
}

/** Fills a canvas with the colour bar of `map`. */
export function drawColorBar(canvas, map) {
  const context = canvas.getContext("2d");
  const { width, height } = canvas;
  for (let x = 0; x < width; x++) {
    const [r, g, b] = map(x / (width - 1));
    context.fillStyle = `rgb(${255 * r | 0}, ${255 * g | 0}, ${255 * b | 0})`;
    context.fillRect(x, 0, 1, height);
  }
}

/** Draws a histogram of the values that fall in [lo, hi] (clipped ones at the ends). */
export function drawHistogram(canvas, values, lo, hi, map) {
  const context = canvas.getContext("2d");
  const { width, height } = canvas;
  context.clearRect(0, 0, width, height);
  const bins = new Float64Array(48);
  for (const v of values) {
    if (!Number.isFinite(v)) continue;
    const t = (v - lo) / (hi - lo);
    bins[Math.min(bins.length - 1, Math.max(0, Math.floor(t * bins.length)))]++;
  }
  const top = Math.max(...bins) || 1;
  const w = width / bins.length;
  bins.forEach((count, i) => {
    const [r, g, b] = map((i + 0.5) / bins.length);
    context.fillStyle = `rgb(${255 * r | 0}, ${255 * g | 0}, ${255 * b | 0})`;
    const h = Math.max(count > 0 ? 1 : 0, (height * Math.sqrt(count)) / Math.sqrt(top));
    context.fillRect(i * w + 0.5, height - h, w - 1, h);
  });
}

/** Short numbers for the legend: 3 significant digits, exponent when needed. */
/** Short text for x; `span` (the legend's range) adds digits so that
 * ticks over a narrow range, e.g. 1 … 1.01, stay distinct. */
export function formatNumber(x, span = 0) {
  if (x === 0) return "0";
  const a = Math.abs(x);
  if (a >= 1e4 || a < 1e-3) return x.toExponential(2);
  const digits = span > 0 ? Math.min(8, Math.max(3, Math.ceil(Math.log10(a / span)) + 2)) : 3;
  const text = x.toPrecision(digits);
  return text.includes(".") ? text.replace(/\.?0+$/, "") : text;
}
