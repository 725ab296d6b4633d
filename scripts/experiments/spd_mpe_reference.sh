#!/bin/sh
# Table 1 and Fig. 2 "as the reference computes them" (docs/results.md, "The reference
# pipeline"): SPD with the reference's GW numerics in its reward (url.gw_numerics=reference,
# per-problem stopping: docs/unsupervised-rewards.md explains why that equals batch-wide stopping
# here), WURL with the reference's gather order of its per-step rewards, DIAYN (no GW in it,
# unchanged), 3 seeds each; scale-invariant SPD (url.graph_scale=mean_distance, Safe numerics,
# beyond the paper), 3 seeds; the Fig. 2 ablations of the reference-pipeline SPD on seed 1, and
# seeds 2 and 3 of beta_r 0.1 and the sparse return.
# Same reduced budget as spd_mpe_table1.sh: T_MAX steps (default 300k), GRU 64 / batch 32, one
# thread per run, two runs at a time; every run resumes where it stopped. Then evaluation with the
# reference's numerics (both numerics and the collapsed share are reported), figures, renders.
#   scripts/experiments/spd_mpe_reference.sh [BUILD_DIR] [OUT_DIR] [T_MAX] [RESULTS_DIR] [EVALUATE_OPTIONS]
# Defaults: build/release, runs/spd_mpe_ref, 300000, docs/results/spd_mpe_ref, none.
# A smoke test: ... /tmp/x 6000 /tmp/x/results "--episodes 4 --dsp-repeats 2".
set -eu
# shellcheck source=scripts/experiments/lib.sh
. "$(dirname "$0")/lib.sh"
build="${1:-build/release}"
out="${2:-runs/spd_mpe_ref}"
tmax="${3:-300000}"
experiment_app spd_mpe_reference.sh "$build"
res="${4:-docs/results/spd_mpe_ref}"
eval_opts="${5:-}"
mkdir -p "$out" "$res"

common="run.t_max=$tmax run.threads=1 run.log_interval=10000 run.test_interval=20000 run.test_nepisode=8 \
run.checkpoint_interval=50000 qmix.rnn_hidden_dim=64 qmix.batch_size=32 url.skills=10"
ref="url.gw_numerics=reference url.gw_stopping=per_problem"

# One line per run: name algorithm seed extra-overrides. Seed 1 of every method first, so that a
# partial sweep still has one comparable seed per method.
jobs="$out/jobs.txt"
: > "$jobs"
for seed in 1 2 3; do
  echo "spd_s$seed spd $seed $ref" >> "$jobs"
  echo "wurl_s$seed wurl $seed url.wurl_rewards=reference" >> "$jobs"
  echo "diayn_s$seed diayn $seed" >> "$jobs"
done
for seed in 1 2 3; do echo "spd_scale_s$seed spd $seed url.graph_scale=mean_distance" >> "$jobs"; done
echo "abl_beta0.1 spd 1 $ref url.beta_r=0.1" >> "$jobs"
echo "abl_beta10 spd 1 $ref url.beta_r=10" >> "$jobs"
echo "abl_sparse spd 1 $ref url.sparse_return=true" >> "$jobs"
echo "abl_nomatch spd 1 $ref url.no_match=true" >> "$jobs"
echo "abl_suboptimal spd 1 $ref url.suboptimal_outer_iterations=25" >> "$jobs"
# Seeds 2 and 3 of the two ablations whose seed-1 d_sp fell outside the main runs' spread.
for seed in 2 3; do
  echo "abl_beta0.1_s$seed spd $seed $ref url.beta_r=0.1" >> "$jobs"
  echo "abl_sparse_s$seed spd $seed $ref url.sparse_return=true" >> "$jobs"
done

pretrain_jobs "$app" "$out" 2 "$jobs" "$common"

# Table 1 of the reference pipeline: d_sp with the reference's numerics (Safe beside it).
# shellcheck disable=SC2086
"$app" evaluate "$out"/spd_s? "$out"/diayn_s? "$out"/wurl_s? --gw-numerics reference $eval_opts \
  --out "$res/table1.md" --json "$res/table1.json" --force
# Scale-invariant SPD beside the same DIAYN and WURL runs (its d_sp columns under both numerics).
# shellcheck disable=SC2086
"$app" evaluate scale_invariant:"$out"/spd_scale_s1 scale_invariant:"$out"/spd_scale_s2 \
  scale_invariant:"$out"/spd_scale_s3 "$out"/diayn_s? "$out"/wurl_s? --gw-numerics reference $eval_opts \
  --out "$res/scale_invariant.md" --json "$res/scale_invariant.json" --force
# Fig. 2 under the reference pipeline (seed 1).
# shellcheck disable=SC2086
"$app" evaluate "$out/spd_s1" beta_0.1:"$out/abl_beta0.1" beta_10:"$out/abl_beta10" sparse:"$out/abl_sparse" \
  no_match:"$out/abl_nomatch" suboptimal_25:"$out/abl_suboptimal" beta_0.1:"$out/abl_beta0.1_s2" \
  beta_0.1:"$out/abl_beta0.1_s3" sparse:"$out/abl_sparse_s2" sparse:"$out/abl_sparse_s3" --gw-numerics reference \
  $eval_opts --out "$res/ablations.md" --json "$res/ablations.json" --force
"$app" plot "$out/spd_s1" "$out/abl_beta0.1" "$out/abl_beta10" --y d_sp_mean \
  --title "SPD (reference numerics) ablation: reward scale beta_r (1 = spd_s1)" --out "$res/ablation_beta.svg" --force
"$app" plot "$out/spd_s1" "$out/abl_sparse" "$out/abl_nomatch" "$out/abl_suboptimal" --y d_sp_mean \
  --title "SPD (reference numerics) ablation: sparse return, no matching, sub-optimal matching" \
  --out "$res/ablation_matching.svg" --force
"$app" plot "$out/spd_s1" "$out/spd_s2" "$out/spd_s3" --y pseudo_return_mean \
  --title "SPD with the reference's GW numerics: pseudo-return per seed" --out "$res/spd_pseudo_return.svg" --force
for name in spd_s1 spd_scale_s1 wurl_s1 diayn_s1; do
  "$app" render "$out/$name" --grid --out "$res/skills_$name.svg" --force
done
for name in $(cut -d' ' -f1 "$jobs"); do cp "$out/$name/metrics.csv" "$res/$name.csv"; done
echo "results in $res"
