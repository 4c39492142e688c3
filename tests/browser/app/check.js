// The same checks on every path (static page, module worker, Vite build):
// load a polygon mesh, run operators and solvers, return a plain summary.
export async function check(polyddg, objText) {
  const { init, Mesh, solveSymmetric, prepareSolver, bufferGeometryArrays } = polyddg;
  await init();
  await init(); // idempotent
  const mesh = Mesh.fromObj(objText);
  const H = mesh.meanCurvature();
  const areas = mesh.vertexAreas();
  const total = areas.reduce((s, a) => s + a, 0);
  const meanH = H.reduce((s, h, v) => s + h * areas[v], 0) / total;
  const { mean } = mesh.faceCurvatures();
  const field = mesh.smoothestDirectionField({ degree: 4, constraints: [{ vertex: 0, direction: [1, 0, 0] }] });
  const L = mesh.laplacian();
  const p = mesh.positions();
  const b = Float64Array.from(areas, (a, v) => a * p[3 * v + 1]);
  const solved = solveSymmetric(L, b, { constantNullspace: true });
  const solver = prepareSolver(L);
  const again = solver.solve(b, { constantNullspace: true });
  solver.free();
  let error = "";
  try {
    Mesh.fromObj("v 0 0 0\nf 1 2 3\n");
  } catch (e) {
    error = e instanceof Error ? e.message : String(e);
  }
  const geometry = bufferGeometryArrays(mesh);
  const summary = {
    vertices: mesh.vertexCount,
    faces: mesh.faceCount,
    meanH,
    faceMeanLength: mean.length,
    fieldLength: field.length,
    iterations: solved.iterations,
    residual: solved.residual,
    preparedResidual: again.residual,
    triangles: geometry.index.length / 3,
    wireEdges: geometry.edges.length / 2,
    error,
    stillWorks: mesh.meanCurvature().length === mesh.vertexCount,
  };
  mesh.free();
  return summary;
}
