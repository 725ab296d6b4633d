#!/usr/bin/python3
"""SPD's pseudo-reward workload, gwot against the same batched algorithm in PyTorch on CPU.

The PyTorch side is the reference algorithm (proximal GW, beta 0.1, 100 outer x 50 inner
iterations, tolerance 1e-3, batch-wide stopping, +1e-10 guards) written as one batched tensor
computation over the K*T*B problems, then one scipy linear_sum_assignment per other skill, as
a user of the reference code would run it without a GPU. Both sides get identical graphs; the
values are checked equal (gwot in its reference-identical mode) and the times are compared
with gwot's reference mode and its default per-problem mode.

    /usr/bin/python3 bench/peers/batched_torch.py --build build/release [--K 9] [--reps 5]
"""
import argparse, json, os, subprocess, sys, tempfile, time

import numpy as np
import torch
from scipy.optimize import linear_sum_assignment

import peer_report


def graphs(rng, count, n=4):
    pos = rng.uniform(-1.0, 1.0, size=(count, n, 2))
    return np.linalg.norm(pos[:, :, None, :] - pos[:, None, :, :], axis=-1)


def torch_rewards(cur, tgt, K, T, B, dtype, beta=0.1, outer=100, inner=50, tol=1e-3):
    n = cur.shape[-1]
    cs = torch.as_tensor(cur, dtype=dtype)[None, :, None].expand(K, T, B, n, n)
    ct = torch.as_tensor(tgt, dtype=dtype).reshape(K, 1, B, n, n).expand(K, T, B, n, n)
    p = torch.full((n, 1), 1.0 / n, dtype=dtype)
    q = torch.full((n, 1), 1.0 / n, dtype=dtype)
    c_st = (cs ** 2) @ p + ((ct ** 2) @ q).transpose(-1, -2)
    trans = p @ q.T * torch.ones(K, T, B, 1, 1, dtype=dtype)
    for _ in range(outer):
        cost = c_st - 2 * cs @ trans @ ct.transpose(-1, -2)
        kernel = torch.exp(-cost / beta) * trans
        a = torch.ones(K, T, B, n, 1, dtype=dtype) / n
        for _ in range(inner):
            b = q / (kernel.transpose(-1, -2) @ a + 1e-10)
            a_new = p / (kernel @ b + 1e-10)
            err = (a_new - a).abs().sum((-1, -2)) / (a.abs().sum((-1, -2)) + 1e-10)
            a = a_new
            if err.max() <= tol:
                break
        new = a * kernel * b.transpose(-1, -2)
        err = (new - trans).abs().sum((-1, -2)) / (trans.abs().sum((-1, -2)) + 1e-10)
        trans = new
        if err.max() <= tol:
            break
    cost = c_st - 2 * cs @ trans @ ct.transpose(-1, -2)
    d = (cost * trans).sum((-1, -2))  # [K, T, B]
    sums = []
    for k in range(K):
        r, c = linear_sum_assignment(d[k].numpy())
        sums.append(d[k].numpy()[r, c].sum())
    return d.numpy(), int(np.argmin(sums)), float(np.min(sums))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build/release")
    ap.add_argument("--K", type=int, default=9)
    ap.add_argument("--T", type=int, default=50)
    ap.add_argument("--B", type=int, default=50)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    ap.add_argument("--markdown", help="append the table to this file")
    args = ap.parse_args()
    torch.set_num_threads(args.threads)
    driver = os.path.join(args.build, "bench", "peers", "gwot_batched_peer")
    if not os.path.exists(driver):
        sys.exit(f"batched_torch.py: {driver} not found; build the release preset first")
    rng = np.random.default_rng(0)
    cur, tgt = graphs(rng, args.T), graphs(rng, args.K * args.B)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for dtype_name, tdtype, ndtype in [("f64", torch.float64, np.float64), ("f32", torch.float32, np.float32)]:
            cpath, tpath, opath = (os.path.join(tmp, f"{x}_{dtype_name}.bin") for x in ("cur", "tgt", "out"))
            cur.astype(ndtype).tofile(cpath)
            tgt.astype(ndtype).tofile(tpath)
            times = []
            for _ in range(args.reps):
                t0 = time.perf_counter()
                d, nearest, dsp = torch_rewards(cur.astype(ndtype), tgt.astype(ndtype), args.K, args.T, args.B, tdtype)
                times.append(time.perf_counter() - t0)
            t_torch = min(times)
            res = {}
            for mode in ("reference", "per_problem"):
                out = subprocess.run([driver, "--current", cpath, "--targets", tpath, "--out", opath, "--T", str(args.T),
                                      "--K", str(args.K), "--B", str(args.B), "--n", "4", "--dtype", dtype_name,
                                      "--mode", mode, "--reps", str(args.reps)], check=True, capture_output=True, text=True)
                info = json.loads(out.stdout)
                vals = np.fromfile(opath, dtype=np.float64).reshape(args.T, args.K, args.B).transpose(1, 0, 2)
                res[mode] = (info, vals)
            ref_info, ref_vals = res["reference"]
            diff = float(np.max(np.abs(ref_vals - d) / np.maximum(1e-6, np.abs(d))))
            agree = ref_info["nearest"] == nearest
            rows.append((dtype_name, t_torch, ref_info["min_s"], res["per_problem"][0]["min_s"], diff, agree,
                         res["per_problem"][0]["flops"] / res["per_problem"][0]["min_s"]))
    head = (f"SPD reward workload: K = {args.K}, T = B = {args.T}/{args.B}, 4-node graphs "
            f"({args.K * args.T * args.B} GW problems), torch {torch.__version__} with {args.threads} threads")
    lines = [head, "",
             "| dtype | PyTorch CPU (s) | gwot reference mode (s) | gwot per-problem (s) | ratio torch / gwot-ref | ratio torch / gwot | max rel. diff (ref mode) | same k* | gwot GFLOP/s |",
             "|---|---|---|---|---|---|---|---|---|"]
    for dt, tt, tr, tp, diff, agree, fl in rows:
        lines.append(f"| {dt} | {tt:.4f} | {tr:.4f} | {tp:.4f} | {tt / tr:.1f}x | {tt / tp:.1f}x | {diff:.2e} | {agree} | {fl / 1e9:.1f} |")
    peer_report.emit(lines, args.markdown)


if __name__ == "__main__":
    main()
