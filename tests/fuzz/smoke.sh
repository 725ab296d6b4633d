#!/bin/sh
# A short fuzzing run of one target, as the test suite runs it: every seed input of the corpus,
# then RUNS executions of new inputs from a fixed seed (a fixed count, not a time: the same
# inputs on every machine, so the test is deterministic; found ones go to a scratch directory,
# so the repository's corpus is not changed). Fails on a crash, a broken invariant, a sanitizer
# report, a leak, an input slower than 10 s or over 2.5 GB. Usage: smoke.sh TARGET CORPUS_DIR RUNS
set -eu
target="$1"; corpus="$2"; runs="$3"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
mkdir "$scratch/new"
cd "$scratch"  # crash-* files land here; their content is printed below
status=0
"$target" -runs="$runs" -max_total_time=300 -timeout=10 -rss_limit_mb=2560 -print_final_stats=1 \
  -seed=1 "$scratch/new" "$corpus" 2>"$scratch/log" || status=$?
tail -n 12 "$scratch/log"
if [ "$status" -ne 0 ]; then
  grep -E "ERROR|invariant|SUMMARY|Test unit written" "$scratch/log" | head -n 20 || true
  for f in crash-* leak-* timeout-* oom-*; do
    [ -e "$f" ] && { echo "input $f (base64):"; base64 "$f" | head -n 20; }
  done
  exit "$status"
fi
