#!/bin/sh
# One fine-tuning run of an experiment script: continues DIR if it holds a run, else starts it.
#   finetune_one.sh APP OUT_DIR NAME SEED [finetune options and key=value ...]
# Output goes to OUT_DIR/NAME.out; prints one line when the run ends.
set -eu
app=$1; out=$2; name=$3; seed=$4; shift 4
dir="$out/$name"
if [ -f "$dir/config.toml" ]; then
  "$app" finetune --resume --run-dir "$dir" >>"$out/$name.out" 2>&1
else
  "$app" finetune --run-dir "$dir" run.seed="$seed" "$@" >"$out/$name.out" 2>&1
fi
echo "done: $name: $(tail -n 1 "$dir/log.txt" | cut -c 26-)"
