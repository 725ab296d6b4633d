#!/bin/sh
# One pretraining run of an experiment script: continues DIR if it holds a run, else starts it.
#   [SPD_ENV=football] pretrain_one.sh APP OUT_DIR NAME ALGO SEED [key=value ...]
# Output goes to OUT_DIR/NAME.out; prints one line when the run ends.
set -eu
app=$1; out=$2; name=$3; algo=$4; seed=$5; shift 5
dir="$out/$name"
if [ -f "$dir/config.toml" ]; then
  "$app" pretrain --resume --run-dir "$dir" >>"$out/$name.out" 2>&1
else
  "$app" pretrain --env "${SPD_ENV:-mpe_tag}" --algo "$algo" --run-dir "$dir" run.seed="$seed" "$@" >"$out/$name.out" 2>&1
fi
echo "done: $name: $(tail -n 1 "$dir/log.txt" | cut -c 26-)"
