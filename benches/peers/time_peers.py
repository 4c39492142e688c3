"""polyddg beside its peers on the shared real meshes and a generated
scan-like mesh, timed in one run on one machine, with geodesic accuracy
against exact polyhedral distances.

- smoothest 4-direction field: Adobe Lagrange's native
  `compute_smooth_direction_field` (the same paper's operators);
- heat-method geodesic distance: libigl (`heat_geodesics_precompute` /
  `heat_geodesics_solve`, fan triangulation), potpourri3d's polygon heat
  solver (geometry-central, the same operators) and its triangle heat solver
  (fan triangulation);
- accuracy: mean |d − d_exact| / max d_exact from vertex 0, d_exact by
  libigl's `exact_geodesic` on the fan triangulation (exact on that
  polyhedron; quads are not planar, so each method sees a slightly different
  surface).

Outside CI; needs a venv with `pip install adobe-lagrange libigl potpourri3d
numpy scipy` and the built package (npm run build).

    python benches/peers/time_peers.py > docs/peers.md
"""
import json
from importlib import metadata
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import igl
import lagrange
import numpy as np
import potpourri3d as pp3d

root = Path(__file__).resolve().parents[2]
here = Path(__file__).resolve().parent


def read_polygons(path):
    positions, faces = [], []
    for line in Path(path).read_text().splitlines():
        if line.startswith("v "):
            positions.append([float(x) for x in line.split()[1:4]])
        elif line.startswith("f "):
            faces.append([int(t.split("/")[0]) - 1 for t in line.split()[1:]])
    return np.array(positions), faces


def fan(faces):
    return np.array([[f[0], f[k], f[k + 1]] for f in faces for k in range(1, len(f) - 1)], dtype=np.int64)


def seconds(f):
    t = time.perf_counter()
    result = f()
    return time.perf_counter() - t, result


# Rounds of timings per mesh (see main).
ROUNDS = 3


