// Runs the paper's experiments (polyddg's paperExperiment) off the main thread.
import { init, paperExperiment } from "./polyddg/index.js";

const ready = init();
self.onmessage = async ({ data: { name } }) => {
  try {
    await ready;
    const start = performance.now();
    const result = paperExperiment(name);
    self.postMessage({ name, result, ms: performance.now() - start });
  } catch (e) {
    self.postMessage({ name, error: e instanceof Error ? e.message : String(e) });
  }
};
