"""polyddg against its peers, as relative Frobenius differences:
- Adobe Lagrange's independent implementation of the same paper
  (lagrange.polyddg) on every sample mesh: the Laplacian (λ = 1) and the gradient;
- on the triangle meshes, libigl's cotmatrix (negative semi-definite, so
  compared with −L) and geometry-central's cotan Laplacian (via potpourri3d).
Outside CI; needs a venv with `pip install adobe-lagrange libigl potpourri3d
numpy scipy` and the built package (npm run build).

    python benches/peers/compare_peers.py [meshes/*.obj]
"""
import glob
import json
import subprocess
import sys
from pathlib import Path

import lagrange
import numpy as np
import scipy.sparse as sp

root = Path(__file__).resolve().parents[2]


def ours(path):
    out = subprocess.run(["node", str(root / "benches/peers/export-operators.mjs"), str(path)], check=True, capture_output=True, text=True).stdout
    data = json.loads(out)
    m = lambda c: sp.csr_matrix((c["values"], c["indices"], c["indptr"]), shape=(c["rows"], c["cols"]))
    return m(data["laplacian"]), m(data["gradient"])


def relative(a, b):
    return sp.linalg.norm(a - b) / max(sp.linalg.norm(b), 1e-300)


def main(paths):
    print("| mesh | V | F | Laplacian ‖ours − Lagrange‖ / ‖Lagrange‖ | gradient, same |")
    print("|---|---|---|---|---|")
    worst = 0.0
    for path in paths:
        mesh = lagrange.io.load_mesh(str(path))
        ops = lagrange.polyddg.DifferentialOperators(mesh)
        laplacian, gradient = ours(path)
        theirs_l = sp.csr_matrix(ops.laplacian(beta=1.0))
        theirs_g = sp.csr_matrix(ops.gradient())
        dl, dg = relative(laplacian, theirs_l), relative(gradient, theirs_g)
        worst = max(worst, dl, dg)
        print(f"| {Path(path).name} | {mesh.num_vertices} | {mesh.num_facets} | {dl:.1e} | {dg:.1e} |")
    print(f"\nlargest relative difference: {worst:.1e}\n")
    import igl
    import potpourri3d as pp3d

    print("| triangle mesh | ‖L + igl.cotmatrix‖ / ‖L‖ | ‖L − geometry-central cotan Laplacian‖ / ‖L‖ |")
    print("|---|---|---|")
    for path in paths:
        faces = [line.split()[1:] for line in Path(path).read_text().splitlines() if line.startswith("f ")]
        if any(len(f) != 3 for f in faces):
            continue
        V, F = pp3d.read_mesh(str(path))
        laplacian, _ = ours(path)
        libigl = sp.csr_matrix(igl.cotmatrix(V, F))
        gc = sp.csr_matrix(pp3d.cotan_laplacian(V, F, denom_eps=0.0))
        print(f"| {Path(path).name} | {relative(-libigl, laplacian):.1e} | {relative(gc, laplacian):.1e} |")


if __name__ == "__main__":
    main(sys.argv[1:] or sorted(glob.glob(str(root / "meshes" / "*.obj"))))
