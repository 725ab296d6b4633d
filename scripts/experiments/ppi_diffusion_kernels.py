#!/usr/bin/python3
"""Does a diffusion kernel help graph matching on the yeast PPI benchmark? (docs/graph-matching.md,
"Structure beyond the adjacency: diffusion kernels"; the large-graph issue's item 4.)

For each noise level, the clean and the noisy graph are replaced by their heat kernels
exp(-t L) (L = D - A, the combinatorial Laplacian) or their resolvents (I + t L)^-1, each scaled so
that its mean squared entry equals the adjacency's (so that match_graphs' absolute beta keeps its
meaning), then matched by gwot.match_graphs with its defaults but beta (a small sweep around the
default); node correctness against the .truth files. The kernels are dense 1004 x 1004 matrices
computed with scipy (expm; a dense solve), which is also what CHOLMOD would give here.
  /usr/bin/python3 scripts/experiments/ppi_diffusion_kernels.py [PPI_DIR] [LEVELS] [T_VALUES] [BETA_FACTORS]
  defaults: ../shared/data/ppi  05,25  0.5,2  0.3,1,3   (needs PYTHONPATH at the gwot module)
"""
import sys
import time
from pathlib import Path

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

import gwot


def kernel(A, kind, t):
    A = sp.csr_matrix(A)
    A = ((A + A.T) * 0.5).toarray()
    L = np.diag(A.sum(1)) - A
    K = la.expm(-t * L) if kind == "heat" else la.solve(np.eye(len(A)) + t * L, np.eye(len(A)), assume_a="sym")
    K = 0.5 * (K + K.T)
    np.fill_diagonal(K, 0.0)
    scale = np.sqrt((A ** 2).mean() / (K ** 2).mean())
    return K * scale


def main():
    ppi = Path(sys.argv[1] if len(sys.argv) > 1 else "../shared/data/ppi")
    levels = (sys.argv[2] if len(sys.argv) > 2 else "05,25").split(",")
    ts = [float(x) for x in (sys.argv[3] if len(sys.argv) > 3 else "0.5,2").split(",")]
    factors = [float(x) for x in (sys.argv[4] if len(sys.argv) > 4 else "0.3,1,3").split(",")]
    from scipy.io import mmread

    def read(path):
        return sp.csr_matrix(mmread(str(path)))

    clean = read(ppi / "yeast_clean.mtx")
    beta0 = gwot.default_matching_options()["beta"]
    print("structure  t     beta      level  NC (%)  seconds")
    for level in levels:
        noisy = read(ppi / f"yeast_noise{level}.mtx")
        truth = np.loadtxt(ppi / f"yeast_noise{level}.truth", dtype=np.int64)
        r = gwot.match_graphs(clean, noisy, num_threads=1)
        print(f"adjacency  -     {beta0:<9.4g} +{level}%  {100 * gwot.node_correctness(r.correspondence, truth):6.2f}"
              f"  {r.seconds:7.1f}", flush=True)
        for kind in ("heat", "resolvent"):
            for t in ts:
                K1, K2 = kernel(clean, kind, t), kernel(noisy, kind, t)
                for f in factors:
                    t0 = time.time()
                    r = gwot.match_graphs(K1, K2, beta=beta0 * f, num_threads=1)
                    nc = 100 * gwot.node_correctness(r.correspondence, truth)
                    print(f"{kind:<10} {t:<5g} {beta0 * f:<9.4g} +{level}%  {nc:6.2f}  {time.time() - t0:7.1f}", flush=True)


if __name__ == "__main__":
    main()
