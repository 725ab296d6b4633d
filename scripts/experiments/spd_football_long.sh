#!/bin/sh
# Longer fine-tuning on one downstream task (pc_ok: map style 3, half court, random start,
# possession changes do not end the episode; the task where random play scores most often,
# docs/football.md): SPD-initialised QMIX against QMIX from scratch, 3 seeds, plus two controls
# (seed 1): one run that loads only the SPD agents (no mixer, no Adam state), and one that runs
# the same selection protocol over ten untrained teams (a pretraining run stopped before
# url.t_start, so its networks are their random initialisation), to tell whether the pretrained
# weights or the protocol make the difference. Uses the SPD pretraining run of
# spd_football_fig3.sh (OUT_DIR/pre_spd).
# Budget: T steps per run (default 1.5M; the paper: 4M), a selection phase of 20 % of it (the
# reference: 1M of 4M), epsilon over the reference's 100k steps; GRU 64, batch 32; greedy tests
# of 32 episodes every 25k steps. Two runs at a time, one thread each, each resumable.
#   scripts/experiments/spd_football_long.sh [BUILD_DIR] [OUT_DIR] [T] [RESULTS_DIR]
set -eu
# shellcheck source=scripts/experiments/lib.sh
. "$(dirname "$0")/lib.sh"
build="${1:-build/release}"
out="${2:-runs/spd_football}"
t="${3:-1500000}"
res="${4:-docs/results/spd_football}"
experiment_app spd_football_long.sh "$build"
[ -f "$out/pre_spd/config.toml" ] || { echo "spd_football_long.sh: $out/pre_spd missing; run spd_football_fig3.sh first" >&2; exit 2; }
mkdir -p "$res"
# shellcheck disable=SC2086
SPD_ENV=football scripts/experiments/pretrain_one.sh "$app" "$out" pre_untrained spd 1 run.threads=1 \
  qmix.rnn_hidden_dim=64 qmix.batch_size=32 run.t_max=1000 run.log_interval=10000 run.test_interval=20000 \
  run.test_nepisode=8 run.checkpoint_interval=50000 url.skills=10
common="--env football --map-style 3 run.t_max=$t finetune.judge_t=$((t / 5)) run.test_interval=25000 \
run.test_nepisode=32 run.threads=1 qmix.rnn_hidden_dim=64 qmix.batch_size=32"
: > "$out/long15_jobs.txt"
for seed in 1 2 3; do
  echo "long15_pc_ok_spd_s$seed $seed --from $out/pre_spd" >> "$out/long15_jobs.txt"
  echo "long15_pc_ok_scratch_s$seed $seed" >> "$out/long15_jobs.txt"
done
echo "long15_pc_ok_spdagent_s1 1 --from $out/pre_spd finetune.load_mixer=false finetune.load_optim=false" >> "$out/long15_jobs.txt"
echo "long15_pc_ok_untrained_s1 1 --from $out/pre_untrained" >> "$out/long15_jobs.txt"
finetune_jobs "$app" "$out" "$out/long15_jobs.txt" "$common"

args=""
for init in spd scratch; do
  for seed in 1 2 3; do args="$args $init:$out/long15_pc_ok_${init}_s$seed"; done
done
args="$args spd_agents_only:$out/long15_pc_ok_spdagent_s1 untrained_selection:$out/long15_pc_ok_untrained_s1"
for y in test_win_rate:"greedy win rate" train_win_rate:"win rate of the exploring training episodes"; do
  # shellcheck disable=SC2086
  "$app" plot $args --y "${y%%:*}" --title "football pc_ok, $t steps: ${y#*:} (mean of 3 seeds; controls: 1 seed)" \
    --out "$res/long15_${y%%:*}.svg" --force
done
names="$(cut -d' ' -f1 "$out/long15_jobs.txt" | sort | tr '\n' ' ')"
{
  scripts/experiments/finetune_summary.sh "$out" long15_pc_ok "spd scratch" "1 2 3"
  scripts/experiments/finetune_summary.sh "$out" long15_pc_ok "spdagent untrained" 1 | tail -n 2
  echo
  scripts/experiments/finetune_runs_table.sh "$out" "$names"
  echo
  scripts/experiments/finetune_win_marks.sh "$out" "$names" "$(awk -v t="$t" 'BEGIN { for (i = 1; i <= 6; i++) printf "%d ", i * t / 6 }')"
} > "$res/long15_table.md"
# What each seed-1 team plays at the end (fresh greedy episodes; --resume writes models/ of runs
# that finished before finetune kept it).
for init in spd scratch spdagent untrained; do
  name=long15_pc_ok_${init}_s1
  [ -f "$out/$name/models/policy.params" ] || "$app" finetune --resume --run-dir "$out/$name" >/dev/null 2>&1
  "$app" render "$out/$name" --grid --episodes 3 --out "$res/${name}_team.svg" --force
  if command -v rsvg-convert >/dev/null 2>&1; then rsvg-convert -w 1000 "$res/${name}_team.svg" -o "$res/${name}_team.png"; fi
done
for name in $names; do cp "$out/$name/metrics.csv" "$res/$name.csv"; done
echo "results in $res"
