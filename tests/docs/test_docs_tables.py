"""The result tables of docs/results.md, recomputed from the committed data under docs/results/.

Each test finds one table of docs/results.md by its header line (not by line number), recomputes
every cell it can from the CSV / JSON files the page cites, and checks that the printed number
matches to the precision it is printed with (half a unit of its last digit). A failure names
the page, the table, the row, the column, the printed cell and what the data give.

Not checked: columns that quote the paper (the "paper" column of the reference-pipeline Table 1)
and free text. Needs the standard library, numpy and pytest; nothing of gwot or spd_app has to
be built (ctest: docs_tables).
"""

import csv
import json
import re
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "results.md"
DOC_NAME = "docs/results.md"
DATA = ROOT / "docs" / "results"


# --- the page ----------------------------------------------------------------------------------

def _cells(line):
    line = line.strip()
    if not (line.startswith("|") and line.endswith("|")):
        return None
    return [c.strip() for c in line[1:-1].split("|")]


def doc_table(header):
    """The rows (lists of cells) of the one table of the page whose header line is `header`.

    Header cells are compared after stripping, so spacing does not matter; the table must be
    found exactly once, and every row must have as many cells as the header.
    """
    want = _cells(header)
    lines = DOC.read_text(encoding="utf-8").splitlines()
    found = [i for i, line in enumerate(lines) if _cells(line) == want]
    assert len(found) == 1, (
        f"{DOC_NAME}: expected exactly one table with the header line\n  {header}\n"
        f"found {len(found)} (was the header edited? then update tests/docs/test_docs_tables.py)")
    i = found[0]
    assert i + 1 < len(lines) and re.fullmatch(r"\|(\s*:?-+:?\s*\|)+", lines[i + 1].strip()), (
        f"{DOC_NAME}: the header line {header!r} is not followed by a separator line")
    rows = []
    for line in lines[i + 2:]:
        cells = _cells(line)
        if cells is None:
            break
        assert len(cells) == len(want), (
            f"{DOC_NAME}, table with header {header!r}: row {line!r} has {len(cells)} cells, "
            f"the header {len(want)}")
        rows.append(cells)
    assert rows, f"{DOC_NAME}, table with header {header!r}: no rows"
    return want, rows


# A number as printed: a minus sign counts only at the start of a number, not between two
# numbers of a range ("0.000-0.010", "44-50 -> 124-134").
NUMBER = re.compile(r"(?:(?<![\w.])-)?\d+(?:\.\d+)?")


def _matches(token, value):
    decimals = len(token.split(".")[1]) if "." in token else 0
    return abs(float(token) - value) <= 0.5 * 10.0 ** -decimals * (1 + 1e-9) + 1e-12


def stat(values, scale=1.0):
    """[mean, population std] of several runs, [value] of one (the tables print one number
    for a single run)."""
    v = np.asarray(values, dtype=float) * scale
    return [float(v.mean()), float(v.std())] if v.size > 1 else [float(v[0])]


class Table:
    """One table of the page and the mismatches found in it."""

    def __init__(self, title, header, key_columns=1):
        self.title = title
        self.header = header
        self.key_columns = key_columns  # the leading cells that name a row in messages
        self.columns, self.rows = doc_table(header)
        self.errors = []

    def cell(self, row, column):
        return row[self.columns.index(column)]

    def numbers(self, row, column, expected, source):
        """The numbers printed in the cell, in order, against `expected`."""
        printed = self.cell(row, column)
        tokens = NUMBER.findall(printed)
        if len(tokens) != len(expected) or not all(map(_matches, tokens, expected)):
            self.error(row, column, printed, ", ".join(f"{v:.6g}" for v in expected), source)

    def text(self, row, column, expected, source):
        printed = self.cell(row, column)
        if printed != expected:
            self.error(row, column, printed, repr(expected), source)

    def error(self, row, column, printed, expected, source):
        name = " / ".join(row[:self.key_columns])
        self.errors.append(f"row {name!r}, column {column!r}: printed {printed!r}, "
                           f"the data give {expected} ({source})")

    def same_rows(self, keys, expected_keys):
        if list(keys) != list(expected_keys):
            self.errors.append(f"rows {list(keys)}, expected {list(expected_keys)}")

    def check(self):
        if self.errors:
            pytest.fail(f"{DOC_NAME}, table {self.title!r} (header {self.header!r}):\n  "
                        + "\n  ".join(self.errors), pytrace=False)


