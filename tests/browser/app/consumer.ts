// Type-checked with `tsc --noEmit --strict` against the installed package.
import {
  init,
  Mesh,
  PreparedSolver,
  prepareSolver,
  solveSymmetric,
  bufferGeometryArrays,
  meshFromBufferGeometryArrays,
  type Csr,
  type SolveResult,
  type Diagnostics,
  type DirectionFieldOptions,
  type BufferGeometryArrays,
  type FlatBufferGeometryArrays,
} from "polyddg";

export async function run(text: string): Promise<number> {
  await init();
  const mesh: Mesh = Mesh.fromObj(text);
  const L: Csr = mesh.laplacian(1);
  const b = new Float64Array(mesh.vertexCount).fill(1);
  const result: SolveResult = solveSymmetric(L, b, {
    constantNullspace: true,
    preconditioner: "amg",
    onProgress: ({ iteration, residual }) => iteration < 1000 && residual > 0,
  });
  const solver: PreparedSolver = prepareSolver(L, { blockSize: 1 });
  const again = solver.solve(b, { fixed: { indices: [0], values: [0] }, warmStart: true });
  solver.free();
  const options: DirectionFieldOptions = { degree: 4, constraints: [{ vertex: 0, direction: [1, 0, 0] }], tolerance: 1e-6 };
  const field: Float64Array = mesh.smoothestDirectionField(options);
  const { mean, gaussian } = mesh.faceCurvatures();
  const { k1, d1 } = mesh.principalCurvatures();
  const report: Diagnostics = mesh.diagnostics();
  const indexed: BufferGeometryArrays = bufferGeometryArrays(mesh);
  const flat: FlatBufferGeometryArrays = bufferGeometryArrays(mesh, { flat: true });
  const soup = meshFromBufferGeometryArrays(indexed.position, indexed.index);
  const distance: Float64Array = mesh.geodesicDistance([0], { timeFactor: 1 });
  const jacobians: Float64Array = mesh.deformationGradients(mesh.positions(), { complete: true });
  const lines: { suggestive: Float32Array; silhouette: Float32Array } = mesh.contours([0, 0, 3], 0);
  const edited: Float64Array = mesh.poissonEditing(jacobians, { fixedVertices: [0], fixedPositions: [0, 0, 0], stabilization: "rest" });
  const total = result.x.length + again.iterations + field.length + mean.length + gaussian.length + k1.length + d1.length;
  soup.free();
  mesh.free();
  return total + report.boundaryLoops + flat.vertexOf.length + distance.length + indexed.edges.length + edited.length + lines.silhouette.length + disk();
}

function disk(): number {
  const quad = Mesh.fromArrays([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0], [4], [0, 1, 2, 3]);
  const uv: Float64Array = quad.tutteEmbedding();
  const arap = quad.arapParameterization({ gradientTolerance: 1e-6, maxIterations: 50 });
  const { conformal, area } = quad.parameterizationDistortion(arap.uv);
  quad.free();
  return uv.length + arap.iterations + arap.energies.length + arap.gradientNorm + conformal[0] + area[0];
}
