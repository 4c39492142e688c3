// The demo's compute thread: owns the polyddg Mesh, answers requests from the
// page. Every reply carries the request id; typed arrays are transferred.
// A failed request leaves the current mesh untouched.
import { init, Mesh, bufferGeometryArrays } from "./polyddg/index.js";
import { isolines } from "./isolines.js";

let mesh = null;
let faceOffsets = null;
let faceVertices = null;

const ready = init();

function reply(id, body, transfer = []) {
  self.postMessage({ id, ...body }, transfer);
}

function progress(id, text) {
  self.postMessage({ id, progress: text });
}

function timed(f) {
  const start = performance.now();
  const value = f();
  return [value, performance.now() - start];
}

function describe(m) {
  const d = m.diagnostics();
  return {
    vertexCount: d.vertexCount,
    faceCount: d.faceCount,
    edgeCount: d.edgeCount,
    faceDegrees: d.faceDegrees,
    boundaryLoops: d.boundaryLoops,
    components: d.components,
    eulerCharacteristic: d.eulerCharacteristic,
    maxNonPlanarity: d.maxNonPlanarity,
    nonPlanarFaces: d.nonPlanarFaces.count,
    isManifold: d.isManifold,
    problems: d.problems,
  };
}

const handlers = {
  load({ text }, id) {
    progress(id, "parsing OBJ");
    const [next, parseMs] = timed(() => Mesh.fromObj(text));
    progress(id, "building display geometry");
    const indexed = bufferGeometryArrays(next);
    const flat = bufferGeometryArrays(next, { flat: true });
    const stats = describe(next);
    const sizes = next.faceSizes();
    const offsets = new Uint32Array(sizes.length + 1);
    for (let f = 0; f < sizes.length; f++) offsets[f + 1] = offsets[f] + sizes[f];
    mesh?.free();
    mesh = next;
    faceOffsets = offsets;
    faceVertices = next.faceVertices();
    const geometry = {
      position: indexed.position,
      normal: indexed.normal,
      index: indexed.index,
      edgePositions: indexed.edgePositions,
      flatPosition: flat.position,
      flatNormal: flat.normal,
      flatVertexOf: flat.vertexOf,
      flatFaceOf: flat.faceOf,
      triangleFaces: indexed.triangleFaces,
      faceOffsets: offsets.slice(),
      faceVertices: faceVertices.slice(),
    };
    const transfer = Object.values(geometry).map((a) => a.buffer);
    reply(id, { stats, geometry, ms: parseMs }, transfer);
  },

  quantity({ quantity, lambda }, id) {
    requireMesh();
    progress(id, `computing ${quantity}`);
    const [result, ms] = timed(() => {
      switch (quantity) {
        case "mean-vertex":
          return { values: mesh.meanCurvature(lambda), at: "vertex" };
        case "mean":
          return { values: mesh.faceCurvatures().mean, at: "face" };
        case "gaussian":
          return { values: mesh.faceCurvatures().gaussian, at: "face" };
        case "k1":
        case "k2": {
          const k = mesh.principalCurvatures();
          return { values: k[quantity], at: "vertex", d1: k.d1, d2: k.d2 };
        }
        case "area":
          return { values: mesh.faceAreas(), at: "face" };
        default:
          throw new Error(`unknown quantity '${quantity}'`);
      }
    });
    const transfer = [result.values.buffer, result.d1?.buffer, result.d2?.buffer].filter(Boolean);
    reply(id, { ...result, ms }, transfer);
  },

  field({ degree, constraints, lambda }, id) {
    requireMesh();
    progress(id, `solving the smoothest ${degree}-direction field`);
    const [directions, ms] = timed(() => mesh.smoothestDirectionField({ degree, constraints, lambda, tolerance: 1e-6 }));
    const singular = mesh.directionFieldSingularities(directions, degree);
    reply(id, { directions, singularFaces: singular.faces, singularIndices: singular.indices, ms }, [
      directions.buffer,
      singular.faces.buffer,
      singular.indices.buffer,
    ]);
  },

  contours({ camera, threshold }, id) {
    requireMesh();
    const [lines, ms] = timed(() => mesh.contours(camera, threshold));
    reply(id, { suggestive: lines.suggestive, silhouette: lines.silhouette, ms }, [lines.suggestive.buffer, lines.silhouette.buffer]);
  },

  // Flattening: the mesh itself when it is a disk, else opened by a hole of
  // F/25 faces around face 0. Values come back on the original vertices and
  // faces (NaN where the hole is).
  parameterize({ method }, id) {
    requireMesh();
    const stats = mesh.diagnostics();
    const disk = stats.boundaryLoops === 1 && stats.components === 1 && stats.eulerCharacteristic === 1;
    const closedSphere = stats.boundaryLoops === 0 && stats.components === 1 && stats.eulerCharacteristic === 2;
    if (!disk && !closedSphere) {
      throw new Error(
        `parameterization needs a disk or a closed genus-0 mesh to open; this one has ${stats.components} component(s), ${stats.boundaryLoops} boundary loop(s) and Euler characteristic ${stats.eulerCharacteristic}`,
      );
    }
    let target = mesh;
    let vertices = null;
    let faces = null;
    if (closedSphere) {
      progress(id, "opening the closed mesh with a hole");
      const hole = Math.max(4, Math.round(mesh.faceCount / 25));
      ({ mesh: target, vertices, faces } = mesh.cutHole(0, hole));
    }
    try {
      progress(id, { spectral: "spectral conformal map (eigen-solver)", arap: "ARAP local/global", dirichlet: "symmetric Dirichlet (projected Newton)", tutte: "Tutte embedding" }[method] ?? method);
      const [result, ms] = timed(() => {
        switch (method) {
          case "spectral": {
            const r = target.spectralConformal();
            return { uv: r.uv, detail: `${r.iterations} eigen iterations, ${r.linearIterations} CG iterations` };
          }
          case "arap": {
            const r = target.arapParameterization();
            return { uv: r.uv, detail: `${r.iterations} local/global iterations` };
          }
          case "dirichlet": {
            const r = target.minimizeDistortion({ energy: "symmetric-dirichlet" });
            return { uv: r.uv, detail: `${r.iterations} Newton iterations, |∇E|∞ ${r.gradientNorm.toExponential(1)}` };
          }
          case "tutte":
            return { uv: target.tutteEmbedding(), detail: "uniform weights, boundary on the unit circle" };
          default:
            throw new Error(`unknown parameterization '${method}'`);
        }
      });
      const d = target.parameterizationDistortion(result.uv);
      const uv = new Float64Array(2 * mesh.vertexCount).fill(NaN);
      const conformal = new Float64Array(mesh.faceCount).fill(NaN);
      const area = new Float64Array(mesh.faceCount).fill(NaN);
      for (let i = 0; i < target.vertexCount; i++) {
        const v = vertices ? vertices[i] : i;
        uv[2 * v] = result.uv[2 * i];
        uv[2 * v + 1] = result.uv[2 * i + 1];
      }
      const areas = target.faceAreas();
      let weighted = 0;
      let total = 0;
      for (let f = 0; f < target.faceCount; f++) {
        const g = faces ? faces[f] : f;
        conformal[g] = d.conformal[f];
        area[g] = d.area[f];
        weighted += d.conformal[f] * areas[f];
        total += areas[f];
      }
      const removed = faces ? mesh.faceCount - faces.length : 0;
      reply(id, { uv, conformal, area, meanConformal: weighted / total, removed, detail: result.detail, ms }, [uv.buffer, conformal.buffer, area.buffer]);
    } finally {
      if (target !== mesh) target.free();
    }
  },

  geodesic({ source, lambda, spacing }, id) {
    requireMesh();
    progress(id, "heat-method geodesic distance");
    const [values, ms] = timed(() => mesh.geodesicDistance([source], { lambda }));
    const positions = mesh.positions();
    const lines = isolines(values, positions, faceOffsets, faceVertices, spacing);
    reply(id, { values, lines, ms }, [values.buffer, lines.buffer]);
  },
};

function requireMesh() {
  if (mesh === null) throw new Error("no mesh is loaded");
}

self.onmessage = async ({ data }) => {
  const { id, type, ...args } = data;
  try {
    await ready;
    const handler = handlers[type];
    if (!handler) throw new Error(`unknown request '${type}'`);
    handler(args, id);
  } catch (e) {
    reply(id, { error: e instanceof Error ? e.message : String(e) });
  }
};
