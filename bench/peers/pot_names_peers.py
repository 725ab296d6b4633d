#!/usr/bin/python3
"""POT's helpers and 1-D solvers, gwot against POT side by side in one process, identical inputs.

ot.dist (several metrics and dimensions), ot.emd_1d / ot.emd2_1d and ot.wasserstein_1d (one
sample pair, and a batch of columns), ot.sinkhorn_unbalanced and ot.barycenter (the same
iterations on both sides). Each row: the best of --reps timed calls on each side,
the largest difference of the results, and the ratio POT / gwot (> 1: gwot faster).

    PYTHONPATH=build/release/libgwot/python /usr/bin/python3 bench/peers/pot_names_peers.py [--markdown FILE]
"""
import argparse, platform, time, warnings

import numpy as np
import ot

import gwot
import peer_report


def best_time(fn, reps):
    best, out = float("inf"), None
    for _ in range(reps):
        time.sleep(0.2)  # let OpenBLAS's spinning threads go idle between the two sides
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def row(lines, what, pot_fn, gwot_fn, reps):
    t_pot, r_pot = best_time(pot_fn, reps)
    t_gw, r_gw = best_time(gwot_fn, reps)
    diff = float(np.max(np.abs(np.asarray(r_pot, dtype=float) - np.asarray(r_gw, dtype=float))))
    lines.append(f"| {what} | {t_pot * 1e3:.2f} | {t_gw * 1e3:.2f} | {t_pot / t_gw:.2f} | {diff:.1e} |")


def start(doc, default_reps):
    """The command line (--reps, --markdown), warnings off, and the table's header lines."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--reps", type=int, default=default_reps)
    ap.add_argument("--markdown")
    args = ap.parse_args()
    warnings.filterwarnings("ignore")
    lines = [f"POT {ot.__version__}, gwot {gwot.__version__}, numpy {np.__version__}, Python "
             f"{platform.python_version()}; best of {args.reps} calls per side", "",
             "| call | POT (ms) | gwot (ms) | POT / gwot | max abs diff |", "|---|---:|---:|---:|---:|"]
    return args, lines


def main():
    args, lines = start(__doc__, 5)
    rng = np.random.default_rng(0)
    for n, d, metric in [(1000, 2, "sqeuclidean"), (1000, 64, "sqeuclidean"), (1000, 64, "euclidean"),
                         (1000, 8, "cityblock"), (1000, 64, "cosine"), (1000, 8, "minkowski"),
                         (1000, 8, "chebyshev"), (1000, 8, "canberra")]:
        x, y = rng.standard_normal((n, d)), rng.standard_normal((n, d))
        kw = {"p": 3} if metric == "minkowski" else {}
        row(lines, f"dist {n} x {n}, d = {d}, {metric}", lambda: ot.dist(x, y, metric, **kw),
            lambda: gwot.dist(x, y, metric, **kw), args.reps)
    for n in (10_000, 1_000_000):
        xa, xb = rng.standard_normal(n), rng.standard_normal(n) + 0.5
        a, b = rng.uniform(0.5, 1.5, n), rng.uniform(0.5, 1.5, n)
        a, b = a / a.sum(), b / b.sum()
        row(lines, f"emd2_1d n = m = {n:,}", lambda: ot.emd2_1d(xa, xb, a, b),
            lambda: gwot.emd2_1d(xa, xb, a, b), args.reps)
        row(lines, f"wasserstein_1d n = m = {n:,}, p = 2", lambda: ot.wasserstein_1d(xa, xb, a, b, p=2),
            lambda: gwot.wasserstein_1d(xa, xb, a, b, p=2), args.reps)
    n = 2000
    xa, xb = rng.standard_normal(n), rng.standard_normal(n)
    row(lines, f"emd_1d n = m = {n:,}, dense plan", lambda: ot.emd_1d(xa, xb), lambda: gwot.emd_1d(xa, xb), args.reps)
    U, V = rng.standard_normal((1000, 200)), rng.standard_normal((1000, 200))
    row(lines, "wasserstein_1d batched, 1000 x 200 columns, p = 1", lambda: ot.wasserstein_1d(U, V),
        lambda: gwot.wasserstein_1d(U, V), args.reps)
    for n in (500, 2000):
        x, y = rng.standard_normal((n, 2)), rng.standard_normal((n, 2))
        M = ot.dist(x, y)
        M /= M.max()
        a, b = ot.unif(n), 2.0 * ot.unif(n)
        # The same 100 iterations on both sides (stopThr = 0), so the ratio is per iteration.
        row(lines, f"sinkhorn_unbalanced n = m = {n:,}, reg 0.05, reg_m 1, 100 iterations",
            lambda: ot.sinkhorn_unbalanced(a, b, M, 0.05, 1.0, numItermax=100, stopThr=0),
            lambda: gwot.sinkhorn_unbalanced(a, b, M, 0.05, 1.0, numItermax=100, stopThr=0, warn=False),
            args.reps)
    for n, k in ((200, 3), (1000, 4)):
        x = np.linspace(0, 1, n)[:, None]
        M = ot.dist(x, x)
        A = rng.uniform(0.5, 1.5, (n, k))
        A /= A.sum(axis=0)
        row(lines, f"barycenter n = {n:,}, k = {k}, reg 0.01, 100 iterations",
            lambda: ot.barycenter(A, M, 0.01, numItermax=100, stopThr=0, warn=False),
            lambda: gwot.barycenter(A, M, 0.01, numItermax=100, stopThr=0, warn=False), args.reps)
    peer_report.emit(lines, args.markdown)


if __name__ == "__main__":
    main()
