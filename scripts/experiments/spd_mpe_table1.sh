#!/bin/sh
# SPD, DIAYN and WURL on SPD's predator-prey pretraining variant (all 4 agents learner-controlled,
# 1 landmark, 50 steps), Z = 10 skills, at a reduced budget that fits this 2-core machine:
# T_MAX steps (default 300k; the paper: 4.05M), pymarl sizes GRU 64 / batch 32 (the paper: 256 /
# 128), everything else the SPD code's defaults. 3 seeds per method (Table 1) and the Fig. 2
# ablations of SPD on seed 1: beta_r in {0.1, 10} (1 is the main run), sparse return, no
# matching, sub-optimal matching (25 outer GW iterations). Then evaluation, figures, renders.
# gwot's Safe GW numerics and WURL's aligned rewards (the built-in defaults); the reference
# pipeline's table is scripts/experiments/spd_mpe_reference.sh.
# Two runs at a time, one thread each; every run resumes where it stopped if interrupted.
#   scripts/experiments/spd_mpe_table1.sh [BUILD_DIR] [OUT_DIR] [T_MAX] [RESULTS_DIR] [EVALUATE_OPTIONS]
# Defaults: build/release, runs/spd_mpe, 300000, docs/results/spd_mpe, none (the reference's
# evaluation sizes). A smoke test: ... /tmp/x 6000 /tmp/x/results "--episodes 4 --dsp-repeats 2".
set -eu
# shellcheck source=scripts/experiments/lib.sh
. "$(dirname "$0")/lib.sh"
build="${1:-build/release}"
out="${2:-runs/spd_mpe}"
tmax="${3:-300000}"
experiment_app spd_mpe_table1.sh "$build"
res="${4:-docs/results/spd_mpe}"
eval_opts="${5:-}"
mkdir -p "$out" "$res"

common="run.t_max=$tmax run.threads=1 run.log_interval=10000 run.test_interval=20000 run.test_nepisode=8 \
run.checkpoint_interval=50000 qmix.rnn_hidden_dim=64 qmix.batch_size=32 \
url.gw_numerics=safe url.wurl_rewards=aligned"

# One line per run: name algorithm seed extra-overrides
jobs="$out/jobs.txt"
: > "$jobs"
for algo in spd diayn wurl; do
  for seed in 1 2 3; do echo "${algo}_s$seed $algo $seed url.skills=10" >> "$jobs"; done
done
echo "abl_beta0.1 spd 1 url.skills=10 url.beta_r=0.1" >> "$jobs"
echo "abl_beta10 spd 1 url.skills=10 url.beta_r=10" >> "$jobs"
echo "abl_sparse spd 1 url.skills=10 url.sparse_return=true" >> "$jobs"
echo "abl_nomatch spd 1 url.skills=10 url.no_match=true" >> "$jobs"
echo "abl_suboptimal spd 1 url.skills=10 url.suboptimal_outer_iterations=25" >> "$jobs"

# Two runs at a time (each line of jobs.txt: name algorithm seed [overrides]).
pretrain_jobs "$app" "$out" 2 "$jobs" "$common"

# Table 1: DSR and normalised d_sp over the 3 seeds of each method.
# shellcheck disable=SC2086
"$app" evaluate "$out"/spd_s? "$out"/diayn_s? "$out"/wurl_s? $eval_opts --out "$res/table1.md" --json "$res/table1.json" --force
# Fig. 2: d_sp over training for the ablations (SPD seed 1 is beta_r = 1).
"$app" plot "$out/spd_s1" "$out/abl_beta0.1" "$out/abl_beta10" --y d_sp_mean \
  --title "SPD ablation: reward scale beta_r (1 = spd_s1)" --out "$res/ablation_beta.svg" --force
"$app" plot "$out/spd_s1" "$out/abl_sparse" "$out/abl_nomatch" "$out/abl_suboptimal" --y d_sp_mean \
  --title "SPD ablation: sparse return, no matching, sub-optimal matching" --out "$res/ablation_matching.svg" --force
"$app" plot "$out/spd_s1" "$out/diayn_s1" "$out/wurl_s1" --y d_sp_mean \
  --title "training-time d_sp (each method's own pseudo-reward signal differs)" --out "$res/training_dsp.svg" --force
for algo in spd diayn wurl; do
  "$app" render "$out/${algo}_s1" --grid --out "$res/skills_$algo.svg" --force
done
for name in $(cut -d' ' -f1 "$jobs"); do cp "$out/$name/metrics.csv" "$res/$name.csv"; done
echo "results in $res"