# --- the data ----------------------------------------------------------------------------------

def read_csv(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def read_json(rel):
    with open(DATA / rel, encoding="utf-8") as f:
        return json.load(f)


def runs_of(rel, algorithm=None, label=None):
    """The runs of a `spd_app evaluate --json` report, by algorithm and label, in seed order."""
    runs = [r for r in read_json(rel)["runs"]
            if (algorithm is None or r["algorithm"] == algorithm)
            and (label is None or r.get("label", "") == label)]
    assert runs, f"{rel}: no run with algorithm {algorithm!r} and label {label!r}"
    return sorted(runs, key=lambda r: r["seed"])


def values(runs, key):
    return [r[key] for r in runs]


def safe_d_sp(run):
    # Reports made with --gw-numerics reference carry both d_sp; a Safe report's d_sp is Safe.
    return run.get("d_sp_numerics_safe", run["d_sp"])


def seed_files(directory, stem, sep="_s"):
    """{seed: path} of DIRECTORY/<stem><sep><seed>.csv, in seed order."""
    out = {}
    for path in directory.glob(f"{stem}{sep}*.csv"):
        m = re.fullmatch(re.escape(stem + sep) + r"(\d+)\.csv", path.name)
        if m:
            out[int(m.group(1))] = path
    assert out, f"no {directory.relative_to(ROOT)}/{stem}{sep}<seed>.csv"
    return dict(sorted(out.items()))


# --- QMIX on the downstream task -----------------------------------------------------------------

def test_qmix_downstream_table():
    t = Table("QMIX learns the downstream predator-prey task",
              "| seed | greedy test return at 200k (mean +- std over 32 episodes) "
              "| uniformly random policy (32 episodes) | wall time |")
    files = seed_files(DATA / "qmix_mpe_downstream", "seed", sep="")
    t.same_rows([r[0] for r in t.rows], [str(s) for s in files])
    for row in t.rows:
        path = files.get(int(row[0]))
        if path is None:
            continue
        src = str(path.relative_to(ROOT))
        last = read_csv(path)[-1]
        if int(last["step"]) != 200000:
            t.errors.append(f"row {row[0]!r}: {src} ends at step {last['step']}, not 200000")
        t.numbers(row, "greedy test return at 200k (mean +- std over 32 episodes)",
                  [float(last["test_return_mean"]), float(last["test_return_std"])], src)
        t.numbers(row, "uniformly random policy (32 episodes)", [float(last["random_return"])], src)
        t.numbers(row, "wall time", [float(last["elapsed_s"])], src)
    t.check()


# --- Table 1 and Fig. 2 on MPE -------------------------------------------------------------------

METHODS = {"SPD": "spd", "DIAYN": "diayn", "WURL": "wurl"}

# The report field behind each MPE table column that prints one (the tables word some columns
# differently); collapsed pairs are printed in per cent.
REPORT_FIELDS = {
    "DSR": "dsr", "DSR (reference score)": "dsr",
    "held-out accuracy": "heldout_accuracy", "held-out accuracy (ours)": "heldout_accuracy",
    "d_sp": "d_sp",
    "d_sp (reference numerics)": "d_sp_numerics_reference",
    "d_sp (Safe, same draws)": "d_sp_numerics_safe",
    "collapsed pairs": "collapsed_share",
    "mean node distance": "mean_edge",
    "scale-free d_sp": "d_sp_scale_free",
}


def report_value(run, column):
    value = run[REPORT_FIELDS[column]]
    return 100.0 * value if column == "collapsed pairs" else value


def report_columns(t):
    """The columns of t that REPORT_FIELDS knows, in the table's order."""
    return [c for c in t.columns if c in REPORT_FIELDS]


def _method_table(t, report):
    """Rows SPD / DIAYN / WURL of `report`: every column of report_columns(t), then
    'normalised d_sp' (each run's d_sp over the largest method mean) when present."""
    t.same_rows([r[0] for r in t.rows], list(METHODS))
    runs = {name: runs_of(report, algorithm=alg) for name, alg in METHODS.items()}
    ref = max(np.mean(values(r, "d_sp")) for r in runs.values())
    src = f"docs/results/{report}"
    for row in t.rows:
        if row[0] not in runs:
            continue
        rs = runs[row[0]]
        for column in report_columns(t):
            t.numbers(row, column, stat([report_value(r, column) for r in rs]), src)
        if "normalised d_sp" in t.columns:
            t.numbers(row, "normalised d_sp", stat([r["d_sp"] / ref for r in rs]),
                      f"{src}, divided by the largest method mean {ref:.4g}")


def test_table1_reduced_budget():
    t = Table("SPD vs DIAYN vs WURL, Table 1 at a reduced budget (Safe numerics)",
              "| method | DSR (reference score) | held-out accuracy (ours) | d_sp | normalised d_sp "
              "| mean node distance | scale-free d_sp |")
    _method_table(t, "spd_mpe/table1.json")
    t.check()


def test_table1_reference_pipeline():
    t = Table("Table 1 as the reference computes them",
              "| method | DSR | held-out accuracy | d_sp (reference numerics) | normalised d_sp | paper "
              "| d_sp (Safe, same draws) | collapsed pairs | mean node distance | scale-free d_sp |")
    _method_table(t, "spd_mpe_ref/table1.json")
    t.check()


def test_scale_invariant_table():
    t = Table("Scale-invariant SPD against DIAYN and WURL",
              "| method | DSR | scale-free d_sp | mean node distance | d_sp (Safe) "
              "| d_sp (reference numerics) | collapsed pairs |")
    sources = {
        "SPD, scale-invariant reward": ("spd_mpe_ref/scale_invariant.json", "spd", "scale_invariant"),
        "SPD, reference pipeline": ("spd_mpe_ref/table1.json", "spd", None),
        "SPD, Safe (section above)": ("spd_mpe/table1.json", "spd", None),
        "DIAYN": ("spd_mpe_ref/table1.json", "diayn", None),
        "WURL": ("spd_mpe_ref/table1.json", "wurl", None),
    }
    t.same_rows([r[0] for r in t.rows], list(sources))
    for row in t.rows:
        if row[0] not in sources:
            continue
        report, alg, label = sources[row[0]]
        rs = runs_of(report, algorithm=alg, label=label)
        src = f"docs/results/{report}"
        t.numbers(row, "DSR", stat(values(rs, "dsr")), src)
        t.numbers(row, "scale-free d_sp", stat(values(rs, "d_sp_scale_free")), src)
        t.numbers(row, "mean node distance", stat(values(rs, "mean_edge")), src)
        t.numbers(row, "d_sp (Safe)", stat([safe_d_sp(r) for r in rs]), src)
        if "d_sp_numerics_reference" in rs[0]:
            t.numbers(row, "d_sp (reference numerics)", stat(values(rs, "d_sp_numerics_reference")), src)
            t.numbers(row, "collapsed pairs", stat(values(rs, "collapsed_share"), 100.0), src)
        else:  # a Safe-only report: no reference d_sp to print
            t.text(row, "d_sp (reference numerics)", "", src)
            t.text(row, "collapsed pairs", "", src)
    t.check()


# First words of each ablation row -> the run label `spd_app evaluate` gave it.
ABLATIONS = [("SPD, beta_r 1", ""), ("beta_r 0.1", "beta_0.1"), ("beta_r 10", "beta_10"),
             ("sparse return", "sparse"), ("no matching", "no_match"),
             ("sub-optimal matching", "suboptimal_25")]


def _ablation_label(first_cell):
    for prefix, label in ABLATIONS:
        if first_cell.startswith(prefix):
            return label
    return None


def test_fig2_ablations_safe():
    t = Table("Fig. 2: ablations of SPD (Safe numerics)",
              "| run (seed 1) | DSR | held-out accuracy | d_sp | mean node distance | scale-free d_sp |")
    t.same_rows([_ablation_label(r[0]) for r in t.rows], [label for _, label in ABLATIONS])
    report = "spd_mpe/ablations.json"
    for row in t.rows:
        label = _ablation_label(row[0])
        if label is None:
            continue
        rs = runs_of(report, label=label)
        src = f"docs/results/{report}"
        for column in report_columns(t):
            t.numbers(row, column, stat([report_value(r, column) for r in rs]), src)
    t.check()


def test_fig2_ablations_reference_pipeline():
    t = Table("Fig. 2 under the reference pipeline",
              "| run | seeds | DSR | d_sp (reference numerics) | per seed | d_sp (Safe, same draws) "
              "| collapsed pairs | mean node distance | scale-free d_sp |")
    t.same_rows([_ablation_label(r[0]) for r in t.rows], [label for _, label in ABLATIONS])
    reports = ["spd_mpe_ref/ablations.json", "spd_mpe_ref/ablations_s2.json",
               "spd_mpe_ref/ablations_s3a.json", "spd_mpe_ref/ablations_s3b.json"]
    for row in t.rows:
        label = _ablation_label(row[0])
        if label is None:
            continue
        if label == "":  # the main runs are the reference-pipeline Table 1 runs
            used = ["spd_mpe_ref/table1.json"]
            rs = runs_of(used[0], algorithm="spd")
        else:
            rs, used = [], []
            for rep in reports:
                found = [r for r in read_json(rep)["runs"] if r.get("label") == label]
                if found:
                    rs += found
                    used.append(rep)
            rs.sort(key=lambda r: r["seed"])
            assert rs, f"no run labelled {label!r} in {reports}"
        src = ", ".join(f"docs/results/{u}" for u in used)
        t.text(row, "seeds", ", ".join(str(r["seed"]) for r in rs), src)
        t.numbers(row, "DSR", stat(values(rs, "dsr")), src)
        t.numbers(row, "d_sp (reference numerics)", stat(values(rs, "d_sp_numerics_reference")), src)
        t.numbers(row, "per seed", values(rs, "d_sp_numerics_reference"), src)
        t.numbers(row, "d_sp (Safe, same draws)", stat(values(rs, "d_sp_numerics_safe")), src)
        t.numbers(row, "collapsed pairs", stat(values(rs, "collapsed_share"), 100.0), src)
        t.numbers(row, "mean node distance", stat(values(rs, "mean_edge")), src)
        t.numbers(row, "scale-free d_sp", stat(values(rs, "d_sp_scale_free")), src)
    t.check()


def test_table1_paper_budget():
    t = Table("At the paper's step budget: 4.05M steps",
              "| method | steps | DSR | held-out accuracy | d_sp (reference numerics) "
              "| d_sp (Safe, same draws) | collapsed pairs | mean node distance | scale-free d_sp |",
              key_columns=2)
    # (method, first word of the steps cell) -> (report, algorithm, seed)
    sources = {
        ("SPD", "300k"): ("spd_mpe_ref/table1.json", "spd", 1),
        ("SPD", "1M"): ("spd_mpe_4m/spd_4m_1000k.json", "spd", 1),
        ("SPD", "2.2M"): ("spd_mpe_4m/spd_4m_2200k.json", "spd", 1),
        ("SPD", "4.05M"): ("spd_mpe_4m/spd_4m_final.json", "spd", 1),
        ("DIAYN", "300k"): ("spd_mpe_ref/table1.json", "diayn", 1),
        ("DIAYN", "4.05M"): ("spd_mpe_4m/diayn_4m_final.json", "diayn", 1),
        ("WURL", "300k"): ("spd_mpe_ref/table1.json", "wurl", 1),
        ("WURL", "4.05M"): ("spd_mpe_4m/wurl_4m_final.json", "wurl", 1),
    }
    keys = [(r[0], r[1].split()[0] if r[1] else "") for r in t.rows]
    t.same_rows(keys, list(sources))
    for row, key in zip(t.rows, keys):
        if key not in sources:
            continue
        report, alg, seed = sources[key]
        rs = [r for r in runs_of(report, algorithm=alg) if r["seed"] == seed]
        src = f"docs/results/{report}, seed {seed}"
        assert len(rs) == 1, f"{src}: {len(rs)} runs"
        for column in report_columns(t):
            t.numbers(row, column, [report_value(rs[0], column)], src)
    t.check()


# --- football --------------------------------------------------------------------------------------
# The football tables are what scripts/experiments/finetune_summary.sh, finetune_runs_table.sh
# and finetune_win_marks.sh print from the runs' metrics.csv; the same rules here.

FOOTBALL = DATA / "spd_football"


def _tests(rows):
    return [r for r in rows if r["test_win_rate"] != ""]


def _skill(value):
    return "-" if value in ("", "-1") else value


def _summary(rows):
    """finetune_summary.sh for one run: last test's win rate, mean of the last 5 tests,
    training win rate over the whole run (mean of the rows), last test's return, skill."""
    tests = _tests(rows)
    wins = [float(r["test_win_rate"]) for r in tests]
    train = [float(r["train_win_rate"]) for r in rows if r["train_win_rate"] != ""]
    skill = ""
    for r in tests:
        if r.get("skill", "") != "":
            skill = r["skill"]
    return {"last": wins[-1], "last5": float(np.mean(wins[-5:])),
            "train": float(np.mean(train)) if train else 0.0,
            "return": float(tests[-1]["test_return_mean"]), "skill": _skill(skill)}


def _summary_table(t, expected_keys):
    keys = [(r[0], r[1]) for r in t.rows]
    t.same_rows(keys, expected_keys)
    for row, (task, start) in zip(t.rows, keys):
        files = seed_files(FOOTBALL, f"{task}_{start}")
        runs = [_summary(read_csv(p)) for p in files.values()]
        src = "docs/results/spd_football/" + ", ".join(p.name for p in files.values())
        cols = t.columns
        for column, key in zip(cols[2:6], ("last", "last5", "train", "return")):
            v = np.array([r[key] for r in runs])
            t.numbers(row, column, [v.mean(), v.std()], src)  # "± 0.000" for a single seed too
        t.text(row, cols[6], ", ".join(r["skill"] for r in runs), src)


def test_football_fig3_grid():
    t = Table("Football: Fig. 3 at a reduced budget, final numbers",
              "| task | start | greedy win rate, last test (mean ± std, 3 seeds) "
              "| greedy win rate, mean of the last 5 tests | training win rate, whole run (exploring) "
              "| greedy test return, last test | selected skills |", key_columns=2)
    _summary_table(t, [(task, start) for task in ("half_fixed", "half_random", "full_court", "pc_ok")
                       for start in ("spd", "diayn", "wurl", "scratch")])
    t.check()


def test_football_long15_per_start():
    t = Table("Longer runs on pc_ok, per start",
              "| task | start | greedy win rate, last test (mean ± std over seeds) "
              "| greedy win rate, mean of the last 5 tests | training win rate, whole run (exploring) "
              "| greedy test return, last test | selected skills |", key_columns=2)
    _summary_table(t, [("long15_pc_ok", s) for s in ("spd", "scratch", "spdagent", "untrained")])
    t.check()


LONG15_RUNS = ["long15_pc_ok_" + s for s in ("scratch_s1", "scratch_s2", "scratch_s3", "spd_s1",
                                            "spd_s2", "spd_s3", "spdagent_s1", "untrained_s1")]


def test_football_long15_marks():
    header = ("| run \\ greedy win rate at step | 250000 | 500000 | 750000 | 1000000 | 1250000 "
              "| 1500000 |")
    t = Table("Longer runs on pc_ok, greedy win rate at each mark", header)
    window = 100000  # the tests in the 100k steps ending at each mark
    t.same_rows([r[0] for r in t.rows], LONG15_RUNS)
    for row in t.rows:
        path = FOOTBALL / f"{row[0]}.csv"
        if not path.exists():
            continue
        tests = [(int(r["step"]), float(r["test_win_rate"])) for r in _tests(read_csv(path))]
        for column in t.columns[1:]:
            mark = int(column)
            # a test lands a few steps after its interval boundary: 1000 steps of slack
            w = [v for s, v in tests if mark - window + 1000 < s <= mark + 1000]
            if w:
                t.numbers(row, column, [float(np.mean(w))], f"docs/results/spd_football/{path.name}")
            else:
                t.text(row, column, "-", f"docs/results/spd_football/{path.name}")
    t.check()


def test_football_long15_per_run():
    last = 300000
    t = Table("Longer runs on pc_ok, per run",
              f"| run | selected skill | first step with a greedy win rate >= 0.5 over 4 consecutive "
              f"tests | greedy win rate, last test | greedy win rate, mean of the last 5 tests "
              f"| training win rate, last {last} steps | mean training episode length, last {last} "
              f"steps |")
    t.same_rows([r[0] for r in t.rows], LONG15_RUNS)
    for row in t.rows:
        path = FOOTBALL / f"{row[0]}.csv"
        if not path.exists():
            continue
        src = f"docs/results/spd_football/{path.name}"
        rows = read_csv(path)
        skill = ""
        for r in rows:
            if r["skill"] != "":
                skill = r["skill"]
        first, wins = "never", []
        for r in rows:
            if r["test_win_rate"] != "":
                wins.append(float(r["test_win_rate"]))
                if first == "never" and len(wins) >= 4 and np.mean(wins[-4:]) >= 0.5:
                    first = r["step"]
        step = [int(r["step"]) for r in rows]
        episode = [int(r["episode"]) for r in rows]
        j = len(rows) - 1
        while j > 0 and step[j - 1] >= step[-1] - last:
            j -= 1
        won = n = 0.0
        for i in range(j + 1, len(rows)):
            if rows[i]["train_win_rate"] != "":
                won += float(rows[i]["train_win_rate"]) * (episode[i] - episode[i - 1])
                n += episode[i] - episode[i - 1]
        length = (step[-1] - step[j]) / (episode[-1] - episode[j]) if episode[-1] > episode[j] else 0.0
        cols = t.columns
        t.text(row, cols[1], _skill(skill), src)
        t.text(row, cols[2], first, src)
        t.numbers(row, cols[3], [wins[-1]], src)
        t.numbers(row, cols[4], [float(np.mean(wins[-5:]))], src)
        t.numbers(row, cols[5], [won / n if n else 0.0], src)
        t.numbers(row, cols[6], [length], src)
    t.check()


def test_football_long_half_fixed():
    t = Table("Football: longer runs on one task (half_fixed, 400k steps)",
              "| run | greedy win rate, every test (41, step 0 included) "
              "| training win rate (exploring), per 10k steps "
              "| training win rate (exploring), whole run "
              "| mean episode length per 10k steps, first 50k -> last 50k steps |")
    files = {"SPD-initialised": FOOTBALL / "long_half_fixed_spd_s1.csv",
             "QMIX from scratch": FOOTBALL / "long_half_fixed_scratch_s1.csv"}
    keys = [next((k for k in files if r[0].startswith(k)), r[0]) for r in t.rows]
    t.same_rows(keys, list(files))
    for row, key in zip(t.rows, keys):
        if key not in files:
            continue
        path = files[key]
        src = f"docs/results/spd_football/{path.name}"
        rows = read_csv(path)
        cols = t.columns
        tests = [(int(r["step"]), float(r["test_win_rate"])) for r in _tests(rows)]
        if len(tests) != 41:
            t.errors.append(f"row {row[0]!r}: {src} holds {len(tests)} tests, the header says 41")

        if key == "SPD-initialised":  # "(the selection chose skill 0: all ten scored -0.914, a tie)"
            selecting = [r for r in rows if r["selecting"] == "1"]
            scores = [float(selecting[-1][f"z{z}_score"]) for z in range(10)]
            tokens = NUMBER.findall(row[0])
            if not (len(tokens) == 2 and rows[-1]["skill"] == tokens[0]
                    and all(_matches(tokens[1], s) for s in scores)):
                t.error(row, cols[0], row[0], f"skill {rows[-1]['skill']}, last selection scores "
                        + ", ".join(f"{s:.4g}" for s in scores), src)

        # greedy tests: "0", or "0 except one test at W (one goal in N, step S)"
        nonzero = [(s, w) for s, w in tests if w > 0]
        expected = [0.0]
        if len(nonzero) == 1:  # the win rate, the episodes per test (one goal), the step
            expected += [nonzero[0][1], 1.0 / nonzero[0][1], nonzero[0][0]]
        if len(nonzero) > 1 or (len(nonzero) == 1) != ("except one test" in t.cell(row, cols[1])):
            t.error(row, cols[1], t.cell(row, cols[1]), f"tests with a goal: {nonzero}", src)
        else:
            t.numbers(row, cols[1], expected, src)

        # per 10k-step row: "A-B throughout" or "A-B up to Xk, 0 from Yk on"
        train = [(int(r["step"]), float(r["train_win_rate"])) for r in rows if r["train_win_rate"] != ""]
        cell = t.cell(row, cols[2])
        m = re.fullmatch(r"\S+-\S+ up to (\d+)k, 0 from (\d+)k on", cell)
        if m:
            upto, zero_from = int(m.group(1)) * 1000, int(m.group(2)) * 1000
            early = [w for s, w in train if s <= upto + 1000]
            tail = [w for s, w in train if s > zero_from - 1000]
            rest = [w for s, w in train if upto + 1000 < s <= zero_from - 1000]
            if any(tail) or any(rest) or not early or early[-1] == 0:
                t.error(row, cols[2], cell,
                        "rates per row " + ", ".join(f"{s}: {w:.4f}" for s, w in train), src)
            else:
                t.numbers(row, cols[2], [min(early), max(early), upto / 1000, 0, zero_from / 1000], src)
        elif re.fullmatch(r"\S+-\S+ throughout", cell):
            t.numbers(row, cols[2], [min(w for _, w in train), max(w for _, w in train)], src)
        else:
            t.error(row, cols[2], cell, "a cell 'A-B throughout' or 'A-B up to Xk, 0 from Yk on'", src)

        # whole run: wins / episodes, in percent
        won = eps = 0.0
        for i in range(1, len(rows)):
            if rows[i]["train_win_rate"] != "":
                d = int(rows[i]["episode"]) - int(rows[i - 1]["episode"])
                won += float(rows[i]["train_win_rate"]) * d
                eps += d
        t.numbers(row, cols[3], [100.0 * won / eps], src)

        # mean episode length of each 10k-step row (steps / episodes since the previous row):
        # range over the rows of the first 50k steps -> over those that start in the last 50k
        lengths = []
        for i in range(1, len(rows)):
            d = int(rows[i]["episode"]) - int(rows[i - 1]["episode"])
            if d:
                lengths.append((int(rows[i - 1]["step"]), int(rows[i]["step"]),
                                (int(rows[i]["step"]) - int(rows[i - 1]["step"])) / d))
        end = int(rows[-1]["step"])
        first = [v for s0, s1, v in lengths if s1 <= 50000 + 1000]
        final = [v for s0, s1, v in lengths if s0 >= end - 50000]
        t.numbers(row, cols[4], [min(first), max(first), min(final), max(final)], src)
    t.check()
