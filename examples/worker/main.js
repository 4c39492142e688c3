// The page: asks the worker for a smoothest cross field and curvature, and
// keeps animating meanwhile (the work never blocks this thread).
const status = document.getElementById("status");
const ticks = document.getElementById("ticks");
const worker = new Worker(new URL("./worker.js", import.meta.url), { type: "module" });

let frames = 0;
let waiting = true;
(function tick() {
  if (!waiting) return;
  ticks.textContent = `the page stays responsive: ${++frames} frames drawn while waiting`;
  requestAnimationFrame(tick);
})();

worker.onmessage = ({ data }) => {
  waiting = false;
  if (data.error) {
    status.textContent = `error: ${data.error}`;
    return;
  }
  const { H, field, singularities, ms } = data; // transferred typed arrays
  const finite = H.filter(Number.isFinite);
  status.textContent =
    `${H.length} vertices: mean curvature from ${Math.min(...finite).toFixed(2)} to ${Math.max(...finite).toFixed(2)}; ` +
    `a 4-direction field (${field.length / 3} directions) with ${singularities} singularities, in ${ms.toFixed(0)} ms in the worker`;
};
worker.postMessage({ url: new URL("../spot_control_mesh.obj", location.href).href });
