#!/bin/sh
# Fig. 3 by the paper's own protocol (docs/results.md, "Football: Fig. 3 by the paper's
# protocol"): SPD, DIAYN and WURL pretrained without reward with Z = 20 skills on map style 3
# (half court, random start, a possession change does not end the episode) for PRETRAIN_T steps
# (default 10^6, the paper's text), one seed each; SPD with the reference pipeline's GW numerics
# (configs/football_pretrain_paper.toml: the reference's plain exp and guards, per-problem
# stopping, which gives the batch-wide rewards at a fraction of the cost). Then fine-tuning on
# pc_ok (map style 3) and half_random (map style 1), the tasks where random play scores, from
# the SPD run (the reference's selection protocol over all 20 skills: a phase of 20 % of the run,
# the best skill by EMA of greedy test returns continues), from scratch, and QPLEX from scratch
# (the paper's SOTA line; qmix.mixer=qplex, docs/qmix.md), 3 seeds,
# FINETUNE_T steps per run (default 1.5M; the paper: 4M with a 1M selection phase), greedy tests
# of 32 episodes every 25k steps, epsilon over the reference's 100k steps.
# Network sizes are pymarl's (GRU 64, batch 32; the paper's 256 / 128 cost about 10x per update
# here, docs/benchmarks.md); everything else the SPD code's football defaults (beta_r 10, the
# mixer and Adam state loaded). One thread per run, PARALLEL runs at a time; every run resumes
# from its last checkpoint when the script is started again, so it can be spread over sessions.
#   scripts/experiments/spd_football_paper.sh [BUILD_DIR] [OUT_DIR] [PARALLEL] [STAGES] [PRETRAIN_T] [FINETUNE_T] [RESULTS_DIR]
# STAGES: any of "pretrain finetune figures" (default all three). METHODS (environment): the
# pretraining methods, default "spd diayn wurl".
# A smoke test: ... build/release /tmp/fp 2 "pretrain finetune figures" 6000 6000 /tmp/fp/results
set -eu
# shellcheck source=scripts/experiments/lib.sh
. "$(dirname "$0")/lib.sh"
build="${1:-build/release}"
out="${2:-runs/spd_football_paper}"
parallel="${3:-2}"
stages="${4:-pretrain finetune figures}"
pre_t="${5:-1000000}"
ft_t="${6:-1500000}"
res="${7:-docs/results/spd_football_paper}"
experiment_app spd_football_paper.sh "$build"
mkdir -p "$out" "$res"
net="run.threads=1 qmix.rnn_hidden_dim=64 qmix.batch_size=32"
methods="${METHODS:-spd diayn wurl}"
seeds="1 2 3"
tasks="pc_ok:3 half_random:1"
has_stage() { case " $stages " in *" $1 "*) return 0 ;; *) return 1 ;; esac; }

if has_stage pretrain; then
  : > "$out/pretrain_jobs.txt"
  for m in $methods; do echo "pre_$m $m 1" >> "$out/pretrain_jobs.txt"; done
  SPD_ENV=football
  export SPD_ENV
  pretrain_jobs "$app" "$out" "$parallel" "$out/pretrain_jobs.txt" \
    "--config configs/football_pretrain_paper.toml $net football.map_style=3 url.skills=20 \
run.t_max=$pre_t run.log_interval=10000 run.test_interval=50000 run.test_nepisode=8 run.checkpoint_interval=50000"
fi

if has_stage finetune; then
  : > "$out/finetune_jobs.txt"
  for seed in $seeds; do
    for task in $tasks; do
      name=${task%%:*}; style=${task##*:}
      echo "${name}_scratch_s$seed $seed --env football --map-style $style" >> "$out/finetune_jobs.txt"
      echo "${name}_qplex_s$seed $seed --env football --map-style $style qmix.mixer=qplex" >> "$out/finetune_jobs.txt"
      for m in spd; do
        echo "${name}_${m}_s$seed $seed --env football --map-style $style --from $out/pre_$m" >> "$out/finetune_jobs.txt"
      done
    done
  done
  finetune_jobs "$app" "$out" "$out/finetune_jobs.txt" "$net run.t_max=$ft_t finetune.judge_t=$((ft_t / 5)) \
run.test_interval=25000 run.test_nepisode=32 run.log_interval=10000 run.checkpoint_interval=100000" "$parallel"
fi

if has_stage figures; then
  for m in $methods; do
    [ -f "$out/pre_$m/metrics.csv" ] || continue
    cp "$out/pre_$m/metrics.csv" "$res/pre_$m.csv"
    "$app" render "$out/pre_$m" --grid --episodes 1 --out "$res/skills_$m.svg" --force
    if command -v rsvg-convert >/dev/null 2>&1; then rsvg-convert -w 1400 "$res/skills_$m.svg" -o "$res/skills_$m.png"; fi
  done
  names=""
  for task in $tasks; do
    name=${task%%:*}
    args=""
    for init in spd scratch qplex; do
      for seed in $seeds; do
        [ -f "$out/${name}_${init}_s$seed/metrics.csv" ] || continue
        args="$args $init:$out/${name}_${init}_s$seed"
        names="$names ${name}_${init}_s$seed"
      done
    done
    [ -n "$args" ] || continue
    # shellcheck disable=SC2086
    "$app" plot $args --y test_win_rate --title "football $name (Z = 20 pretraining on map style 3): greedy win rate (mean of 3 seeds)" \
      --out "$res/win_rate_$name.svg" --force
  done
  if [ -n "$names" ]; then
    {
      for task in $tasks; do scripts/experiments/finetune_summary.sh "$out" "${task%%:*}" "spd scratch qplex" "$seeds"; echo; done
      scripts/experiments/finetune_runs_table.sh "$out" "$names"
      echo
      scripts/experiments/finetune_win_marks.sh "$out" "$names" "$(awk -v t="$ft_t" 'BEGIN { for (i = 1; i <= 6; i++) printf "%d ", i * t / 6 }')"
    } > "$res/fig3_table.md"
    for name in $names; do cp "$out/$name/metrics.csv" "$res/$name.csv"; done
  fi
  echo "results in $res"
fi
