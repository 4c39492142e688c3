// The demo's compute thread: owns the polyddg Mesh, answers requests from the
// page. Every reply carries the request id; typed arrays are transferred.
// A failed request leaves the current mesh untouched.
import { init, Mesh, bufferGeometryArrays } from "./polyddg/index.js";

let mesh = null;
// Edit mode's rest shape (the mesh's faces at the positions the current handle started from) and its version.
let editMesh = null;
let editVersion = -1;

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

function count(issue) {
  return issue.count;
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
    faceComponents: d.faceComponents,
    eulerCharacteristic: d.eulerCharacteristic,
    maxNonPlanarity: d.maxNonPlanarity,
    nonPlanarFaces: count(d.nonPlanarFaces),
    isManifold: d.isManifold,
    degenerateFaces: count(d.degenerateFaces),
    isolatedVertices: count(d.isolatedVertices),
    verticesWithoutArea: count(d.verticesWithoutArea),
    verticesWithoutNormal: count(d.verticesWithoutNormal),
    nonManifoldEdges: count(d.nonManifoldEdges),
    nonManifoldVertices: count(d.nonManifoldVertices),
    inconsistentlyOrientedEdges: count(d.inconsistentlyOrientedEdges),
    problems: d.problems,
  };
}

/** What `cleaned()` with its defaults would change, without keeping the result. */
function repairPreview(m) {
  const c = m.cleaned();
  c.mesh.free();
  const { mergedVertices, removedFaces, removedVertices, flippedFaces } = c;
  return { mergedVertices, removedFaces, removedVertices, flippedFaces };
}

/** Makes `next` the current mesh and returns what the page needs to draw it. */
function adopt(next, id) {
  progress(id, `building display geometry (${next.faceCount.toLocaleString("en")} faces)`);
  const indexed = bufferGeometryArrays(next);
  const flat = bufferGeometryArrays(next, { flat: true });
  const stats = describe(next);
  progress(id, "checking what a repair would change");
  stats.repair = repairPreview(next);
  const sizes = next.faceSizes();
  const offsets = new Uint32Array(sizes.length + 1);
  for (let f = 0; f < sizes.length; f++) offsets[f + 1] = offsets[f] + sizes[f];
  if (mesh !== next) mesh?.free();
  mesh = next;
  editMesh?.free();
  editMesh = null;
  const geometry = {
    position: indexed.position,
    normal: indexed.normal,
    index: indexed.index,
    edgePositions: indexed.edgePositions,
    edges: indexed.edges,
    // Double precision, for editing and exports (the display arrays are single precision).
    restPositions: next.positions(),
    flatPosition: flat.position,
    flatNormal: flat.normal,
    flatVertexOf: flat.vertexOf,
    flatFaceOf: flat.faceOf,
    triangleFaces: indexed.triangleFaces,
    faceOffsets: offsets,
    faceVertices: next.faceVertices(),
  };
  return { stats, geometry, transfer: Object.values(geometry).map((a) => a.buffer) };
}

/** `adopt`, freeing `next` (and keeping the current mesh) if it fails. */
function adoptOrFree(next, id) {
  try {
    return adopt(next, id);
  } catch (e) {
    if (next !== mesh) next.free();
    throw e;
  }
}

const METHODS = {
  spectral: "spectral conformal map (eigen-solver)",
  arap: "ARAP local/global",
  dirichlet: "symmetric Dirichlet (projected Newton)",
  tutte: "Tutte embedding",
};

/**
 * One chart of a face-connected `part`: the part itself when it is a disk,
 * else opened by a hole of F/25 faces around face 0 when it is a closed genus-0
 * surface. Throws, naming the topology, for anything else. The chart is scaled
 * to the part's surface area, so that the charts of several components share
 * one checkerboard.
 */
