#!/usr/bin/python3
"""Exact OT and Gromov-Wasserstein, gwot against POT side by side in one process, identical problems.

Entropic GW (PGD, square loss) and exact GW by conditional gradient, n = 100 .. 1000 (2000
with --large). Structure matrices: normalised squared distances of 2-D and 3-D Gaussian
clouds; uniform weights. For the entropic solver both sides run the same number of outer
iterations (tol = 0) and, in the parity row, the same inner Sinkhorn (kernel mode, cold start
each outer iteration, 1000 iterations, stopThr 1e-9, as POT); the default row uses gwot's
defaults (warm-started duals, automatic inner mode). For CG both run to their own
convergence (POT 0.8.2: 200 iterations cap, stopThr 1e-9) and the plans are compared.

    PYTHONPATH=build/release/libgwot/python /usr/bin/python3 bench/peers/gromov_peers.py [--markdown FILE]
"""
import argparse, platform, time, warnings

import numpy as np
import ot

import gwot
import peer_report


def structure(rng, n, dim):
    x = rng.standard_normal((n, dim))
    C = ot.dist(x, x)
    return C / C.max()


def best_time(fn, reps):
    best, out = float("inf"), None
    for _ in range(reps):
        # OpenBLAS worker threads spin for a while after a numpy call; let them go idle so the
        # two libraries do not compete for the 2 cores inside one process.
        time.sleep(0.3)
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="100,250,500,1000")
    ap.add_argument("--large", action="store_true", help="also n = 2000")
    ap.add_argument("--outer", type=int, default=20, help="entropic outer iterations")
    ap.add_argument("--epsilon", type=float, default=1e-2)
    ap.add_argument("--reps", type=int, default=2)
    ap.add_argument("--markdown")
    args = ap.parse_args()
    warnings.filterwarnings("ignore")
    sizes = [int(s) for s in args.sizes.split(",")] + ([2000] if args.large else [])
    rng = np.random.default_rng(0)
    ent, cg, lp = [], [], []
    for n in sizes + ([2000] if not args.large else []):
        x, y = rng.standard_normal((n, 2)), rng.standard_normal((n, 2)) + [1.0, 0.0]
        M = ot.dist(x, y)
        a = rng.uniform(0.5, 1.5, n); a /= a.sum()
        b = rng.uniform(0.5, 1.5, n); b /= b.sum()
        t_pot, (G_pot, l_pot) = best_time(lambda: ot.emd(a, b, M, log=True), args.reps)
        t_gw, (G_gw, l_gw) = best_time(lambda: gwot.emd(a, b, M, log=True), args.reps)
        lp.append((n, t_pot, t_gw, l_pot["cost"], l_gw["cost"]))
        print(f"emd n={n}: POT {t_pot:.3f}s gwot {t_gw:.3f}s", flush=True)
    for n in sizes:
        C1, C2 = structure(rng, n, 2), structure(rng, n, 3)
        p = q = np.full(n, 1.0 / n)
        t_pot, T_pot = best_time(lambda: ot.gromov.entropic_gromov_wasserstein(
            C1, C2, p, q, "square_loss", args.epsilon, max_iter=args.outer, tol=0.0), args.reps)
        t_par, T_par = best_time(lambda: gwot.entropic_gromov_wasserstein(
            C1, C2, p, q, "square_loss", args.epsilon, max_iter=args.outer, tol=0.0, warmstart=False,
            method="sinkhorn", numItermax=1000, stopThr=1e-9, inner_check_every=10), args.reps)
        t_def, T_def = best_time(lambda: gwot.entropic_gromov_wasserstein(
            C1, C2, p, q, "square_loss", args.epsilon, max_iter=args.outer, tol=0.0, warmstart=True), args.reps)
        v_pot = ot.gromov.gwloss(*ot.gromov.init_matrix(C1, C2, p, q, "square_loss"), T_pot)
        v_gw = gwot.gw_loss(C1, C2, p, q, T_par)
        ent.append((n, t_pot, t_par, t_def, np.abs(T_par - T_pot).max(), np.abs(T_def - T_pot).max(), v_pot, v_gw))
        print(f"entropic n={n}: POT {t_pot:.3f}s gwot parity {t_par:.3f}s default {t_def:.3f}s", flush=True)
        t_pcg, (G_pot, log_pot) = best_time(lambda: ot.gromov.gromov_wasserstein(
            C1, C2, p, q, "square_loss", log=True), 1 if n >= 1000 else args.reps)
        t_gcg, (G_gw, log_gw) = best_time(lambda: gwot.gromov_wasserstein(
            C1, C2, p, q, "square_loss", log=True, max_iter=200), 1 if n >= 1000 else args.reps)
        cg.append((n, t_pcg, t_gcg, len(log_pot["loss"]) - 1, len(log_gw["loss"]) - 1,
                   np.abs(G_gw - G_pot).max(), log_pot["gw_dist"], log_gw["gw_dist"]))
        print(f"CG n={n}: POT {t_pcg:.3f}s gwot {t_gcg:.3f}s", flush=True)
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    lines = [f"Gromov-Wasserstein vs POT {ot.__version__} (numpy {np.__version__}), {cpu}; best of {args.reps}.", "",
             f"Entropic GW (PGD, square loss, epsilon {args.epsilon}, {args.outer} outer iterations):", "",
             "| n | POT (s) | gwot parity mode (s) | gwot default (s) | speed-up parity | speed-up default | max abs plan diff (parity) | max abs plan diff (default) | GW value POT | GW value gwot |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for n, tp, ta, td, da, dd, vp, vg in ent:
        lines.append(f"| {n} | {tp:.4f} | {ta:.4f} | {td:.4f} | {tp / ta:.1f}x | {tp / td:.1f}x | {da:.1e} | {dd:.1e} | {vp:.8g} | {vg:.8g} |")
    lines += ["", "Exact OT (network simplex; 2-D Gaussian clouds, squared Euclidean cost, random weights):", "",
              "| n | POT ot.emd (s) | gwot.emd (s) | speed-up | cost POT | cost gwot |", "|---|---|---|---|---|---|"]
    for n, tp, tg, cp, cg_ in lp:
        lines.append(f"| {n} | {tp:.4f} | {tg:.4f} | {tp / tg:.1f}x | {cp:.12g} | {cg_:.12g} |")
    lines += ["", "Exact GW by conditional gradient (square loss, each to its own convergence):", "",
              "| n | POT (s) | gwot (s) | speed-up | POT iterations | gwot iterations | max abs plan diff | GW value POT | GW value gwot |",
              "|---|---|---|---|---|---|---|---|---|"]
    for n, tp, tg, ip, ig, d, vp, vg in cg:
        lines.append(f"| {n} | {tp:.4f} | {tg:.4f} | {tp / tg:.1f}x | {ip} | {ig} | {d:.1e} | {vp:.10g} | {vg:.10g} |")
    peer_report.emit(lines, args.markdown)


if __name__ == "__main__":
    main()
