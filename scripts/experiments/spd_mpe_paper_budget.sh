#!/bin/sh
# SPD (reference pipeline), DIAYN and WURL (reference reward order) on MPE at the paper's step
# budget: configs/mpe_pretrain_paper.toml (4.05M steps, tests of 32 episodes every 10k steps),
# but pymarl network sizes (GRU 64, batch 32: the paper's 256 / 128 are ~10x slower per update
# here), one thread per run, checkpoints every 200k steps. Each run continues from its last
# checkpoint when started again (pretrain_one.sh), so the sweep can be spread over sessions.
#   scripts/experiments/spd_mpe_paper_budget.sh [BUILD_DIR] [OUT_DIR] [PARALLEL] [SEED] [METHODS]
# Defaults: build/release, runs/spd_mpe_4m, 2, 1, "spd diayn wurl". Evaluate afterwards with
#   spd_app evaluate OUT_DIR/spd_s1 OUT_DIR/diayn_s1 OUT_DIR/wurl_s1 --gw-numerics reference
set -eu
# shellcheck source=scripts/experiments/lib.sh
. "$(dirname "$0")/lib.sh"
build="${1:-build/release}"
out="${2:-runs/spd_mpe_4m}"
parallel="${3:-2}"
seed="${4:-1}"
methods="${5:-spd diayn wurl}"
experiment_app spd_mpe_paper_budget.sh "$build"
mkdir -p "$out"
common="--config configs/mpe_pretrain_paper.toml run.threads=1 run.checkpoint_interval=200000 \
qmix.rnn_hidden_dim=64 qmix.batch_size=32"
jobs="$out/jobs.txt"
: > "$jobs"
for m in $methods; do echo "${m}_s$seed $m $seed" >> "$jobs"; done
pretrain_jobs "$app" "$out" "$parallel" "$jobs" "$common"