function flatten(part, method) {
  const d = part.diagnostics();
  const sphere = d.isSphere;
  if (!d.isDisk && !sphere) {
    throw new Error(
      `not a disk or a closed genus-0 surface (${d.boundaryLoops} boundary loop(s), Euler characteristic ${d.eulerCharacteristic}${d.isManifold ? "" : ", non-manifold"})`,
    );
  }
  let target = part;
  let vertices = null;
  let faces = null;
  if (sphere) ({ mesh: target, vertices, faces } = part.cutHole(0, Math.max(4, Math.round(part.faceCount / 25))));
  try {
    let uv;
    let detail;
    switch (method) {
      case "spectral": {
        const r = target.spectralConformal();
        [uv, detail] = [r.uv, `${r.iterations} eigen iterations, ${r.linearIterations} CG iterations`];
        break;
      }
      case "arap": {
        const r = target.arapParameterization();
        [uv, detail] = [r.uv, `${r.iterations} local/global iterations`];
        break;
      }
      case "dirichlet": {
        const r = target.minimizeDistortion({ energy: "symmetric-dirichlet" });
        [uv, detail] = [r.uv, `${r.iterations} Newton iterations, |∇E|∞ ${r.gradientNorm.toExponential(1)}`];
        break;
      }
      case "tutte":
        [uv, detail] = [target.tutteEmbedding(), "uniform weights, boundary on the unit circle"];
        break;
      default:
        throw new Error(`unknown parameterization '${method}'`);
    }
    // The chart's area as the deformation gradients see it, Σ_f σ₁σ₂ a_f; scaling
    // uv by s multiplies each σ₁σ₂ by s² and leaves σ₁/σ₂ as it is.
    const areas = target.faceAreas();
    const distortion = target.parameterizationDistortion(uv);
    let [surfaceArea, chartArea] = [0, 0];
    areas.forEach((a, f) => {
      surfaceArea += a;
      if (Number.isFinite(distortion.area[f])) chartArea += distortion.area[f] * a;
    });
    const scale = chartArea > 0 && surfaceArea > 0 ? Math.sqrt(surfaceArea / chartArea) : 1;
    for (let i = 0; i < uv.length; i++) uv[i] *= scale;
    for (let f = 0; f < areas.length; f++) distortion.area[f] *= scale * scale;
    return { uv, detail, areas, distortion, vertices, faces, hole: faces ? part.faceCount - faces.length : 0 };
  } finally {
    if (target !== part) target.free();
  }
}

/** Shelf packing of chart boxes [w, h] (largest first) into rows about as wide as the square of their total area. */
function packCharts(boxes, gap) {
  const order = boxes.map((_, i) => i).sort((a, b) => boxes[b][1] - boxes[a][1]);
  const rowWidth = Math.max(Math.sqrt(boxes.reduce((s, [w, h]) => s + (w + gap) * (h + gap), 0)) * 1.2, ...boxes.map(([w]) => w));
  const offsets = new Array(boxes.length);
  let [x, y, rowHeight] = [0, 0, 0];
  for (const i of order) {
    const [w, h] = boxes[i];
    if (x > 0 && x + w > rowWidth) [x, y, rowHeight] = [0, y + rowHeight + gap, 0];
    offsets[i] = [x, y];
    x += w + gap;
    rowHeight = Math.max(rowHeight, h);
  }
  return offsets;
}

