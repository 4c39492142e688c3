// The worker: owns the Mesh (WebAssembly memory cannot be posted), computes,
// and transfers the results back.
import { init, Mesh } from "../node_modules/polyddg/index.js"; // import maps do not reach workers

const ready = init();

self.onmessage = async ({ data }) => {
  let mesh;
  try {
    await ready;
    mesh = Mesh.fromObj(await (await fetch(data.url)).text());
    const start = performance.now();
    const H = mesh.meanCurvature();
    const field = mesh.smoothestDirectionField({ degree: 4 });
    const { faces } = mesh.directionFieldSingularities(field, 4);
    const ms = performance.now() - start;
    self.postMessage({ H, field, singularities: faces.length, ms }, [H.buffer, field.buffer]);
  } catch (e) {
    self.postMessage({ error: e.message });
  } finally {
    mesh?.free();
  }
};
