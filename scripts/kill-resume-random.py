#!/usr/bin/python3
"""SIGKILL at random points, then resume: for train, pretrain, finetune (each resumed with
--resume) and evaluate (run again with --force), the finished outputs must be byte-identical to
an uninterrupted run with the same seed: metrics.csv without its wall-clock columns (*_s),
every file of models/, the blobs of the newest checkpoint (its JSON ones without their *_s
keys: loop.json keeps the wall-clock elapsed_s), and evaluate's reports. Also checks
that no temporary file is left behind. Results for docs/reliability.md ("Faults in runs").

    /usr/bin/python3 scripts/kill-resume-random.py --app build/release/spd_app/spd_app \\
        [--kills 10] [--seed 1] [--work DIR] [--markdown FILE] [COMMAND ...]

COMMAND: train, pretrain, finetune, evaluate (default: all). Each kill point is drawn uniformly
over the uninterrupted run's measured wall time, so some land before the first checkpoint
(resume then starts over), most between checkpoints, some after the last one.
"""
import argparse
import csv
import io
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SMALL = ["run.threads=1", "qmix.rnn_hidden_dim=16", "qmix.mixing_embed_dim=8", "qmix.hypernet_embed=16",
         "qmix.batch_size=4", "qmix.buffer_size=50", "run.test_nepisode=2", "run.test_interval=2000",
         "run.log_interval=1000", "run.checkpoint_interval=1000"]


def commands(pre):
    """name -> (argv without the output location, how to pass the location, how to finish)."""
    return {
        "train": (["train", "--env", "mpe_tag", "run.t_max=12000"] + SMALL, "run-dir", "resume"),
        "pretrain": (["pretrain", "--env", "mpe_tag", "--algo", "spd", "--skills", "3", "run.t_max=8000",
                      "url.t_start=1000", "url.gw_numerics=reference"] + SMALL, "run-dir", "resume"),
        "finetune": (["finetune", "--env", "mpe_tag", "--from", str(pre), "run.t_max=8000",
                      "finetune.judge_t=3000"] + SMALL, "run-dir", "resume"),
        "evaluate": (["evaluate", str(pre), "--episodes", "5", "--dsr-steps", "50", "--dsp-repeats", "5",
                      "--seed", "1", "--threads", "1"], "out", "force"),
    }


def located(argv, how, where):
    if how == "run-dir":
        return argv[:1] + ["--run-dir", str(where)] + argv[1:]
    return argv + ["--out", str(where / "report.md"), "--json", str(where / "report.json")]


def run(app, argv, log, kill_after=None):
    """Runs app; with kill_after (seconds), SIGKILLs its process group then. Returns the status."""
    with open(log, "ab") as out:
        p = subprocess.Popen([app] + argv, stdout=out, stderr=out, start_new_session=True)
        if kill_after is None:
            return p.wait()
        try:
            return p.wait(timeout=kill_after)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            return -signal.SIGKILL


def without_timing(path):
    rows = list(csv.reader(io.StringIO(path.read_text())))
    if not rows:
        return rows
    keep = [i for i, name in enumerate(rows[0]) if not name.endswith("_s")]
    return [[r[i] for i in keep if i < len(r)] for r in rows]


def newest_checkpoint(run_dir):
    steps = sorted((int(p.name[5:]), p) for p in (run_dir / "checkpoints").glob("step_*") if p.name[5:].isdigit())
    return steps[-1][1] if steps else None


