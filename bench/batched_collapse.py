#!/usr/bin/python3
"""Where the Reference numerics of gwot's batched GW solver collapse, as a function of beta.

Numerics::Reference repeats the SPD code: plain exp(-L / beta) and a +1e-10 guard in both
Sinkhorn divisions. For some pairs the plan then loses its mass and the value comes out ~0
("collapse"). A pair counts as collapsed when the Reference value is below 1e-9 while the
Safe value is above 1e-9 (the values are either close to Safe's or below 1e-9; intermediate
ones are counted and reported). The script measures:

  1. onset scans: the smallest s where Reference collapses, for two shape families,
     (A) square of side 0.6 vs square of side s and (B) square of side s vs 4 points on a
     line with spacing 0.8 s, in float64 and float32, per-problem stopping (each problem as if
     solved alone) and batch-wide stopping with the whole scan as one batch;
  2. random 4-node graphs (positions uniform in [-R, R]^2, fixed seed): the collapsed share
     as a function of R / sqrt(beta) and beta, binned by a characteristic quantity;
  3. simple criteria computed from the first node cost L0 (the loss matrix at the starting
     plan T0 = p q^T): their best threshold and accuracy on the random pairs;
  4. guard or underflow: a NumPy model of the reference (validated against gwot) rerun with
     the guard 1e-10 replaced by 1e-15, 1e-20 and 0.

Scale invariance: scaling every distance by c and beta by c^2 leaves the iteration unchanged
(L / beta and the guards are the same; the value scales by c^2), so for the random pairs the
share depends on R / sqrt(beta) only, and family B's onset is proportional to sqrt(beta).

    /usr/bin/python3 bench/batched_collapse.py --build build/release [--pairs 2000] [--out FILE.md]
"""
import argparse
import math
import os
import sys
import time

import numpy as np

BETAS = (0.01, 0.03, 0.1, 0.3, 1.0)
RHOS = (2.0, 3.0, 4.0, 5.0, 5.5, 6.0, 6.5, 7.0, 7.5, 8.0, 9.0, 10.0, 12.0)  # R / sqrt(beta)
GUARD = 1e-10
TINY = 1e-9  # "collapsed": Reference value below this while Safe's is above


# ---------------------------------------------------------------------------------------------
# graphs and the starting node cost


def dist(points):
    """Euclidean distance matrices of point sets [..., n, 2]."""
    return np.linalg.norm(points[..., :, None, :] - points[..., None, :, :], axis=-1)


def square(s):
    return dist(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float) * np.asarray(s, float).reshape(-1, 1, 1))


def line(spacing):
    pts = np.stack([np.arange(4.0), np.zeros(4)], axis=1)
    return dist(pts * np.asarray(spacing, float).reshape(-1, 1, 1))


def random_graphs(rng, count, radius):
    return dist(rng.uniform(-radius, radius, size=(count, 4, 2)))


def initial_cost(cs, ct):
    """L0 = c_s 1^T + 1 c_t^T - 2 Cs T0 Ct at the starting plan T0 = p q^T (uniform weights)."""
    c = (cs ** 2).mean(-1)[:, :, None] + (ct ** 2).mean(-1)[:, None, :]
    return c - 2 * np.einsum("ki,kj->kij", cs.mean(-1), ct.mean(-1))


# ---------------------------------------------------------------------------------------------
# solvers


def gw(gwot, cs, ct, beta, numerics, dtype, stopping="per_problem"):
    pairs = [(i, i) for i in range(len(cs))]
    return gwot.batched_gw(cs.astype(dtype), ct.astype(dtype), pairs=pairs, beta=beta, numerics=numerics,
                           stopping=stopping).astype(np.float64)


def gw_batch_wide(gwot, cs, ct, beta, dtype, batch):
    """Reference numerics, batch-wide stopping, consecutive chunks of `batch` pairs per call."""
    return np.concatenate([gw(gwot, cs[i:i + batch], ct[i:i + batch], beta, "reference", dtype, "batch_wide")
                           for i in range(0, len(cs), batch)])


