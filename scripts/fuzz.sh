#!/bin/sh
# Long fuzzing runs of the libFuzzer targets (tests/fuzz), for docs/reliability.md: each target
# for RUNS executions or SECONDS seconds, whichever comes first, from its seed corpus, with the
# inputs it finds kept in WORK/<target>/ (so a later run continues from them) and its log in
# WORK/<target>.log. Needs the asan preset's build (scripts/build.sh asan) for the library's
# targets and the fuzz-app preset's for the app's (fuzz_app_*: scripts/build.sh fuzz-app
# --target fuzz_app_config ...).
# --jobs J runs one target in J processes at once (libFuzzer's -fork=J: one run whose count is
# the sum of its workers', printed on its "#N:" lines; for a slow target on several cores).
# Usage: scripts/fuzz.sh [--runs N] [--seconds S] [--jobs J] [--work DIR] [TARGET...]   (default: all)
set -eu
cd "$(dirname "$0")/.."
runs=10000000
seconds=3600
work=build/fuzz-work
jobs=1
targets=""
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --*) echo "fuzz.sh: unknown option '$1'" >&2; exit 2 ;;
    *) targets="$targets $1"; shift ;;
  esac
done
[ -n "$targets" ] || targets="$(ls tests/fuzz/corpus)"
mkdir -p "$work"
for t in $targets; do
  case "$t" in
    fuzz_app_*) bin="build/fuzz-app/tests/fuzz/app/$t"; how="the fuzz-app preset" ;;
    *) bin="build/asan/tests/fuzz/$t"; how="scripts/build.sh asan" ;;
  esac
  [ -x "$bin" ] || { echo "fuzz.sh: $bin not built ($how)" >&2; exit 1; }
  mkdir -p "$work/$t"
  echo "== $t: up to $runs runs or $seconds s${jobs:+, $jobs process(es)}"
  fork=""
  [ "$jobs" -gt 1 ] && fork="-fork=$jobs"
  status=0
  # shellcheck disable=SC2086
  (cd "$work" && ASAN_OPTIONS=detect_leaks=1 "$OLDPWD/$bin" $fork -runs="$runs" -max_total_time="$seconds" -timeout=10 \
     -rss_limit_mb=2560 -report_slow_units=1 -print_final_stats=1 "$t" "$OLDPWD/tests/fuzz/corpus/$t" \
     >"$t.log" 2>&1) || status=$?
  grep -E "^Done|stat::number_of_executed_units|stat::slowest_unit_time_sec|stat::peak_rss_mb|Slowest unit|^INFO: fuzzed for" "$work/$t.log" || true
  [ "$jobs" -gt 1 ] && grep -E "^#[0-9]+:" "$work/$t.log" | tail -1
  [ "$status" -eq 0 ] || { echo "fuzz.sh: $t stopped with status $status (see $work/$t.log and crash-* in $work)"; exit "$status"; }
done