const handlers = {
  load({ text, name }, id) {
    progress(id, `parsing ${name ?? "the OBJ"} (${(text.length / 1e6).toFixed(1)} MB)`);
    const [next, parseMs] = timed(() => Mesh.fromObj(text));
    const { stats, geometry, transfer } = adoptOrFree(next, id);
    reply(id, { stats, geometry, ms: parseMs }, transfer);
  },

  // The mesh as `cleaned()` makes it: duplicates merged, degenerate faces and
  // isolated vertices removed, orientation made consistent.
  repair(_, id) {
    requireMesh();
    progress(id, "repairing the mesh");
    const [cleaned, ms] = timed(() => mesh.cleaned());
    const { mergedVertices, removedFaces, removedVertices, flippedFaces } = cleaned;
    const { stats, geometry, transfer } = adoptOrFree(cleaned.mesh, id);
    reply(id, { stats, geometry, ms, repaired: { mergedVertices, removedFaces, removedVertices, flippedFaces } }, transfer);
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

  // Evenly spaced streamlines of a field the page holds, `spacing` apart (mesh units).
  streamlines({ directions, degree, spacing }, id) {
    requireMesh();
    progress(id, "tracing streamlines");
    const [lines, ms] = timed(() => mesh.fieldStreamlines(directions, degree, { spacing, maxSamples: 1_500_000 }));
    reply(id, { points: lines.points, offsets: lines.offsets, ms }, [lines.points.buffer, lines.offsets.buffer]);
  },

  contours({ camera, threshold }, id) {
    requireMesh();
    const [lines, ms] = timed(() => mesh.contours(camera, threshold));
    reply(id, { suggestive: lines.suggestive, silhouette: lines.silhouette, ms }, [lines.suggestive.buffer, lines.silhouette.buffer]);
  },

  // Flattening, one chart per face-connected component that is a disk or a
  // closed genus-0 surface (opened by a small hole); the charts are packed side
  // by side. Values come back on this mesh's vertices and faces, NaN where no
  // chart covers them (holes, skipped components, vertices in no face).
  parameterize({ method }, id) {
    requireMesh();
    const d = mesh.diagnostics();
    const whole = d.faceComponents === 1 && d.isolatedVertices.count === 0;
    const parts = whole ? [{ mesh, vertices: null, faces: null }] : mesh.components();
    const uv = new Float64Array(2 * mesh.vertexCount).fill(NaN);
    const conformal = new Float64Array(mesh.faceCount).fill(NaN);
    const area = new Float64Array(mesh.faceCount).fill(NaN);
    const charts = [];
    const skipped = [];
    const start = performance.now();
    try {
      parts.forEach((part, k) => {
        progress(id, parts.length > 1 ? `${METHODS[method] ?? method}: component ${k + 1} of ${parts.length}` : METHODS[method] ?? method);
        try {
          charts.push({ part, ...flatten(part.mesh, method) });
        } catch (e) {
          skipped.push(`component ${k + 1} (${part.mesh.faceCount} faces): ${e instanceof Error ? e.message : e}`);
        }
      });
    } finally {
      for (const part of parts) if (part.mesh !== mesh) part.mesh.free();
    }
    if (charts.length === 0) throw new Error(`no component can be parameterized: ${skipped.join("; ")}`);
    // Each chart's box, then its place in the packing.
    const boxes = charts.map(({ uv: c }) => {
      const box = [Infinity, Infinity, -Infinity, -Infinity];
      for (let i = 0; i < c.length; i += 2) {
        if (!Number.isFinite(c[i]) || !Number.isFinite(c[i + 1])) continue;
        box[0] = Math.min(box[0], c[i]);
        box[1] = Math.min(box[1], c[i + 1]);
        box[2] = Math.max(box[2], c[i]);
        box[3] = Math.max(box[3], c[i + 1]);
      }
      return box;
    });
    const gap = 0.05 * Math.max(...boxes.map((b) => Math.max(b[2] - b[0], b[3] - b[1])));
    const places = packCharts(boxes.map((b) => [b[2] - b[0], b[3] - b[1]]), gap);
    let weighted = 0;
    let total = 0;
    let hole = 0;
    charts.forEach((chart, k) => {
      const [dx, dy] = [places[k][0] - boxes[k][0], places[k][1] - boxes[k][1]];
      // chart vertex i → part vertex → this mesh's vertex
      for (let i = 0; i < chart.uv.length / 2; i++) {
        const local = chart.vertices ? chart.vertices[i] : i;
        const v = chart.part.vertices ? chart.part.vertices[local] : local;
        uv[2 * v] = chart.uv[2 * i] + dx;
        uv[2 * v + 1] = chart.uv[2 * i + 1] + dy;
      }
      for (let f = 0; f < chart.areas.length; f++) {
        const local = chart.faces ? chart.faces[f] : f;
        const g = chart.part.faces ? chart.part.faces[local] : local;
        conformal[g] = chart.distortion.conformal[f];
        area[g] = chart.distortion.area[f];
        if (Number.isFinite(chart.distortion.conformal[f])) {
          weighted += chart.distortion.conformal[f] * chart.areas[f];
          total += chart.areas[f];
        }
      }
      hole += chart.hole;
    });
    const detail = charts.length === 1 ? charts[0].detail : `${charts.length} charts`;
    reply(
      id,
      { uv, conformal, area, meanConformal: weighted / total, removed: hole, charts: charts.length, skipped, detail, ms: performance.now() - start },
      [uv.buffer, conformal.buffer, area.buffer],
    );
  },

  // Poisson editing (Eq. 21) of the rest shape `rest` towards per-face targets, handles and anchors
  // fixed; the rest mesh (and with it the library's editor and its factor of L) is kept while its
  // version stays, so each drag step with the same fixed vertices is a few triangular solves.
  edit({ jacobians, fixedVertices, fixedPositions, rest, restVersion }, id) {
    requireMesh();
    if (editMesh === null || editVersion !== restVersion) {
      editMesh?.free();
      editMesh = null;
      editMesh = Mesh.fromArrays(rest, mesh.faceSizes(), mesh.faceVertices());
      editVersion = restVersion;
    }
    const [positions, ms] = timed(() => editMesh.poissonEditing(jacobians, { fixedVertices, fixedPositions }));
    reply(id, { positions, ms }, [positions.buffer]);
  },

  // The current mesh as OBJ text (polygons kept).
  "export-obj"(_, id) {
    requireMesh();
    reply(id, { text: mesh.toObj() });
  },

  // A failure outside any handler, as a trap or an abort would be: the page
  // must notice, restart the worker and reload the mesh (end-to-end tests).
  "test-crash"() {
    setTimeout(() => {
      throw new Error("deliberate worker crash (test hook)");
    });
  },

  // The vertices of edges with one face, each once (loops may touch at a vertex).
  "boundary-vertices"(_, id) {
    requireMesh();
    const onBoundary = new Set(mesh.boundaryLoops().flatMap((loop) => Array.from(loop)));
    const vertices = Uint32Array.from([...onBoundary].sort((x, y) => x - y));
    reply(id, { vertices }, [vertices.buffer]);
  },

  // The library's default options (λ = 1/3), so that the geodesic and edit modes share one solver.
  geodesic({ sources, spacing }, id) {
    requireMesh();
    progress(id, "heat-method geodesic distance");
    const [values, ms] = timed(() => mesh.geodesicDistance(sources));
    const lines = spacing > 0 ? mesh.isolines(values, spacing) : new Float32Array(0);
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