def reference_model(cs, ct, beta, guard, dtype, outer=100, inner=50, tol=1e-3):
    """NumPy model of the reference algorithm with the division guard as a parameter.
    Per-problem stopping: each problem stops at its own criteria (as if solved alone)."""
    cs, ct = cs.astype(dtype), ct.astype(dtype)
    N, n = cs.shape[0], cs.shape[1]
    w, g, b_ = dtype(1.0 / n), dtype(guard), dtype(beta)
    c = (cs ** 2).mean(-1)[:, :, None] + (ct ** 2).mean(-1)[:, None, :]
    T = np.full((N, n, n), w * w, dtype)
    live = np.ones(N, bool)
    with np.errstate(all="ignore"):
        for _ in range(outer):
            idx = np.flatnonzero(live)
            if idx.size == 0:
                break
            T0 = T[idx]
            K = np.exp(-(c[idx] - 2 * cs[idx] @ T0 @ ct[idx].swapaxes(1, 2)) / b_) * T0
            a = np.full((idx.size, n, 1), w)
            b = np.empty_like(a)
            run = np.ones(idx.size, bool)
            for _ in range(inner):
                r = np.flatnonzero(run)
                if r.size == 0:
                    break
                br = w / (K[r].swapaxes(1, 2) @ a[r] + g)
                ar = w / (K[r] @ br + g)
                err = np.abs(ar - a[r]).sum((1, 2)) / (np.abs(a[r]).sum((1, 2)) + dtype(1e-10))
                a[r], b[r] = ar, br
                run[r[err <= tol]] = False
            T1 = a * K * b.swapaxes(1, 2)
            change = np.abs(T1 - T0).sum((1, 2)) / (np.abs(T0).sum((1, 2)) + dtype(1e-10))
            T[idx] = T1
            live[idx[change <= tol]] = False
        return ((c - 2 * cs @ T @ ct.swapaxes(1, 2)) * T).sum((1, 2)).astype(np.float64)


# ---------------------------------------------------------------------------------------------
# helpers


def collapsed(ref, safe):
    """Reference value below TINY (or NaN) while Safe's is above."""
    return ~(ref >= TINY) & (safe > TINY)


def onset(s, bad):
    """(smallest s with bad, number of grid points above it that are not bad) or (None, 0)."""
    i = np.flatnonzero(bad)
    if i.size == 0:
        return None, 0
    return s[i[0]], int((~bad[i[0]:]).sum())


def fmt_onset(o):
    s, holes = o
    if s is None:
        return "none"
    return f"{s:.3f}" + (f" ({holes} above ok)" if holes else "")


def best_threshold(x, y):
    """Threshold t maximising the accuracy of 'x > t predicts y'; returns (t, accuracy)."""
    o = np.argsort(x, kind="stable")
    xs, ys = x[o], y[o]
    missed = np.r_[0, np.cumsum(ys)]               # collapsed at or below the cut
    false = np.r_[np.cumsum((~ys)[::-1])[::-1], 0]  # not collapsed above the cut
    err = missed + false
    i = int(np.argmin(err))
    t = -np.inf if i == 0 else (np.inf if i == len(xs) else 0.5 * (xs[i - 1] + xs[i]))
    return t, 1 - err[i] / len(x)


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(v) for v in r) + " |" for r in rows]
    return out


# ---------------------------------------------------------------------------------------------
# the experiments


FAMILIES = {
    # from 0.605: two squares of side 0.6 have GW 0, which batch-wide runs can find (a plan
    # between two squares starts on a saddle, the uniform plan being stationary)
    "A: square 0.6 vs square s": (np.round(np.arange(0.605, 10.0 + 1e-9, 0.005), 4),
                                  lambda s: (square(np.full_like(s, 0.6)), square(s))),
    "B: square s vs line 0.8 s": (np.round(np.arange(0.05, 10.0 + 1e-9, 0.005), 4),
                                  lambda s: (square(s), line(0.8 * s))),
}


def onset_scans(gwot, out):
    out += ["## 1. Onset scans", "",
            "Smallest s on the grid (step 0.005) where Reference collapses; `(k above ok)` counts grid points",
            "above the onset that do not collapse. L0mean / beta: the mean of the starting node cost L0 over",
            "T0 = p q^T, divided by beta, at the onset. pp = per-problem stopping (as alone), bw = batch-wide",
            "with the whole scan as one batch.", ""]
    rows = []
    for name, (s, make) in FAMILIES.items():
        cs, ct = make(s)
        L0m = (initial_cost(cs, ct)).mean((1, 2))
        for beta in BETAS:
            cells = [name[:1], beta]
            safe64 = gw(gwot, cs, ct, beta, "safe", np.float64)
            bad = {}
            for dt, tag in ((np.float64, "f64"), (np.float32, "f32")):
                safe = safe64 if dt is np.float64 else gw(gwot, cs, ct, beta, "safe", dt)
                bad[tag] = collapsed(gw(gwot, cs, ct, beta, "reference", dt), safe)
                bad[tag + " bw"] = collapsed(gw(gwot, cs, ct, beta, "reference", dt, "batch_wide"), safe)
            o = onset(s, bad["f64"])
            # alone, batch-wide and per-problem stopping coincide: check around the onset
            if o[0] is not None:
                j = int(np.flatnonzero(s == o[0])[0])
                win = range(max(j - 3, 0), min(j + 4, len(s)))
                alone = [collapsed(gw(gwot, cs[k:k + 1], ct[k:k + 1], beta, "reference", np.float64, "batch_wide"),
                                   safe64[k:k + 1])[0] for k in win]
                assert alone == [bool(bad["f64"][k]) for k in win], "alone: batch-wide != per-problem"
            cells += [fmt_onset(o), fmt_onset(onset(s, bad["f32"])), fmt_onset(onset(s, bad["f64 bw"])),
                      fmt_onset(onset(s, bad["f32 bw"])),
                      "-" if o[0] is None else f"{o[0] / math.sqrt(beta):.3f}",
                      "-" if o[0] is None else f"{L0m[s == o[0]][0] / beta:.1f}"]
            rows.append(cells)
    out += table(["family", "beta", "onset s f64 pp", "f32 pp", "f64 bw", "f32 bw", "s / sqrt(beta)",
                  "L0mean / beta"], rows)
    out += [""]


