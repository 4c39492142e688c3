"""Writes the test fixtures tests/data/exact_geodesics/<mesh>.txt: exact
polyhedral geodesic distances from vertex 0 (libigl's `exact_geodesic` on the
fan triangulation of each face from its first vertex), and in the header
libigl's heat-method error on the same triangulation, the number
tests/geodesic_accuracy.rs holds polyddg to.

Outside CI; needs a venv with `pip install libigl numpy`.

    python benches/peers/write_exact_geodesics.py
"""
from importlib import metadata
from pathlib import Path

import igl
import numpy as np

from time_peers import error, fan, read_polygons, root

MESHES = ["spot_quadrangulated.obj", "quadknot.obj", "wingnut.obj", "blub_quadrangulated.obj", "mountain.obj"]


def main():
    out = root / "tests" / "data" / "exact_geodesics"
    out.mkdir(parents=True, exist_ok=True)
    for name in MESHES:
        V, faces = read_polygons(root / "meshes" / name)
        F = fan(faces)
        source = np.array([0], dtype=np.int64)
        exact = igl.exact_geodesic(V, F, VS=source, VT=np.arange(len(V), dtype=np.int64))
        data = igl.HeatGeodesicsData()
        igl.heat_geodesics_precompute(V, F, data)
        heat = igl.heat_geodesics_solve(data, source)
        lines = [
            f"# exact geodesic distance from vertex 0 on meshes/{name}, fan-triangulated from each face's first vertex",
            f"# written by benches/peers/write_exact_geodesics.py with libigl {metadata.version('libigl')} (exact_geodesic)",
            f"# libigl heat method on the same triangulation: mean |d - exact| / max exact = {error(heat, exact):.6f}",
        ]
        lines += [f"{d:.9g}" for d in exact]
        (out / name.replace(".obj", ".txt")).write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
