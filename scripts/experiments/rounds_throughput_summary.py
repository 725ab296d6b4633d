#!/usr/bin/python3
"""Rates and time splits of the runs of rounds_throughput.sh (docs/benchmarks.md).

For each run directory <size>-<schedule> under OUT_DIR: the rows of metrics.csv from the measure
point on (pymarl: 25k steps, paper: 72.5k, once every skill's buffer holds a batch), and from them
steps/s over that window and, per round of Z episodes, the wall time and the seconds in acting
(env + agent), rewards, learning (summed over the skills, i.e. CPU time of the workers) and
communication (rank 0's wall time in exchanges). One CSV line per run.
    rounds_throughput_summary.py OUT_DIR
"""
import csv
import pathlib
import sys

MEASURE_FROM = {"pymarl": 25000, "paper": 72500}
SKILLS = 10


def learning(row):
    """Skills that took updates in the last row's window (a z<k>_loss value): 10 when all learn."""
    return sum(1 for k in range(SKILLS) if row.get(f"z{k}_loss", "") not in ("", "nan"))


def window(rows, start):
    kept = [r for r in rows if float(r["step"]) >= start]
    if len(kept) < 2:
        raise SystemExit(f"fewer than two rows from step {start} on")
    return kept[0], kept[-1]


def main():
    out = pathlib.Path(sys.argv[1])
    w = csv.writer(sys.stdout)
    w.writerow(["run", "from_step", "to_step", "steps_per_s", "round_wall_s", "acting_s", "rewards_s", "learning_s",
                "comm_s", "skills_learning"])
    for d in sorted(p for p in out.iterdir() if (p / "metrics.csv").exists()):
        size = d.name.split("-")[0]
        rows = list(csv.DictReader(open(d / "metrics.csv")))
        a, b = window(rows, MEASURE_FROM[size])
        dt = float(b["elapsed_s"]) - float(a["elapsed_s"])
        rounds = (float(b["episode"]) - float(a["episode"])) / SKILLS
        delta = lambda k: (float(b[k]) - float(a[k])) if k in b and b[k] != "" else 0.0
        w.writerow([d.name, a["step"], b["step"], f"{(float(b['step']) - float(a['step'])) / dt:.1f}",
                    f"{dt / rounds:.3f}", f"{(delta('env_s') + delta('act_s')) / rounds:.3f}",
                    f"{delta('reward_s') / rounds:.3f}", f"{delta('learn_s') / rounds:.3f}",
                    f"{delta('comm_s') / rounds:.4f}", str(learning(b))])


if __name__ == "__main__":
    main()
