#!/bin/sh
# QMIX learns the downstream predator-prey task (issue 6's "shown to work"): plain QMIX on the
# extrinsic reward of SPD's downstream MPE variant (3 predators controlled, uniformly random
# prey, 1 landmark, 50 steps), pymarl sizes (GRU 64, batch 32), 200k environment steps, 3 seeds,
# then one figure of the greedy test returns. Each run resumes if it was interrupted. One
# thread per run: at these sizes a second core gains little, and it keeps runs steady when
# other work shares the machine.
#   scripts/experiments/qmix_mpe_downstream.sh [BUILD_DIR] [OUT_DIR]
# Defaults: build/release, runs/qmix_mpe_downstream. Writes the figure to docs/results/.
set -eu
# shellcheck source=scripts/experiments/lib.sh
. "$(dirname "$0")/lib.sh"
build="${1:-build/release}"
out="${2:-runs/qmix_mpe_downstream}"
experiment_app qmix_mpe_downstream.sh "$build"
mkdir -p "$out" docs/results
for seed in 1 2 3; do
  dir="$out/seed$seed"
  if [ -f "$dir/config.toml" ]; then
    "$app" train --resume --run-dir "$dir"
  else
    "$app" train --env mpe_tag --run-dir "$dir" env.preset=spd_downstream run.seed=$seed \
      run.t_max=200000 run.test_interval=10000 run.test_nepisode=32 \
      qmix.rnn_hidden_dim=64 qmix.batch_size=32 run.threads=1
  fi
done
"$app" plot "$out/seed1" "$out/seed2" "$out/seed3" --y test_return_mean \
  --title "QMIX, MPE predator-prey (random prey), greedy test return" \
  --out docs/results/qmix_mpe_downstream.svg --force
# One line per seed: final greedy return, random policy's return, wall time.
for seed in 1 2 3; do
  tail -n 1 "$out/seed$seed/metrics.csv" | awk -F, -v s=$seed \
    'NR==1 {printf "seed %s: step %s, greedy test return %.2f +- %.2f, random policy %.2f, %.0f s\n", s, $1, $3, $4, $6, $NF}'
done
