#!/usr/bin/python3
"""Side-by-side peer benchmarks of libgwot against POT and SciPy.

(One driver of about 700 lines on purpose: every peer comparison shares the problem
generation, the binary hand-over to gwot_peer, the timing protocol and the table format, so a
ratio in docs/benchmarks.md is measured the same way whichever section it comes from.)

Each problem is generated once with NumPy from a fixed seed, written as raw little-endian
binary files for the C++ driver gwot_peer (bench/peers/gwot_peer.cpp), and solved by both
sides in the same run of this script:

  sinkhorn  gwot Sinkhorn, Kernel method   vs  ot.sinkhorn(..., method='sinkhorn')
  log       gwot Sinkhorn, Log method      vs  ot.sinkhorn(..., method='sinkhorn_log')
  lsa       gwot::linear_sum_assignment    vs  scipy.optimize.linear_sum_assignment

Both sides run one untimed warm-up and then --reps timed calls; the tables report the
minimum (the driver times the solver call with std::chrono::steady_clock, this script times
the peer call with time.perf_counter; file I/O and problem generation are not timed). Sinkhorn
runs with stopThr = tol = 0 so both sides perform exactly K iterations, and the plans are
compared entry by entry; assignments are compared by total cost. A disagreement or a driver
error is shown in the table and makes the exit status 1.

Run with /usr/bin/python3 (the interpreter that has numpy, scipy and POT):

  /usr/bin/python3 bench/peers/run_peers.py                 # full run (several minutes)
  /usr/bin/python3 bench/peers/run_peers.py --quick         # small sizes only
  /usr/bin/python3 bench/peers/run_peers.py --only lsa --lsa-sizes 1000,2000
  /usr/bin/python3 bench/peers/run_peers.py --markdown /tmp/peers.md
"""

import argparse
import json
import os
import platform
import shlex
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np
import scipy
import scipy.optimize
import ot

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DRIVER_CANDIDATES = [
    os.path.join(REPO, "build", "peers", "bench", "peers", "gwot_peer"),
    os.path.join(REPO, "build", "release", "bench", "peers", "gwot_peer"),
    os.path.join(REPO, "build", "bench", "peers", "gwot_peer"),
]

CASES = ("sinkhorn", "log", "lsa")
LSA_CLASSES = ("uniform", "int", "geometric")

FULL_SINKHORN_SIZES = [250, 500, 1000, 2000, 4000]
QUICK_SINKHORN_SIZES = [250, 500]
FULL_LSA_SIZES = [100, 250, 500, 1000, 2000, 4000]
QUICK_LSA_SIZES = [100, 250]


# ------------------------------------------------------------------------------------------
# Problem generation (fixed seeds: the same problem for every run and for both sides)

def sinkhorn_problem(n, m, seed):
    """Two clouds of 2D Gaussian points; M = squared Euclidean distances / max; uniform a, b."""
    rng = np.random.default_rng([seed, n, m])
    xs = rng.normal(size=(n, 2))
    xt = rng.normal(size=(m, 2)) + np.array([1.0, 0.5])
    M = (xs[:, 0, None] - xt[None, :, 0]) ** 2 + (xs[:, 1, None] - xt[None, :, 1]) ** 2
    M /= M.max()
    a = np.full(n, 1.0 / n)
    b = np.full(m, 1.0 / m)
    return a, b, M


def lsa_problem(kind, n, seed):
    rng = np.random.default_rng([seed, LSA_CLASSES.index(kind), n])
    if kind == "uniform":
        return rng.random((n, n))
    if kind == "int":
        return rng.integers(1, 101, size=(n, n)).astype(np.float64)
    if kind == "geometric":
        p = rng.random((n, 2))
        q = rng.random((n, 2))
        return np.sqrt((p[:, 0, None] - q[None, :, 0]) ** 2 + (p[:, 1, None] - q[None, :, 1]) ** 2)
    raise ValueError(kind)


def write_raw(path, arr, dtype):
    np.ascontiguousarray(arr, dtype=np.dtype(dtype).newbyteorder("<")).tofile(path)


# ------------------------------------------------------------------------------------------
# Timing

def time_python(fn, reps):
    """One untimed warm-up, then reps timed calls; returns (min, median, last result)."""
    result = fn()
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times)), result


