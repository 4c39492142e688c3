// A module worker: the package works here unchanged; typed arrays are transferred.
import * as polyddg from "./node_modules/polyddg/index.js";
import { check } from "./check.js";

self.onmessage = async ({ data }) => {
  try {
    const summary = await check(polyddg, data.text);
    const mesh = polyddg.Mesh.fromObj(data.text);
    const curvature = mesh.meanCurvature();
    mesh.free();
    const quad = polyddg.Mesh.fromArrays(data.positions, new Uint32Array([4]), new Uint32Array([0, 1, 2, 3]));
    const quadArea = quad.faceAreas()[0];
    quad.free();
    self.postMessage({ summary, curvature, quadArea }, [curvature.buffer]);
  } catch (e) {
    self.postMessage({ failed: String((e && e.stack) || e) });
  }
};