def random_pairs(gwot, args, out):
    rng = np.random.default_rng(args.seed)
    rec = {k: [] for k in ("beta", "rho", "safe", "ref", "ref32", "bw", "safe32", "L0min", "L0max", "L0mean",
                           "dmax")}
    for beta in BETAS:
        for rho in RHOS:
            R = rho * math.sqrt(beta)
            cs, ct = random_graphs(rng, args.pairs, R), random_graphs(rng, args.pairs, R)
            L0 = initial_cost(cs, ct) / beta
            rec["beta"].append(np.full(args.pairs, beta))
            rec["rho"].append(np.full(args.pairs, rho))
            rec["safe"].append(gw(gwot, cs, ct, beta, "safe", np.float64))
            rec["ref"].append(gw(gwot, cs, ct, beta, "reference", np.float64))
            rec["safe32"].append(gw(gwot, cs, ct, beta, "safe", np.float32))
            rec["ref32"].append(gw(gwot, cs, ct, beta, "reference", np.float32))
            rec["bw"].append(gw_batch_wide(gwot, cs, ct, beta, np.float64, args.batch))
            rec["L0min"].append(L0.min((1, 2)))
            rec["L0max"].append(L0.max((1, 2)))
            rec["L0mean"].append(L0.mean((1, 2)))
            rec["dmax"].append(np.maximum(cs.max((1, 2)), ct.max((1, 2))) / math.sqrt(beta))
    d = {k: np.concatenate(v) for k, v in rec.items()}
    keep = d["safe"] > TINY
    skipped = int((~keep).sum())
    d = {k: v[keep] for k, v in d.items()}
    y = collapsed(d["ref"], d["safe"])
    y32 = collapsed(d["ref32"], d["safe32"])
    ybw = collapsed(d["bw"], d["safe"])
    ratio = d["ref"] / d["safe"]
    middle = int(((ratio >= TINY / d["safe"]) & (ratio < 1e-3)).sum())

    out += ["## 2. Random 4-node graphs", "",
            f"{args.pairs} pairs per (beta, R), positions uniform in [-R, R]^2, R = rho sqrt(beta), seed {args.seed}.",
            "Collapsed share in float64, per-problem stopping. "
            f"Pairs with a Safe value <= {TINY:g} (left out): {skipped}.",
            f"Reference values between {TINY:g} and 1e-3 x Safe: {middle} of {len(y)}.", ""]
    rows = []
    for rho in RHOS:
        r = [rho]
        for beta in BETAS:
            m = (d["rho"] == rho) & (d["beta"] == beta)
            r.append(f"{y[m].mean():.3f}")
        rows.append(r)
    out += table(["rho = R / sqrt(beta)"] + [f"beta {b:g}" for b in BETAS], rows)
    out += ["", f"float32 differs from float64 on {int((y != y32).sum())} of {len(y)} pairs; batch-wide stopping "
            f"(chunks of {args.batch} pairs of one (beta, R)) on {int((y != ybw).sum())} "
            f"({int((ybw & ~y).sum())} collapse only batch-wide).", ""]

    # share against two characteristic quantities, all beta pooled
    for key, label, edges in (("L0mean", "L0mean / beta", [0, 20, 24, 26, 28, 30, 32, 34, 36, 38, 40, 44, 50, 60, 1e9]),
                              ("dmax", "largest distance / sqrt(beta)", [0, 8, 10, 11, 12, 13, 14, 15, 16, 18, 20, 1e9])):
        rows = []
        for lo, hi in zip(edges[:-1], edges[1:]):
            m = (d[key] >= lo) & (d[key] < hi)
            if m.any():
                rows.append([f"[{lo:g}, {hi:g})" if hi < 1e9 else f">= {lo:g}", int(m.sum()), f"{y[m].mean():.3f}"])
        out += table([label, "pairs", "collapsed share"], rows) + [""]

    # criteria
    crit = [("spread (L0max - L0min) / beta; a priori ln(1e10)", d["L0max"] - d["L0min"], math.log(1e10)),
            ("L0min / beta; a priori exp(-t) / 16 = 1e-10", d["L0min"], math.log(1e10 / 16)),
            ("L0mean / beta (cost of the starting plan p q^T)", d["L0mean"], None),
            ("largest distance / sqrt(beta)", d["dmax"], None),
            ("Safe GW value / beta", d["safe"] / d["beta"], None)]
    rows = []
    for name, x, t0 in crit:
        t, acc = best_threshold(x, y)
        prior = "-" if t0 is None else f"{t0:.2f}: {np.mean((x > t0) == y):.3f}"
        rows.append([name, prior, f"{t:.2f}", f"{acc:.3f}", f"{np.mean((x > t) == y32):.3f}",
                     f"{np.mean((x > t) == ybw):.3f}"])
    out += ["## 3. Criteria", "",
            "'x > t predicts collapse', on all random pairs above (every beta pooled; "
            f"{y.mean():.3f} of them collapse).",
            "Accuracy = share of pairs classified right. The best threshold t is fitted on the float64",
            "per-problem labels and then applied to the float32 and batch-wide labels.", ""]
    out += table(["criterion x", "a-priori t: accuracy", "best t", "accuracy f64", "f32", "f64 bw"], rows)

    # underflow of the starting kernel among collapsed pairs
    out += ["", "Starting kernel exp(-L0 / beta) of the collapsed pairs: share with some entry below the",
            "smallest normal number (L0max / beta > 708.4 in float64, > 87.3 in float32), and with all",
            "entries below it; the last column counts only the collapsed pairs with L0mean / beta < 40.", ""]
    rows = []
    near = d["L0mean"] < 40
    for tag, yy, lim in (("float64", y, -math.log(np.finfo(np.float64).tiny)),
                         ("float32", y32, -math.log(np.finfo(np.float32).tiny))):
        rows.append([tag, int(yy.sum()), f"{np.mean(d['L0max'][yy] > lim):.3f}",
                     f"{np.mean(d['L0min'][yy] > lim):.3f}",
                     f"{np.mean(d['L0max'][yy & near] > lim):.3f} of {int((yy & near).sum())}"])
    out += table(["dtype", "collapsed pairs", "some entry underflows", "all entries underflow",
                  "some entry, L0mean / beta < 40"], rows) + [""]


