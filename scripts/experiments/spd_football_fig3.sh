#!/bin/sh
# The paper's Fig. 3 at a reduced budget: SPD, DIAYN and WURL pretrained without reward on the
# football environment (map style 6: full court, random start, possession changes allowed; the
# reference's pretraining default), Z = 10, then each used to start QMIX on four downstream
# tasks, beside QMIX from scratch:
#   half_fixed   map style 0  half court, the academy's fixed start
#   half_random  map style 1  half court, random start (+-0.05 box)
#   full_court   map style 4  full court, fixed start
#   pc_ok        map style 3  half court, random start, possession changes do not end the episode
# Budget (the paper's: 10M pretraining, 4M fine-tuning with a 1M selection phase, GRU 256,
# batch 128): PRETRAIN_T steps of pretraining (default 200k), one seed per method; FINETUNE_T
# steps per fine-tuning run (default 100k) with a selection phase of 30 % of it, epsilon annealed
# over half of it (the reference: 100k of 4M), 3 seeds per task and start; GRU 64, batch 32.
# Everything else the SPD code's football defaults (beta_r 10; the mixer and Adam state loaded).
# Two runs at a time, one thread each; every run resumes where it stopped if interrupted, so the
# script can be re-run to finish or to redraw the figures.
#   scripts/experiments/spd_football_fig3.sh [BUILD_DIR] [OUT_DIR] [PRETRAIN_T] [FINETUNE_T] [RESULTS_DIR]
# A smoke test: ... build/release /tmp/f 3000 3000 /tmp/f/results
set -eu
# shellcheck source=scripts/experiments/lib.sh
. "$(dirname "$0")/lib.sh"
build="${1:-build/release}"
out="${2:-runs/spd_football}"
pre_t="${3:-200000}"
ft_t="${4:-100000}"
res="${5:-docs/results/spd_football}"
experiment_app spd_football_fig3.sh "$build"
mkdir -p "$out" "$res"
judge=$((ft_t * 3 / 10))
anneal=$((ft_t / 2))
net="run.threads=1 qmix.rnn_hidden_dim=64 qmix.batch_size=32"
pre_common="$net run.t_max=$pre_t run.log_interval=10000 run.test_interval=20000 run.test_nepisode=8 \
run.checkpoint_interval=50000 url.skills=10"
ft_common="$net run.t_max=$ft_t run.log_interval=5000 run.test_interval=5000 run.test_nepisode=16 \
run.checkpoint_interval=50000 qmix.epsilon_anneal_time=$anneal finetune.judge_t=$judge"

# 1. Pretraining (name algorithm seed).
printf 'pre_spd spd 1\npre_diayn diayn 1\npre_wurl wurl 1\n' > "$out/pretrain_jobs.txt"
# Only pretrain_one.sh reads SPD_ENV.
SPD_ENV=football
export SPD_ENV
pretrain_jobs "$app" "$out" 2 "$out/pretrain_jobs.txt" "$pre_common"

# 2. Fine-tuning (name seed options).
tasks="half_fixed:0 half_random:1 full_court:4 pc_ok:3"
: > "$out/finetune_jobs.txt"
for seed in 1 2 3; do
  for task in $tasks; do
    name=${task%%:*}; style=${task##*:}
    for init in spd diayn wurl; do
      echo "${name}_${init}_s$seed $seed --env football --map-style $style --from $out/pre_$init" >> "$out/finetune_jobs.txt"
    done
    echo "${name}_scratch_s$seed $seed --env football --map-style $style" >> "$out/finetune_jobs.txt"
  done
done
finetune_jobs "$app" "$out" "$out/finetune_jobs.txt" "$ft_common"

# 3. Figures: the win-rate curves (mean over seeds) per task, the final win rates, the skills.
for task in $tasks; do
  name=${task%%:*}
  args=""
  for init in spd diayn wurl scratch; do
    for seed in 1 2 3; do args="$args $init:$out/${name}_${init}_s$seed"; done
  done
  # shellcheck disable=SC2086
  "$app" plot $args --y test_win_rate --title "football $name: greedy win rate (mean of 3 seeds)" \
    --out "$res/win_rate_$name.svg" --force
  # shellcheck disable=SC2086
  "$app" plot $args --y test_return_mean --title "football $name: greedy test return (mean of 3 seeds)" \
    --out "$res/return_$name.svg" --force
  # shellcheck disable=SC2086
  "$app" plot $args --y train_win_rate --title "football $name: win rate of the exploring training episodes (mean of 3 seeds)" \
    --out "$res/train_win_rate_$name.svg" --force
done
task_names=""
for task in $tasks; do task_names="$task_names ${task%%:*}"; done
scripts/experiments/finetune_summary.sh "$out" "$task_names" "spd diayn wurl scratch" "1 2 3" > "$res/fig3_table.md"
for algo in spd diayn wurl; do
  "$app" render "$out/pre_$algo" --grid --episodes 2 --out "$res/skills_$algo.svg" --force
  if command -v rsvg-convert >/dev/null 2>&1; then rsvg-convert -w 1400 "$res/skills_$algo.svg" -o "$res/skills_$algo.png"; fi
done
for name in $(cut -d' ' -f1 "$out/pretrain_jobs.txt") $(cut -d' ' -f1 "$out/finetune_jobs.txt"); do
  cp "$out/$name/metrics.csv" "$res/$name.csv"
done
echo "results in $res"