def _cpu_stat():
    """(busy, total) jiffies of the whole machine from /proc/stat (None where unavailable)."""
    try:
        with open("/proc/stat") as f:
            vals = [int(x) for x in f.readline().split()[1:]]
    except (OSError, ValueError):
        return None
    total = sum(vals[:8])  # user nice system idle iowait irq softirq steal (guest is in user)
    return total - vals[3] - vals[4], total


def _own_cpu():
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


class LoadMonitor:
    """Measures how busy the machine was with OTHER processes during a timed block: the CPU
    time of the whole machine minus this process and its finished children, as a fraction of
    the machine's capacity. Before the block, waits up to `wait_s` seconds for the machine to
    be at least 90% idle."""

    HZ = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100

    def __init__(self, wait_s):
        self.wait_s = wait_s
        self.other = None

    def __enter__(self):
        deadline = time.time() + self.wait_s
        while time.time() < deadline:
            s0 = _cpu_stat()
            if s0 is None:
                break
            time.sleep(0.5)
            s1 = _cpu_stat()
            if s1[1] > s0[1] and (s1[0] - s0[0]) / (s1[1] - s0[1]) <= 0.10:
                break
        self.s0, self.own0 = _cpu_stat(), _own_cpu()
        return self

    def __exit__(self, *exc):
        s1, own1 = _cpu_stat(), _own_cpu()
        # /proc/stat counts in jiffies (10 ms): below ~0.25 s of machine time the share is noise
        if self.s0 is not None and s1 is not None and s1[1] - self.s0[1] >= 0.25 * self.HZ:
            busy = (s1[0] - self.s0[0]) / self.HZ - (own1 - self.own0)
            self.other = max(0.0, min(1.0, busy / ((s1[1] - self.s0[1]) / self.HZ)))
        return False


def note_load(row, mon):
    if mon.other is not None:
        row["other_load"] = max(row.get("other_load", 0.0), mon.other)


class DriverError(RuntimeError):
    pass


def run_driver(driver, args, verbose=False):
    cmd = [driver] + [str(x) for x in args]
    if verbose:
        print("  $ " + " ".join(shlex.quote(c) for c in cmd), file=sys.stderr)
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        msg = (proc.stderr.strip() or proc.stdout.strip() or "no output").splitlines()
        raise DriverError("gwot_peer exited with %d: %s" % (proc.returncode, " | ".join(msg[:3])))
    lines = [ln for ln in proc.stdout.splitlines() if ln.strip()]
    if not lines:
        raise DriverError("gwot_peer printed nothing")
    try:
        return json.loads(lines[-1])
    except json.JSONDecodeError as e:
        raise DriverError("gwot_peer printed invalid JSON (%s): %r" % (e, lines[-1][:200]))


def measure_quietest(opts, measure, *args):
    """Measures a row; while other processes used more than --busy-threshold of the machine
    during it, measures it again (up to --attempts times) and keeps the quietest attempt."""
    best = None
    for attempt in range(1, opts.attempts + 1):
        row = measure(*args)
        if best is None or row.get("other_load", 0.0) < best.get("other_load", 0.0):
            best = row
        if row["errors"] or row.get("other_load", 0.0) <= opts.busy_threshold:
            break
        if attempt < opts.attempts:
            print("    (other processes used %.0f%% of the machine: measuring again)" % (100 * row["other_load"]),
                  file=sys.stderr, flush=True)
    best["attempts"] = attempt
    return best


def reps_for(n, reps_arg, small, large, threshold):
    if reps_arg is not None:
        return reps_arg
    return small if n < threshold else large


# ------------------------------------------------------------------------------------------
# Cases