def guard_check(gwot, out):
    beta = 0.1
    out += ["## 4. Guard or underflow", "",
            f"NumPy model of the reference (per-problem stopping), beta = {beta}, onset s on the family grids",
            "with the division guard 1e-10 replaced. The first row is gwot itself.", ""]
    rows = []
    for dt, tag in ((np.float64, "f64"), (np.float32, "f32")):
        for guard in ("gwot", 1e-10, 1e-15, 1e-20, 0.0):
            r = [tag, guard if guard == "gwot" else f"{guard:g}"]
            for name, (s, make) in FAMILIES.items():
                cs, ct = make(s)
                safe = gw(gwot, cs, ct, beta, "safe", dt)
                ref = (gw(gwot, cs, ct, beta, "reference", dt) if guard == "gwot"
                       else reference_model(cs, ct, beta, guard, dt))
                o = onset(s, collapsed(ref, safe))
                L0m = initial_cost(cs, ct).mean((1, 2)) / beta
                r += [fmt_onset(o), "-" if o[0] is None else f"{L0m[s == o[0]][0]:.1f}"]
            rows.append(r)
    out += table(["dtype", "guard", "A: onset s", "A: L0mean / beta", "B: onset s", "B: L0mean / beta"], rows)
    out += [""]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/release", help="build folder holding libgwot/python/gwot")
    ap.add_argument("--pairs", type=int, default=2000, help="random pairs per (beta, R)")
    ap.add_argument("--batch", type=int, default=256, help="pairs per call in the batch-wide runs")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", help="also write the Markdown tables to this file")
    args = ap.parse_args()
    pkg = os.path.join(args.build, "libgwot", "python")
    if not os.path.isdir(os.path.join(pkg, "gwot")):
        sys.exit(f"batched_collapse.py: {pkg}/gwot not found; build the Python module first")
    sys.path.insert(0, os.path.abspath(pkg))
    import gwot

    t0 = time.perf_counter()
    command = " ".join(["bench/batched_collapse.py"] + sys.argv[1:])
    out = [f"Reference-numerics collapse (gwot {gwot.__version__}): `{command}`", ""]
    onset_scans(gwot, out)
    random_pairs(gwot, args, out)
    guard_check(gwot, out)
    out.append(f"({time.perf_counter() - t0:.0f} s)")
    text = "\n".join(out)
    print(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