def median(f, runs=5):
    return sorted(seconds(f)[0] for _ in range(runs))[runs // 2]


def error(d, exact):
    return float(np.mean(np.abs(np.asarray(d) - exact)) / exact.max())


def fmt(s):
    return f"{s * 1e3:.1f} ms" if s < 1 else f"{s:.2f} s"


def main():
    scan = Path(tempfile.mkdtemp()) / "blub-scan-like.obj"
    subprocess.run(["node", str(here / "write-scan-like.mjs"), str(scan)], check=True)
    meshes = [root / "meshes" / m for m in ["spot_quadrangulated.obj", "blub_quadrangulated.obj", "quadknot.obj", "wingnut.obj", "mountain.obj"]]
    meshes.append(scan)
    fields, geodesics, accuracy = [], [], []
    for path in meshes:
        V, polygons = read_polygons(path)
        F = fan(polygons)
        name = path.name
        source = np.array([7919 % len(V)], dtype=np.int64)
        # Rounds that alternate polyddg and each peer, keeping each one's least
        # time: this machine's speed swings by up to 2× over minutes, for Node
        # and native code alike, and the rounds spread both over the same minutes.
        rounds = []
        for _ in range(ROUNDS):
            ours = json.loads(subprocess.run(["node", str(here / "time-ours.mjs"), str(path)], check=True, capture_output=True, text=True).stdout)
            # Lagrange: a fresh mesh per run (the call adds attributes to it), less the loading.
            load, _ = seconds(lambda: lagrange.io.load_mesh(str(path)))
            field, _ = seconds(lambda: lagrange.polyddg.compute_smooth_direction_field(lagrange.io.load_mesh(str(path)), nrosy=4))
            # libigl's heat method on the fan triangulation, potpourri3d's polygon and triangle heat solvers.
            data = igl.HeatGeodesicsData()
            igl_pre, _ = seconds(lambda: igl.heat_geodesics_precompute(V, F, data))
            poly_pre, poly = seconds(lambda: pp3d.PolygonMeshHeatSolver(V, polygons))
            tri_pre, tri = seconds(lambda: pp3d.MeshHeatMethodDistanceSolver(V, F))
            rounds.append(
                dict(
                    ours=ours,
                    lagrange=max(field - load, 0.0),
                    igl_pre=igl_pre,
                    igl_query=median(lambda: igl.heat_geodesics_solve(data, source)),
                    poly_pre=poly_pre,
                    poly_query=median(lambda: poly.compute_distance([int(source[0])])),
                    tri_pre=tri_pre,
                    tri_query=median(lambda: tri.compute_distance(int(source[0]))),
                )
            )
        least = lambda key: min(r[key] for r in rounds)
        ours_least = lambda key: min(r["ours"][key] for r in rounds)
        fields.append((name, len(V), ours_least("field"), least("lagrange")))
        geodesics.append(
            (
                name,
                len(V),
                ours_least("geodesicFirst"),
                ours_least("geodesicLater"),
                least("igl_pre"),
                least("igl_query"),
                least("poly_pre"),
                least("poly_query"),
                least("tri_pre"),
                least("tri_query"),
            )
        )
        # Distances from vertex 0, from the last round's solvers.
        ours = rounds[-1]["ours"]
        d_igl = igl.heat_geodesics_solve(data, np.array([0], dtype=np.int64))
        d_poly = poly.compute_distance([0])
        d_tri = tri.compute_distance(0)
        exact_time, exact = seconds(lambda: igl.exact_geodesic(V, F, VS=np.array([0], dtype=np.int64), VT=np.arange(len(V), dtype=np.int64)))
        accuracy.append((name, len(V), error(ours["distances"], exact), error(d_igl, exact), error(d_poly, exact), error(d_tri, exact), exact_time))
        print(f"{name}: done", file=sys.stderr)
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines() if line.startswith("model name")), platform.processor())
    node = subprocess.run(["node", "--version"], check=True, capture_output=True, text=True).stdout.strip()
    print("---\ntitle: Peers\ngroup: Reports\n---\n")
    print("# polyddg beside its peers\n")
    print(f"Generated by `benches/peers/time_peers.py` on {cpu} ({platform.system()}), Node {node}, Python {platform.python_version()},")
    versions = ", ".join(f"{p} {metadata.version(p)}" for p in ["adobe-lagrange", "libigl", "potpourri3d"])
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root, check=True, capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "diff", "--quiet", "HEAD", "--", "src", "benches", "index.js"], cwd=root).returncode != 0
    print(f"{versions}; {time.strftime('%Y-%m-%d', time.gmtime())}, commit {commit}{' with uncommitted changes' if dirty else ''}; every number from one run.")
    print("polyddg runs as WebAssembly in Node, after warm-up calls on a small sphere (V8 optimizes wasm lazily); the peers run natively.")
    print(f"Each time is the least of {ROUNDS} rounds that alternate polyddg (a fresh Node process per round, timing the median of 3 fresh calls, or of 5 later queries) and each peer (one call per round; queries the median of 5).")
    print("The scan-like mesh is generated (tests/support/generated.mjs: Blub subdivided twice, noise, three holes).\n")
    print("## Smoothest 4-direction field, unconstrained\n")
    print("| mesh | V | polyddg (wasm) | Lagrange (native) | Lagrange / polyddg |")
    print("|---|---|---|---|---|")
    for name, v, ours, theirs in fields:
        print(f"| {name} | {v} | {fmt(ours)} | {fmt(theirs)} | {theirs / ours:.1f}× |")
    print()
    print("## Heat-method geodesic distance, one source\n")
    print("polyddg's first query includes building its operators; its later queries are factored. The peers' precomputation is their factorization.\n")
    print("| mesh | V | polyddg first query | polyddg later query | libigl precompute | libigl query | pp3d polygon heat precompute | query | pp3d triangle heat precompute | query | libigl query / polyddg later |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, v, *times in geodesics:
        print(f"| {name} | {v} | " + " | ".join(fmt(t) for t in times) + f" | {times[3] / times[1]:.2f}× |")
    print()
    print("## Geodesic accuracy: mean |d − d_exact| / max d_exact from vertex 0\n")
    print("d_exact: libigl's exact polyhedral geodesics on the fan triangulation.\n")
    print("| mesh | V | polyddg | libigl heat (fan) | pp3d polygon heat | pp3d triangle heat (fan) | (exact geodesic took) |")
    print("|---|---|---|---|---|---|---|")
    for name, v, a, b, c, d, t in accuracy:
        print(f"| {name} | {v} | {a:.4f} | {b:.4f} | {c:.4f} | {d:.4f} | {fmt(t)} |")


if __name__ == "__main__":
    main()
