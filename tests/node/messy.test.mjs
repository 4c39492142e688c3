// Every JS entry point on real messy files (meshes/messy/, provenance in
// meshes/PROVENANCE.md) and on a file with an unreferenced vertex: no throw,
// finite values wherever defined, NaN only where index.d.ts says.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { init, Mesh } from "polyddg";

await init();

const finiteExcept = (what, values, width, undefinedAt) => {
  for (let i = 0; i < values.length / width; i++) {
    const chunk = Array.from(values.subarray(i * width, (i + 1) * width));
    if (undefinedAt(i)) assert.ok(chunk.every(Number.isNaN), `${what}: element ${i} should be NaN, is ${chunk}`);
    else assert.ok(chunk.every(Number.isFinite), `${what}: element ${i} should be finite, is ${chunk}`);
  }
};

function checkAll(name, mesh) {
  const d = mesh.diagnostics();
  const isolated = new Set(d.isolatedVertices.count ? isolatedVertices(mesh) : []);
  const noArea = new Set([...isolated, ...verticesWithoutArea(mesh)]);
  finiteExcept(`${name} normals`, mesh.vertexNormals(), 3, (v) => isolated.has(v));
  finiteExcept(`${name} mean curvature`, mesh.meanCurvature(), 1, (v) => noArea.has(v));
  const principal = mesh.principalCurvatures();
  finiteExcept(`${name} k1`, principal.k1, 1, (v) => noArea.has(v));
  mesh.faceCurvatures();
  const field = mesh.smoothestDirectionField({ degree: 4 });
  finiteExcept(`${name} field`, field, 3, (v) => isolated.has(v));
  const anchor = [...Array(mesh.vertexCount).keys()].find((v) => !isolated.has(v));
  const normal = mesh.vertexNormals().subarray(3 * anchor, 3 * anchor + 3);
  const direction = Math.abs(normal[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  const constrained = mesh.smoothestDirectionField({ degree: 4, constraints: [{ vertex: anchor, direction }] });
  finiteExcept(`${name} constrained field`, constrained, 3, (v) => isolated.has(v));
  mesh.directionFieldSingularities(field, 4);
  const distance = mesh.geodesicDistance([anchor]);
  assert.equal(distance[anchor], 0);
  for (let v = 0; v < distance.length; v++) {
    if (isolated.has(v)) assert.ok(Number.isNaN(distance[v]), `${name}: distance at isolated ${v}`);
    else assert.ok(distance[v] >= -1e-9, `${name}: distance ${distance[v]} at ${v}`);
  }
  const scalars = mesh.interpolateScalars([anchor], [1]);
  assert.ok(Math.abs(scalars[anchor] - 1) < 1e-9);
  mesh.interpolateVectors([anchor], direction);
  const identity = new Float64Array(9 * mesh.faceCount);
  for (let f = 0; f < mesh.faceCount; f++) identity.set([1, 0, 0, 0, 1, 0, 0, 0, 1], 9 * f);
  const edited = mesh.poissonEditing(identity);
  const rest = mesh.positions();
  for (let i = 0; i < rest.length; i++) assert.ok(Math.abs(edited[i] - rest[i]) < 1e-5, `${name}: edited coordinate ${i}`);
  mesh.contours([3, 2, 5]);
  const cleaned = mesh.cleaned();
  assert.equal(cleaned.mesh.diagnostics().isolatedVertices.count, 0);
  assert.equal(cleaned.vertexMap.length, mesh.vertexCount);
  assert.equal(cleaned.faceMap.length, cleaned.mesh.faceCount);
  const parts = mesh.components();
  assert.equal(parts.length, d.faceComponents);
  assert.equal(parts.reduce((n, p) => n + p.faces.length, 0), mesh.faceCount);
  for (const p of parts) p.mesh.free();
  cleaned.mesh.free();
}

function isolatedVertices(mesh) {
  const used = new Uint8Array(mesh.vertexCount);
  mesh.faceVertices().forEach((v) => (used[v] = 1));
  return [...used.keys()].filter((v) => !used[v]);
}

function verticesWithoutArea(mesh) {
  const d = mesh.diagnostics().verticesWithoutArea;
  assert.ok(d.count <= d.examples.length, "test meshes keep the list short");
  return Array.from(d.examples);
}

for (const file of ["prout.obj", "torus3_in.obj", "nonoriented_edge.obj", "nonmanifold_edge.obj", "plane.obj"]) {
  test(`every entry point returns on ${file}`, () => {
    const mesh = Mesh.fromObj(readFileSync(new URL(`./meshes/messy/${file}`, import.meta.url), "utf8"));
    checkAll(file, mesh);
    mesh.free();
  });
}

test("a quad with an unreferenced vertex has a mean curvature and a repair", () => {
  const mesh = Mesh.fromObj("v 0 0 0\nv 1 0 0\nv 1 1 0.2\nv 0 1 0\nv 5 5 5\nf 1 2 3 4\n");
  const h = mesh.meanCurvature();
  assert.ok(Number.isFinite(h[0]) && Number.isNaN(h[4]));
  assert.deepEqual(mesh.diagnostics().problems.length, 1);
  const { mesh: clean, vertexMap, removedVertices } = mesh.cleaned();
  assert.equal(clean.vertexCount, 4);
  assert.equal(removedVertices, 1);
  assert.equal(vertexMap[4], 0xffffffff);
  assert.ok(clean.meanCurvature().every(Number.isFinite));
  assert.throws(() => mesh.cleaned({ mergeVertices: -1 }), /merge tolerance/);
  assert.throws(() => mesh.cleaned({ repair: true }), /unknown option 'repair'/);
  clean.free();
  mesh.free();
});
