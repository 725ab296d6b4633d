#!/bin/sh
# Environment steps/s of spd_app's MPE predator-prey env against PettingZoo 1.17's numpy code
# (mpe_numpy_peer.py, which first checks itself against the golden trajectory). Builds nothing:
# build the driver first, e.g. cmake --build build/release --target mpe_steps_peer.
#
#   bench/peers/run_mpe_peer.sh [BUILD_DIR] [REPEATS]     (defaults: build/release, 3)
#
# Environment: PYTHON (default /usr/bin/python3, which has numpy), PY_STEPS (20000),
# CPP_STEPS (5000000). Each repeat runs both sides once; the medians and their ratio are printed.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build/release}
repeats=${2:-3}
python=${PYTHON:-/usr/bin/python3}
py_steps=${PY_STEPS:-20000}
cpp_steps=${CPP_STEPS:-5000000}
driver="$build/bench/peers/mpe_steps_peer"
if [ ! -x "$driver" ]; then
  echo "run_mpe_peer.sh: $driver not found; build it with: cmake --build $build --target mpe_steps_peer" >&2
  exit 2
fi
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
echo "machine: $(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | cut -d: -f2 | sed 's/^ *//')"
echo "load before: $(cat /proc/loadavg)"
i=1
while [ "$i" -le "$repeats" ]; do
  echo "--- repeat $i of $repeats"
  "$python" "$here/mpe_numpy_peer.py" --steps "$py_steps" | tee -a "$tmp"
  "$driver" --steps "$cpp_steps" | tee -a "$tmp"
  i=$((i + 1))
done
echo "load after: $(cat /proc/loadavg)"
"$python" - "$tmp" <<'PY'
import json, statistics, sys
runs = {"numpy": [], "cpp": []}
golden_ok = True
for line in open(sys.argv[1]):
    if line.startswith("golden trajectory") and "OK" not in line:
        golden_ok = False
    if line.startswith("{"):
        r = json.loads(line)
        runs[r["peer"]].append(r["steps_per_s"])
py, cpp = statistics.median(runs["numpy"]), statistics.median(runs["cpp"])
print(f"numpy peer steps/s: {', '.join(f'{v:.0f}' for v in runs['numpy'])} (median {py:.0f})")
print(f"C++ env steps/s:    {', '.join(f'{v:.0f}' for v in runs['cpp'])} (median {cpp:.0f})")
print(f"ratio (median C++ / median numpy): {cpp / py:.1f}x  (goal >= 100x: {'met' if cpp / py >= 100 else 'not met'})")
if not golden_ok:
    print("numpy peer FAILED its golden check: the ratio compares against a wrong peer")
    sys.exit(1)
PY
