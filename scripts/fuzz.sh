#!/bin/sh
# Long fuzzing runs of the libFuzzer targets (tests/fuzz), for docs/reliability.md: each target
# for RUNS executions or SECONDS seconds, whichever comes first, from its seed corpus, with the
# inputs it finds kept in WORK/<target>/ (so a later run continues from them) and its log in
# WORK/<target>.log. Needs the asan preset's build (scripts/build.sh asan) for the library's
# targets and the fuzz-app preset's for the app's (fuzz_app_*: scripts/build.sh fuzz-app
# --target fuzz_app_config ...).
# --jobs J runs one target in J processes at once on its one corpus (libFuzzer's -jobs=J
# -workers=J: each RUNS / J executions, each picking up the others' inputs; their logs are
# WORK/<target>.logs/fuzz-<i>.log). libFuzzer's -fork mode restarts its workers with short
# jobs, which for the app's targets cost more than half their rate (docs/reliability.md).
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
  echo "== $t: up to $runs runs or $seconds s, $jobs process(es)"
  status=0
  if [ "$jobs" -gt 1 ]; then
    mkdir -p "$work/$t.logs"
    (cd "$work/$t.logs" && ASAN_OPTIONS=detect_leaks=1 "$OLDPWD/$bin" -jobs="$jobs" -workers="$jobs" \
       -runs="$((runs / jobs))" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -report_slow_units=1 \
       -print_final_stats=1 ../"$t" "$OLDPWD/tests/fuzz/corpus/$t" >../"$t.log" 2>&1) || status=$?
    grep -E "^Done|stat::number_of_executed_units|stat::slowest_unit_time_sec|stat::peak_rss_mb|Slowest unit" \
      "$work/$t.logs"/fuzz-*.log || true
  else
    (cd "$work" && ASAN_OPTIONS=detect_leaks=1 "$OLDPWD/$bin" -runs="$runs" -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=2560 -report_slow_units=1 -print_final_stats=1 "$t" "$OLDPWD/tests/fuzz/corpus/$t" \
       >"$t.log" 2>&1) || status=$?
    grep -E "^Done|stat::number_of_executed_units|stat::slowest_unit_time_sec|stat::peak_rss_mb|Slowest unit" "$work/$t.log" || true
  fi
  [ "$status" -eq 0 ] || { echo "fuzz.sh: $t stopped with status $status (see $work/$t.log and crash-* in $work or $work/$t.logs)"; exit "$status"; }
done