def differences(a, b, how):
    """What differs between the outputs of a and b (empty: identical)."""
    out = []
    if how == "out":
        for f in ("report.md", "report.json"):
            if not (b / f).exists() or (a / f).read_bytes() != (b / f).read_bytes():
                out.append(f)
        return out
    if without_timing(a / "metrics.csv") != without_timing(b / "metrics.csv"):
        out.append("metrics.csv")
    for d in ("models",):
        for f in sorted((a / d).glob("*")) if (a / d).exists() else []:
            g = b / d / f.name
            if not g.exists() or g.read_bytes() != f.read_bytes():
                out.append(f"{d}/{f.name}")
    ca, cb = newest_checkpoint(a), newest_checkpoint(b)
    if ca is None or cb is None or ca.name != cb.name:
        out.append("newest checkpoint")
    else:
        for f in sorted(ca.iterdir()):
            # MANIFEST holds the blobs' checksums, and loop.json the wall-clock elapsed_s beside
            # the counters: compared without the *_s keys instead (as metrics.csv).
            if f.name == "MANIFEST":
                continue
            if f.name.endswith(".json"):
                same = without_timing_keys(f) == without_timing_keys(cb / f.name)
            else:
                same = (cb / f.name).read_bytes() == f.read_bytes()
            if not same:
                out.append(f"checkpoints/{ca.name}/{f.name}")
    return out


def without_timing_keys(path):
    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if not k.endswith("_s")}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x
    return strip(json.loads(path.read_text()))


def leftovers(where):
    return [str(p.relative_to(where)) for p in where.rglob("*") if p.name.startswith((".tmp-", ".old-"))
            or ".tmp-" in p.name]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--app", required=True)
    ap.add_argument("--kills", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--work")
    ap.add_argument("--markdown")
    ap.add_argument("names", nargs="*")
    args = ap.parse_args()
    app = str(Path(args.app).resolve())
    work = Path(args.work or tempfile.mkdtemp(prefix="kill_resume_"))
    work.mkdir(parents=True, exist_ok=True)
    rng = random.Random(args.seed)
    pre = work / "from_pretrain"
    if not pre.exists():
        if run(app, ["pretrain", "--env", "mpe_tag", "--algo", "diayn", "--skills", "2", "--run-dir", str(pre),
                     "run.t_max=2000", "url.t_start=500"] + SMALL, work / "from_pretrain.log") != 0:
            sys.exit("the pretraining run that finetune and evaluate start from failed")
    specs = commands(pre)
    names = args.names or list(specs)
    lines = [f"| command | kills | killed before the first checkpoint | killed after | identical after resume | leftovers |",
             "|---|---:|---:|---:|---:|---|"]
    failed = False
    for name in names:
        argv, how, finish = specs[name]
        ref = work / f"{name}_ref"
        shutil.rmtree(ref, ignore_errors=True)
        if how == "out":
            ref.mkdir()
        t0 = time.monotonic()
        if run(app, located(argv, how, ref), work / f"{name}_ref.log") != 0:
            sys.exit(f"{name}: the uninterrupted run failed (see {work / (name + '_ref.log')})")
        wall = time.monotonic() - t0
        early = late = same = 0
        left = []
        for k in range(args.kills):
            at = rng.uniform(0.05, 1.0) * wall
            d = work / f"{name}_kill{k}"
            shutil.rmtree(d, ignore_errors=True)
            if how == "out":
                d.mkdir()
            log = work / f"{name}_kill{k}.log"
            status = run(app, located(argv, how, d), log, kill_after=at)
            if how == "run-dir":
                if newest_checkpoint(d) is None:
                    early += 1
                else:
                    late += 1
                if status != 0 and not (d / "config.toml").exists():
                    # killed before the run directory was written: a user starts it again
                    shutil.rmtree(d, ignore_errors=True)
                    status = run(app, located(argv, how, d), log)
                elif status != 0:  # killed (or finished just as the kill came: nothing to resume)
                    status = run(app, [argv[0], "--resume", "--run-dir", str(d)], log)
            else:
                late += 1
                status = run(app, located(argv, how, d) + ["--force"], log)
            diff = differences(ref, d, how) if status == 0 else [f"exit status {status}"]
            left += leftovers(d)
            if diff:
                failed = True
                print(f"{name} kill {k} at {at:.2f} s: differs: {', '.join(diff)} (log {log})")
            else:
                same += 1
        if how == "out":
            early = late = "n/a (no checkpoints: run again with --force)"
        lines.append(f"| {name} | {args.kills} | {early} | {late} | {same} | {', '.join(left) or 'none'} |")
        print(lines[-1], flush=True)
    print("\n".join(lines))
    if args.markdown:
        with open(args.markdown, "a") as f:
            f.write("\n".join(lines) + "\n")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
