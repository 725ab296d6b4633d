#!/bin/sh
# The main job. Until spd_app exists it runs the library examples built by
# scripts/build.sh (release preset), which solve small problems and print the results.
set -eu
cd "$(dirname "$0")/.."
build=build/release
for ex in sinkhorn_point_clouds assignment; do
  bin="$build/examples/$ex/$ex"
  if [ ! -x "$bin" ]; then
    echo "run-main.sh: $bin not found; run scripts/build.sh first" >&2; exit 1
  fi
  echo "== $ex =="
  "$bin"
done
