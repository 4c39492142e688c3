// The figures page: asks the worker for each experiment in turn and shows its
// table, its log-log plot and whether each rate reaches its bound.
const EXPERIMENTS = ["fig2-mean-curvature", "fig3-gradient", "fig3-covariant-derivative", "fig4-poisson", "fig8-shape-operator"];
const COLOURS = ["#3a6fd8", "#d6453d", "#2f9e63", "#9b59b6", "#e08e0b", "#17a2b8", "#6c757d", "#c2185b"];
const container = document.getElementById("figures");
const status = document.getElementById("status");
const statusText = document.getElementById("status-text");
const worker = new Worker(new URL("./figures-worker.js", import.meta.url), { type: "module" });
function append(node, children) {
  for (const c of children) node.append(c);
  return node;
}

/** An SVG log-log plot of error against resolution, one line per series, and a dashed reference rate. */
function plot(series, rate) {
  const [w, h, left, right, top, bottom] = [740, 380, 64, 270, 20, 46];
  const xs = series.flatMap((s) => s.resolution);
  const ys = series.flatMap((s) => s.error);
  const [lx0, lx1] = [Math.floor(Math.log10(Math.min(...xs))), Math.ceil(Math.log10(Math.max(...xs)))];
  const [ly0, ly1] = [Math.floor(Math.log10(Math.min(...ys))), Math.ceil(Math.log10(Math.max(...ys)))];
  const sx = (x) => left + ((Math.log10(x) - lx0) / Math.max(1e-9, lx1 - lx0)) * (w - left - right);
  const sy = (y) => h - bottom - ((Math.log10(y) - ly0) / Math.max(1e-9, ly1 - ly0)) * (h - top - bottom);
  const parts = [`<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 ${w} ${h}" width="${w}" height="${h}" font-size="12" font-family="system-ui, sans-serif">`];
  for (let k = lx0; k <= lx1; k++) parts.push(`<line x1="${sx(10 ** k)}" y1="${top}" x2="${sx(10 ** k)}" y2="${h - bottom}" stroke="#e3e6ec"/><text x="${sx(10 ** k)}" y="${h - bottom + 16}" text-anchor="middle">10^${k}</text>`);
  for (let k = ly0; k <= ly1; k++) parts.push(`<line x1="${left}" y1="${sy(10 ** k)}" x2="${w - right}" y2="${sy(10 ** k)}" stroke="#e3e6ec"/><text x="${left - 6}" y="${sy(10 ** k) + 4}" text-anchor="end">1e${k}</text>`);
  parts.push(`<text x="${(left + w - right) / 2}" y="${h - 8}" text-anchor="middle">resolution (1 / mean edge length)</text>`);
  series.forEach((s, i) => {
    const colour = COLOURS[i % COLOURS.length];
    const points = s.resolution.map((x, k) => [sx(x), sy(s.error[k])]);
    parts.push(`<polyline points="${points.map((p) => p.join(",")).join(" ")}" fill="none" stroke="${colour}" stroke-width="2"/>`);
    for (const [px, py] of points) parts.push(`<circle cx="${px}" cy="${py}" r="3" fill="${colour}"/>`);
    const ly = top + 16 * i + 8;
    parts.push(`<line x1="${w - right + 12}" y1="${ly}" x2="${w - right + 30}" y2="${ly}" stroke="${colour}" stroke-width="2"/><text x="${w - right + 36}" y="${ly + 4}">${s.family} (${s.slope.toFixed(2)})</text>`);
  });
  if (rate) {
    const [xa, ya] = [series[0].resolution[0], series[0].error[0]];
    const xb = Math.min(10 ** lx1, xa * (ya / 10 ** ly0) ** (1 / rate));
    const ly = top + 16 * series.length + 8;
    parts.push(`<line x1="${sx(xa)}" y1="${sy(ya)}" x2="${sx(xb)}" y2="${sy(ya * (xb / xa) ** -rate)}" stroke="#1c2330" stroke-dasharray="5 4"/>`);
    parts.push(`<line x1="${w - right + 12}" y1="${ly}" x2="${w - right + 30}" y2="${ly}" stroke="#1c2330" stroke-dasharray="5 4"/><text x="${w - right + 36}" y="${ly + 4}">rate ${rate} (reference)</text>`);
  }
  parts.push("</svg>");
  const holder = document.createElement("div");
  holder.innerHTML = parts.join("");
  return holder;
}

function show({ result, ms }) {
  const figure = append(document.createElement("section"), []);
  figure.className = "figure";
  figure.dataset.testid = "figure";
  figure.dataset.name = result.name;
  const title = Object.assign(document.createElement("h2"), { textContent: result.title });
  const what = Object.assign(document.createElement("p"), { className: "hint", textContent: `${result.measure}. The paper: ${result.paper}. Computed in ${ms.toFixed(0)} ms.` });
  const table = document.createElement("table");
  if (result.series.length) {
    table.innerHTML = "<tr><th>family</th><th>faces</th><th>error, coarsest → finest</th><th>rate</th><th>bound</th></tr>";
    result.series.forEach((s, i) => {
      const bound = result.requiredSlopes[i];
      const ok = s.slope >= bound;
      const row = table.insertRow();
      row.innerHTML = `<td>${s.family}</td><td>${s.faces[0]} → ${s.faces.at(-1)}</td><td>${s.error[0].toExponential(2)} → ${s.error.at(-1).toExponential(2)}</td>` +
        `<td data-testid="slope"><b>${s.slope.toFixed(2)}</b></td><td class="${ok ? "pass" : "fail"}">${ok ? "≥" : "<"} ${bound}</td>`;
    });
  } else {
    table.innerHTML = "<tr><th>hexagons</th><th>L∞ error, polygons</th><th>fan triangles</th><th>ratio</th></tr>";
    for (const c of result.comparisons) {
      const row = table.insertRow();
      row.innerHTML = `<td>${c.faces}</td><td data-testid="error"><b>${c.polygons.toFixed(3)}</b></td><td>${c.fanTriangles.toFixed(2)}</td><td>${(c.polygons / c.fanTriangles).toFixed(3)}</td>`;
    }
  }
  append(figure, [title, what, table]);
  if (result.series.length) figure.append(plot(result.series, result.name === "fig4-poisson" || result.name === "fig8-shape-operator" ? 2 : 1));
  container.append(figure);
}

let next = 0;
function run() {
  if (next === EXPERIMENTS.length) {
    status.dataset.busy = "false";
    statusText.textContent = "all experiments done";
    return;
  }
  statusText.textContent = `running ${EXPERIMENTS[next]} (${next + 1} of ${EXPERIMENTS.length})…`;
  worker.postMessage({ name: EXPERIMENTS[next++] });
}
worker.onmessage = ({ data }) => {
  if (data.error) container.append(Object.assign(document.createElement("p"), { className: "error", textContent: `${data.name}: ${data.error}` }));
  else show(data);
  run();
};
worker.onerror = (e) => {
  container.append(Object.assign(document.createElement("p"), { className: "error", textContent: `the worker failed: ${e.message}` }));
  status.dataset.busy = "false";
};
run();