def bench_sinkhorn(opts, tmp, log_domain):
    """Kernel (log_domain=False) or log-domain Sinkhorn, gwot vs POT, K iterations each."""
    case = "log" if log_domain else "sinkhorn"
    K = opts.log_iter if log_domain else opts.kernel_iter
    reg = opts.log_reg if log_domain else opts.reg
    method_pot = "sinkhorn_log" if log_domain else "sinkhorn"
    method_gwot = "log" if log_domain else "kernel"
    def one(n):
        m = n
        reps = reps_for(n, opts.reps, 7, 5, 2000) if not log_domain else reps_for(n, opts.reps, 3, 2, 2000)
        a, b, M = sinkhorn_problem(n, m, opts.seed)
        row = {"case": case, "n": n, "m": m, "K": K, "reg": reg, "reps": reps, "errors": []}
        print("[%s] n=%d K=%d reg=%g reps=%d ..." % (case, n, K, reg, reps), file=sys.stderr, flush=True)

        # POT, float64
        with warnings.catch_warnings(), LoadMonitor(opts.wait_quiet) as mon:
            warnings.simplefilter("ignore")
            t_min, t_med, plan_pot = time_python(
                lambda: ot.sinkhorn(a, b, M, reg, method=method_pot, numItermax=K, stopThr=0.0), reps)
        note_load(row, mon)
        row["pot_min_s"], row["pot_median_s"] = t_min, t_med

        # gwot, float64 and float32
        variants = [("f64", "gwot", opts.threads), ("f32", "gwot32", opts.threads)]
        if not opts.no_single_thread and opts.threads != 1:
            variants.insert(1, ("f64", "gwot1t", 1))
        for dtype, tag, threads in variants:
            npdt = np.float64 if dtype == "f64" else np.float32
            paths = {k: os.path.join(tmp, "%s_%d_%s.%s" % (case, n, k, dtype)) for k in ("a", "b", "M", "plan")}
            write_raw(paths["a"], a, npdt)
            write_raw(paths["b"], b, npdt)
            write_raw(paths["M"], M, npdt)
            args = ["sinkhorn", "--n", n, "--m", m, "--dtype", dtype, "--a", paths["a"], "--b", paths["b"],
                    "--M", paths["M"], "--reg", repr(float(reg)), "--method", method_gwot, "--max-iter", K,
                    "--tol", 0, "--reps", reps, "--out-plan", paths["plan"]]
            if threads is not None:
                args += ["--threads", threads]
            try:
                with LoadMonitor(opts.wait_quiet) as mon:
                    res = run_driver(opts.driver, args, opts.verbose)
                note_load(row, mon)
            except DriverError as e:
                row["errors"].append("%s: %s" % (tag, e))
                row[tag + "_min_s"] = None
                continue
            plan = np.fromfile(paths["plan"], dtype=npdt).reshape(n, m).astype(np.float64)
            for p in ("a", "b", "M", "plan"):
                os.remove(paths[p])
            row[tag + "_min_s"] = res["time_min_s"]
            row[tag + "_median_s"] = res["time_median_s"]
            row[tag + "_iterations"] = res["iterations"]
            row[tag + "_status"] = res["status"]
            row[tag + "_method"] = res["method_used"]
            row[tag + "_threads"] = res["omp_max_threads"] if res["threads_requested"] == 0 else res["threads_requested"]
            diff = float(np.max(np.abs(plan - plan_pot)) / np.max(np.abs(plan_pot)))
            row[tag + "_plan_reldiff"] = diff
            if res["iterations"] != K:
                row["errors"].append("%s: gwot ran %d iterations, expected %d" % (tag, res["iterations"], K))
            if res["method_used"] != method_gwot:
                row["errors"].append("%s: gwot used method %s" % (tag, res["method_used"]))
            tol = opts.plan_rtol if dtype == "f64" else opts.plan_rtol32
            if not diff <= tol:  # also catches NaN
                row["errors"].append("%s: max|T_gwot - T_pot| / max T_pot = %.3g > %.1g" % (tag, diff, tol))
        print("    " + format_sinkhorn_row(row), file=sys.stderr, flush=True)
        return row

    return [measure_quietest(opts, one, n) for n in opts.sizes]


