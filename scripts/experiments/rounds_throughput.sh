#!/bin/sh
# Throughput of pretraining by schedule (docs/benchmarks.md, "Skills in parallel"): SPD on MPE,
# Z = 10, one configuration at a time on an otherwise idle machine:
#   sequential          url.schedule=sequential, run.threads=1 (the reference's loop)
#   rounds, 1 worker    url.schedule=rounds, run.threads=1
#   rounds, 2 threads   url.schedule=rounds, url.workers=2, run.threads=2
#   rounds, 2 ranks     mpirun -n 2, url.schedule=rounds, run.threads=1 each
# at pymarl sizes (GRU 64, batch 32) and at the paper's (GRU 256, batch 128; sequential left out
# there: its work per episode is that of rounds with one worker, and it takes 10 minutes). A
# skill learns once its buffer holds a batch of rewarded episodes: MPE episodes are 50 steps, so
# with t_start 5000 that is from about 21k steps (batch 32) or 69k (batch 128) on. Each run's
# rate and time split are taken over its rows from 25k (pymarl) or 72.5k steps (paper) on, by
# rounds_throughput_summary.py, into OUT_DIR/summary.csv (about 35 minutes in all).
#   scripts/experiments/rounds_throughput.sh [BUILD_DIR [OUT_DIR]]
. "$(dirname "$0")/lib.sh"
build="${1:-build/release}"
out="${2:-runs/rounds_throughput}"
experiment_app rounds_throughput.sh "$build"
mkdir -p "$out"
common="--env mpe_tag --algo spd --skills 10 run.seed=3 run.log_interval=2500 run.test_interval=1000000
run.checkpoint_interval=1000000 run.test_nepisode=1"
pymarl="qmix.rnn_hidden_dim=64 qmix.batch_size=32 run.t_max=40000"
paper="qmix.rnn_hidden_dim=256 qmix.batch_size=128 run.t_max=85000"

one() {  # one NAME LAUNCHER OVERRIDES...
  name="$1"
  launcher="$2"
  shift 2
  rm -rf "${out:?}/$name"
  echo "== $name =="
  # shellcheck disable=SC2086
  $launcher "$app" pretrain $common --run-dir "$out/$name" "$@" 2>"$out/$name.stderr" || {
    echo "rounds_throughput.sh: $name failed, see $out/$name.stderr" >&2; exit 1; }
  tail -n 1 "$out/$name/log.txt"
}
mpi="mpirun --oversubscribe --allow-run-as-root -n 2"
for size in pymarl paper; do
  eval "sizes=\$$size"
  # shellcheck disable=SC2086
  {
    [ "$size" = paper ] || one "$size-sequential" "" $sizes run.threads=1
    one "$size-rounds-1" "" $sizes run.threads=1 url.schedule=rounds
    one "$size-threads-2" "" $sizes run.threads=2 url.schedule=rounds url.workers=2
    one "$size-ranks-2" "$mpi" $sizes run.threads=1 url.schedule=rounds
  }
done
/usr/bin/python3 scripts/experiments/rounds_throughput_summary.py "$out" > "$out/summary.csv"
cat "$out/summary.csv"
