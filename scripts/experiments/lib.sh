# shellcheck shell=sh
# Shared by the experiment scripts, which source it first:
#   . "$(dirname "$0")/lib.sh"
# It makes the repository root the working directory: the scripts name every path from there.
cd "$(dirname "$0")/../.." || exit

# experiment_app SCRIPT BUILD_DIR: sets app to BUILD_DIR's spd_app, or exits 2 (the message
# names SCRIPT).
experiment_app() {
  app="$2/spd_app/spd_app"
  [ -x "$app" ] || { echo "$1: $app not found; run scripts/build.sh first" >&2; exit 2; }
}

# pretrain_jobs APP OUT_DIR PARALLEL JOBS COMMON: pretrain_one.sh for every line
# "name algorithm seed [key=value ...]" of the file JOBS, PARALLEL runs at a time, with the
# overrides COMMON (split into words) before the line's own.
pretrain_jobs() {
  # shellcheck disable=SC2016,SC2086
  xargs -P "$3" -L 1 sh -c 'a=$0 o=$1 n=$2 al=$3 se=$4; shift 4
  exec scripts/experiments/pretrain_one.sh "$a" "$o" "$n" "$al" "$se" '"$5"' "$@"' "$1" "$2" < "$4"
}

# finetune_jobs APP OUT_DIR JOBS COMMON [PARALLEL]: finetune_one.sh for every line
# "name seed [options and key=value ...]" of the file JOBS, PARALLEL runs at a time (default 2),
# with the options COMMON (split into words) after the line's own.
finetune_jobs() {
  # shellcheck disable=SC2016,SC2086
  xargs -P "${5:-2}" -L 1 sh -c 'a=$0 o=$1 n=$2 s=$3; shift 3
  exec scripts/experiments/finetune_one.sh "$a" "$o" "$n" "$s" "$@" '"$4" "$1" "$2" < "$3"
}