def bench_lsa(opts, tmp):
    def one(kind, n):
        reps = reps_for(n, opts.reps, 7, 5, 2000)
        C = lsa_problem(kind, n, opts.seed)
        row = {"case": "lsa", "class": kind, "n": n, "reps": reps, "errors": []}
        print("[lsa] %s n=%d reps=%d ..." % (kind, n, reps), file=sys.stderr, flush=True)
        with LoadMonitor(opts.wait_quiet) as mon:
            t_min, t_med, (r, c) = time_python(lambda: scipy.optimize.linear_sum_assignment(C), reps)
        note_load(row, mon)
        row["scipy_min_s"], row["scipy_median_s"] = t_min, t_med
        cost_scipy = float(C[r, c].sum())
        row["scipy_cost"] = cost_scipy

        cpath = os.path.join(tmp, "lsa_%s_%d.f64" % (kind, n))
        opath = os.path.join(tmp, "lsa_%s_%d.out" % (kind, n))
        write_raw(cpath, C, np.float64)
        args = ["lsa", "--n", n, "--m", n, "--cost", cpath, "--reps", reps, "--out", opath]
        if opts.lsa_algorithm != "auto":
            args += ["--algorithm", opts.lsa_algorithm]
        try:
            with LoadMonitor(opts.wait_quiet) as mon:
                res = run_driver(opts.driver, args, opts.verbose)
            note_load(row, mon)
        except DriverError as e:
            row["errors"].append(str(e))
            row["gwot_min_s"] = None
            print("    " + format_lsa_row(row), file=sys.stderr, flush=True)
            os.remove(cpath)
            return row
        col = np.fromfile(opath, dtype="<i8")
        os.remove(cpath)
        os.remove(opath)
        row["gwot_min_s"], row["gwot_median_s"] = res["time_min_s"], res["time_median_s"]
        row["gwot_status"] = res["status"]
        row["gwot_algorithm"] = res["algorithm_used"]
        if res["status"] != "optimal":
            row["errors"].append("gwot status %s" % res["status"])
        if col.shape != (n,) or not np.array_equal(np.sort(col), np.arange(n)):
            row["errors"].append("gwot assignment is not a permutation")
            row["gwot_cost"] = float("nan")
        else:
            cost = float(C[np.arange(n), col].sum())  # recomputed here, not the driver's number
            row["gwot_cost"] = cost
            rel = abs(cost - cost_scipy) / max(abs(cost_scipy), 1e-300)
            row["cost_reldiff"] = rel
            if not rel <= opts.cost_rtol:
                row["errors"].append("cost %.17g vs scipy %.17g (rel diff %.3g)" % (cost, cost_scipy, rel))
            if abs(res["cost"] - cost) > opts.cost_rtol * max(abs(cost), 1.0):
                row["errors"].append("reported cost %.17g differs from the assignment's %.17g" % (res["cost"], cost))
        print("    " + format_lsa_row(row), file=sys.stderr, flush=True)
        return row

    return [measure_quietest(opts, one, kind, n) for kind in opts.classes for n in opts.lsa_sizes]


# ------------------------------------------------------------------------------------------
# Formatting

def ms(x):
    return "-" if x is None else ("%.3f" % (1e3 * x) if x < 1.0 else "%.1f" % (1e3 * x))


def ms_per_iter(t, K):
    return "-" if t is None else "%.4f" % (1e3 * t / K) if 1e3 * t / K < 1 else "%.3f" % (1e3 * t / K)


def ratio(num, den):
    return "-" if (num is None or den is None or den <= 0) else "%.2fx" % (num / den)


def load_str(row):
    s = "%.0f%%" % (100 * row["other_load"]) if "other_load" in row else "-"
    return s + (" (%d tries)" % row["attempts"] if row.get("attempts", 1) > 1 else "")


def check_str(row):
    return "ok" if not row["errors"] else "FAIL"


def sinkhorn_header(rows):
    h = ["n = m", "K", "POT f64 ms/iter", "gwot f64 ms/iter", "speed-up f64"]
    if any("gwot1t_min_s" in r for r in rows):
        h += ["gwot f64 1 thread ms/iter", "speed-up 1 thread"]
    return h + ["gwot f32 ms/iter", "speed-up f32", "plan diff f64", "plan diff f32", "other load", "check"]


def sinkhorn_cells(row, with_single=True):
    K = row["K"]
    pot = row["pot_min_s"]
    cells = [str(row["n"]), str(K), ms_per_iter(pot, K), ms_per_iter(row.get("gwot_min_s"), K),
             ratio(pot, row.get("gwot_min_s"))]
    if with_single:
        cells += [ms_per_iter(row.get("gwot1t_min_s"), K), ratio(pot, row.get("gwot1t_min_s"))]
    return cells + [ms_per_iter(row.get("gwot32_min_s"), K), ratio(pot, row.get("gwot32_min_s")),
                    "%.1e" % row["gwot_plan_reldiff"] if "gwot_plan_reldiff" in row else "-",
                    "%.1e" % row["gwot32_plan_reldiff"] if "gwot32_plan_reldiff" in row else "-",
                    load_str(row), check_str(row)]


