#!/bin/sh
# The main job: a short SPD pretraining on the built-in MPE predator-prey default
# (configs/mpe_pretrain_quick.toml: Z = 10 skills, 60k steps; 3.3 minutes in all on 2 AMD EPYC cores),
# then its evaluation (DSR and d_sp, at reduced sizes) and the renders of the skills.
# Uses the release build of scripts/build.sh. Usage: scripts/run-main.sh [RUN_DIR]
set -eu
cd "$(dirname "$0")/.."
app="${SPD_APP:-build/release/spd_app/spd_app}"
[ -x "$app" ] || { echo "run-main.sh: $app not found; run scripts/build.sh first" >&2; exit 1; }
run="${1:-runs/main-$(date +%Y%m%d-%H%M%S)}"
echo "== spd_app pretrain (SPD, 10 skills, 60k steps) -> $run =="
"$app" pretrain --env mpe_tag --algo spd --config configs/mpe_pretrain_quick.toml --run-dir "$run"
echo "== spd_app evaluate =="
"$app" evaluate "$run" --episodes 10 --dsp-repeats 10 --out "$run/evaluation.md" --json "$run/evaluation.json"
echo "== spd_app render =="
"$app" render "$run" --grid --out "$run/skills.svg"
"$app" render "$run" --skill 0 --out "$run/skill_0.svg"
"$app" plot "$run" --y d_sp_mean --title "SPD: d_sp to the nearest skill during pretraining" --out "$run/d_sp.svg"
echo
echo "results in $run: evaluation.md (DSR, d_sp), skills.svg and skill_0.svg (trajectories),"
echo "d_sp.svg (training curve), metrics.csv, log.txt, models/ (one agent per skill)"
