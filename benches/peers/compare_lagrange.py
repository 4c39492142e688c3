"""polyddg against Adobe Lagrange's independent implementation of the same
paper (lagrange.polyddg), on every sample mesh: the Laplacian (λ = 1) and the
gradient, as relative Frobenius differences. Outside CI; needs a venv with
`pip install adobe-lagrange numpy scipy` and the built package (npm run build).

    python benches/peers/compare_lagrange.py [meshes/*.obj]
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
    print(f"\nlargest relative difference: {worst:.1e}")


if __name__ == "__main__":
    main(sys.argv[1:] or sorted(glob.glob(str(root / "meshes" / "*.obj"))))