def sinkhorn_section(title, rows):
    """A report section (title, header, cells, rows); the single-thread columns appear when any
    row has them."""
    with_single = any("gwot1t_min_s" in r for r in rows)
    return title, sinkhorn_header(rows), [sinkhorn_cells(r, with_single) for r in rows], rows


def format_sinkhorn_row(row):
    single = "gwot1t_min_s" in row
    return "  ".join("%s=%s" % (h, c) for h, c in zip(sinkhorn_header([row]), sinkhorn_cells(row, single)))


LSA_HEADER = ["class", "n", "scipy ms", "gwot ms", "speed-up (scipy/gwot)", "gwot algorithm", "cost rel diff",
              "other load", "check"]


def lsa_cells(row):
    return [row["class"], str(row["n"]), ms(row["scipy_min_s"]), ms(row.get("gwot_min_s")),
            ratio(row["scipy_min_s"], row.get("gwot_min_s")), row.get("gwot_algorithm", "-"),
            "%.1e" % row["cost_reldiff"] if "cost_reldiff" in row else "-", load_str(row), check_str(row)]


def format_lsa_row(row):
    return "  ".join("%s=%s" % (h, c) for h, c in zip(LSA_HEADER, lsa_cells(row)))


def text_table(header, rows):
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(header)]
    line = lambda cells: "  ".join(c.rjust(w) for c, w in zip(cells, widths))
    return "\n".join([line(header), line(["-" * w for w in widths])] + [line(r) for r in rows])


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---:" for _ in header) + "|"]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out)


def loaded_blas():
    """Paths of the BLAS/LAPACK shared libraries mapped into this process (after numpy import)."""
    libs = set()
    try:
        with open("/proc/self/maps") as f:
            for ln in f:
                path = ln.split()[-1] if len(ln.split()) >= 6 else ""
                base = os.path.basename(path)
                if base.startswith("lib") and any(k in base for k in ("blas", "lapack", "mkl", "blis")):
                    libs.add(os.path.realpath(path))
    except OSError:
        pass
    return sorted(libs)


def source_revision():
    """git revision of the repository and how many files under libgwot/ differ from it."""
    try:
        rev = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", REPO, "status", "--porcelain", "--", "libgwot"],
                               capture_output=True, text=True, check=True).stdout.splitlines()
        return "%s (%d uncommitted changes under libgwot/)" % (rev, len(dirty))
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def environment():
    env = {
        "python": sys.executable + " " + platform.python_version(),
        "numpy": np.__version__, "scipy": scipy.__version__, "POT": ot.__version__,
        "blas": ", ".join(loaded_blas()) or "unknown",
        "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", "(unset)"),
        "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS", "(unset)"),
        "cpus": str(os.cpu_count()),
    }
    try:
        from threadpoolctl import threadpool_info
        info = threadpool_info()
        env["threadpools"] = "; ".join("%s %s: %s threads" % (d.get("internal_api"), d.get("version"),
                                                               d.get("num_threads")) for d in info) or "none detected"
    except Exception:  # threadpoolctl is optional
        env["threadpools"] = "threadpoolctl not available"
    try:
        model = [ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name")]
        env["cpu"] = model[0] if model else platform.processor()
    except OSError:
        env["cpu"] = platform.processor()
    return env


# ------------------------------------------------------------------------------------------

# glibc malloc settings of the "tuned" allocator mode (see --malloc): allocations are backed by
# transparent huge pages (glibc >= 2.35 with THP in "madvise" mode), freed memory is kept
# instead of being returned to the kernel, and blocks up to 32 MB (glibc's maximum) come from
# the heap. On a VM where a first-touch page fault costs tens of microseconds, the default
# allocator makes every fresh temporary array of NumPy (POT allocates several per iteration)
# pay that cost again; these settings measure the solvers rather than the VM's page faults.
TUNED_MALLOC = ("glibc.malloc.hugetlb=1:glibc.malloc.trim_threshold=4294967296:"
                "glibc.malloc.mmap_threshold=33554432")
MALLOC_MARKER = "GWOT_PEERS_MALLOC"


def apply_malloc_mode(mode, argv):
    """Re-executes this script with the allocator environment of `mode` unless already set.
    The driver inherits the environment, so both sides always run under the same allocator."""
    if os.environ.get(MALLOC_MARKER) == mode:
        return
    env = dict(os.environ)
    env[MALLOC_MARKER] = mode
    if mode == "tuned":
        env["GLIBC_TUNABLES"] = TUNED_MALLOC
    else:
        env.pop("GLIBC_TUNABLES", None)
    sys.stdout.flush()
    sys.stderr.flush()
    os.execve(sys.executable, [sys.executable, os.path.abspath(__file__)] + argv, env)


def parse_sizes(s):
    try:
        sizes = [int(x) for x in s.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError("expected a comma-separated list of integers, got %r" % s)
    if not sizes or min(sizes) < 1:
        raise argparse.ArgumentTypeError("sizes must be positive integers, got %r" % s)
    return sizes


def parse_subset(s, allowed, usage):
    """A non-empty comma-separated subset of allowed; usage starts the error ("--only takes ...")."""
    parts = [x.strip() for x in s.split(",") if x.strip()]
    bad = [p for p in parts if p not in allowed]
    if bad or not parts:
        raise argparse.ArgumentTypeError("%s of %s, got %r" % (usage, ",".join(allowed), s))
    return parts


def parse_only(s):
    return parse_subset(s, CASES, "--only takes a comma-separated subset")


def parse_classes(s):
    return parse_subset(s, LSA_CLASSES, "--classes takes a subset")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--only", type=parse_only, default=list(CASES),
                   help="comma-separated subset of: sinkhorn (kernel), log, lsa (default: all)")
    p.add_argument("--quick", action="store_true", help="small sizes only (a check that everything runs)")
    p.add_argument("--sizes", type=parse_sizes, help="Sinkhorn sizes n = m (default 250,500,1000,2000,4000)")
    p.add_argument("--lsa-sizes", type=parse_sizes, help="assignment sizes (default 100,250,500,1000,2000,4000)")
    p.add_argument("--classes", type=parse_classes, default=list(LSA_CLASSES),
                   help="assignment cost classes: uniform,int,geometric (default all)")
    p.add_argument("--reps", type=int, help="timed repetitions per measurement (default: 7 below n=2000, "
                   "5 from n=2000; log-domain Sinkhorn 3 and 2)")
    p.add_argument("--kernel-iter", type=int, default=100, help="Sinkhorn iterations K, kernel case (default 100)")
    p.add_argument("--log-iter", type=int, default=30, help="Sinkhorn iterations K, log case (default 30)")
    p.add_argument("--reg", type=float, default=0.05, help="regularisation, kernel case (default 0.05)")
    p.add_argument("--log-reg", type=float, default=1e-3, help="regularisation, log case (default 1e-3)")
    p.add_argument("--threads", type=int, help="gwot OpenMP threads for Sinkhorn (default: OpenMP's default)")
    p.add_argument("--no-single-thread", action="store_true",
                   help="skip the extra single-threaded gwot float64 Sinkhorn column")
    p.add_argument("--lsa-algorithm", default="auto", choices=["auto", "jv", "sap", "hungarian"],
                   help="gwot assignment algorithm (default auto)")
    p.add_argument("--seed", type=int, default=20240601, help="problem seed (default 20240601)")
    p.add_argument("--plan-rtol", type=float, default=1e-8,
                   help="agreement: max|T_gwot - T_pot| <= rtol * max T_pot, float64 (default 1e-8)")
    p.add_argument("--plan-rtol32", type=float, default=1e-3, help="same for the float32 run (default 1e-3)")
    p.add_argument("--cost-rtol", type=float, default=1e-9, help="agreement of assignment costs (default 1e-9)")
    p.add_argument("--driver", help="path of gwot_peer (default: build/peers/bench/peers/gwot_peer)")
    p.add_argument("--tmpdir", help="directory for the problem files (default: a fresh temporary directory)")
    p.add_argument("--markdown", metavar="FILE", help="also write the tables in Markdown to FILE")
    p.add_argument("--json", metavar="FILE", help="also write all measurements as JSON to FILE")
    p.add_argument("--wait-quiet", type=float, default=20.0, metavar="S",
                   help="before each measurement wait up to S seconds for the machine to be >= 90%% idle "
                   "(default 20; 0 = never wait)")
    p.add_argument("--busy-threshold", type=float, default=0.10, metavar="F",
                   help="a row during which other processes used more than this share of the machine is "
                   "measured again (default 0.10)")
    p.add_argument("--attempts", type=int, default=3,
                   help="at most this many measurements of a busy row; the quietest is kept (default 3)")
    p.add_argument("--malloc", choices=["tuned", "default"], default="tuned",
                   help="glibc allocator settings for both sides: 'tuned' (default) backs allocations by "
                   "huge pages and keeps freed memory (GLIBC_TUNABLES=%s), 'default' leaves glibc's defaults; "
                   "the script re-executes itself to apply them" % TUNED_MALLOC)
    p.add_argument("-v", "--verbose", action="store_true", help="print the driver command lines")
    opts = p.parse_args(argv)

    if opts.attempts < 1:
        p.error("--attempts must be >= 1")
    if opts.reps is not None and opts.reps < 1:
        p.error("--reps must be >= 1")
    if opts.kernel_iter < 1 or opts.log_iter < 1:
        p.error("--kernel-iter and --log-iter must be >= 1")
    if opts.reg <= 0 or opts.log_reg <= 0:
        p.error("--reg and --log-reg must be > 0")
    if opts.threads is not None and opts.threads < 0:
        p.error("--threads must be >= 0")
    if sys.byteorder != "little":
        p.error("this harness writes little-endian files for a little-endian driver")
    if opts.sizes is None:
        opts.sizes = QUICK_SINKHORN_SIZES if opts.quick else FULL_SINKHORN_SIZES
    if opts.lsa_sizes is None:
        opts.lsa_sizes = QUICK_LSA_SIZES if opts.quick else FULL_LSA_SIZES
    if opts.driver is None:
        found = [c for c in DRIVER_CANDIDATES if os.access(c, os.X_OK)]
        if not found:
            p.error("gwot_peer not found (looked at %s); build it with\n  cmake -S %s -B %s/build/peers -G Ninja "
                    "-DGWOT_BUILD_APP=OFF && ninja -C %s/build/peers gwot_peer\nor pass --driver"
                    % (", ".join(DRIVER_CANDIDATES), REPO, REPO, REPO))
        opts.driver = found[0]
    elif not os.access(opts.driver, os.X_OK):
        p.error("--driver %s is not an executable file" % opts.driver)

    apply_malloc_mode(opts.malloc, list(argv) if argv is not None else sys.argv[1:])
    env = environment()
    env["GLIBC_TUNABLES"] = os.environ.get("GLIBC_TUNABLES", "(unset)")
    load_before = os.getloadavg()
    started = time.time()
    command = "/usr/bin/python3 bench/peers/run_peers.py " + " ".join(
        shlex.quote(a) for a in (argv if argv is not None else sys.argv[1:]))
    print("driver: %s" % opts.driver, file=sys.stderr)
    print("load average before: %.2f %.2f %.2f" % load_before, file=sys.stderr)

    results = {"sinkhorn": [], "log": [], "lsa": []}
    with tempfile.TemporaryDirectory(prefix="gwot_peers_", dir=opts.tmpdir) as tmp:
        if "sinkhorn" in opts.only:
            results["sinkhorn"] = bench_sinkhorn(opts, tmp, log_domain=False)
        if "log" in opts.only:
            results["log"] = bench_sinkhorn(opts, tmp, log_domain=True)
        if "lsa" in opts.only:
            results["lsa"] = bench_lsa(opts, tmp)
    elapsed = time.time() - started
    load_after = os.getloadavg()

    # ---- report
    sections = []
    if results["sinkhorn"]:
        sections.append(sinkhorn_section("Sinkhorn, kernel mode: gwot Kernel vs POT ot.sinkhorn(method='sinkhorn'), reg=%g, "
                                         "K=%d iterations, stopThr=tol=0" % (opts.reg, opts.kernel_iter),
                                         results["sinkhorn"]))
    if results["log"]:
        sections.append(sinkhorn_section("Sinkhorn, log domain: gwot Log vs POT ot.sinkhorn(method='sinkhorn_log'), reg=%g, "
                                         "K=%d iterations, stopThr=tol=0" % (opts.log_reg, opts.log_iter),
                                         results["log"]))
    if results["lsa"]:
        sections.append(("Linear sum assignment: gwot vs scipy.optimize.linear_sum_assignment (square, float64)",
                         LSA_HEADER, [lsa_cells(r) for r in results["lsa"]], results["lsa"]))

    all_rows = [r for s in sections for r in s[3]]
    failures = ["%s n=%d%s: %s" % (r["case"], r["n"], (" " + r["class"]) if "class" in r else "", e)
                for r in all_rows for e in r["errors"]]

    print()
    for title, header, cells, _ in sections:
        print(title)
        print(text_table(header, cells))
        print()
    print("Times: minimum over reps after one warm-up; ms/iter = (whole call) / K. "
          "Speed-up = peer time / gwot time.")
    print("elapsed %.0f s; load average before %.2f %.2f %.2f, after %.2f %.2f %.2f"
          % ((elapsed,) + load_before + load_after))
    if failures:
        print("\nFAILURES:")
        for f in failures:
            print("  " + f)

    if opts.markdown:
        md = ["# gwot peer benchmarks", "",
              "Generated by `bench/peers/run_peers.py` on %s." % time.strftime("%Y-%m-%d %H:%M %Z"), "",
              "- command: `%s`" % command,
              "- driver: `%s` (built %s); repository at %s" % (
                  opts.driver, time.strftime("%Y-%m-%d %H:%M", time.localtime(os.path.getmtime(opts.driver))),
                  source_revision()),
              "- CPU: %s, %s logical CPUs" % (env["cpu"], env["cpus"]),
              "- %s; numpy %s, scipy %s, POT %s" % (env["python"], env["numpy"], env["scipy"], env["POT"]),
              "- BLAS loaded by numpy: %s; threadpoolctl: %s" % (env["blas"], env["threadpools"]),
              "- OMP_NUM_THREADS=%s, OPENBLAS_NUM_THREADS=%s" % (env["OMP_NUM_THREADS"], env["OPENBLAS_NUM_THREADS"]),
              "- allocator mode `%s`: GLIBC_TUNABLES=%s (both sides)" % (opts.malloc, env["GLIBC_TUNABLES"]),
              "- load average before %.2f %.2f %.2f, after %.2f %.2f %.2f; elapsed %.0f s"
              % (load_before + load_after + (elapsed,)), ""]
        gthreads = sorted({r.get("gwot_threads") for r in results["sinkhorn"] + results["log"] if r.get("gwot_threads")})
        if gthreads:
            md += ["gwot Sinkhorn OpenMP threads: %s." % ", ".join(map(str, gthreads)), ""]
        for title, header, cells, _ in sections:
            md += ["## " + title, "", md_table(header, cells), ""]
        md += ["Times are the minimum over the timed repetitions after one untimed warm-up; "
               "ms/iter is the whole call divided by K (kernel/exp set-up and plan formation included, on both "
               "sides). Speed-up = peer time / gwot time. Plan diff = max |T_gwot - T_peer| / max T_peer. "
               "Other load = the largest share of the machine's CPU time used by other processes during "
               "any of the row's measurements; a row above --busy-threshold was measured again, up to "
               "--attempts times, and the quietest attempt is shown (tries = attempts made).", ""]
        if failures:
            md += ["**Failures:**", ""] + ["- " + f for f in failures] + [""]
        with open(opts.markdown, "w") as f:
            f.write("\n".join(md))
    if opts.json:
        with open(opts.json, "w") as f:
            json.dump({"environment": env, "command": command, "load_before": load_before,
                       "load_after": load_after, "elapsed_s": elapsed, "results": results}, f, indent=1)
    return 1 if failures else 0


if __name__ == "__main__":
    import signal
    # SIGTERM -> SystemExit, so the temporary problem files are removed when the run is stopped
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    sys.exit(main())
