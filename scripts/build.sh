#!/bin/sh
# Configures and builds one of the presets of CMakePresets.json (default: release) into
# build/<preset>: everything, or only the targets named with --target (e.g. --target spd_app,
# what the main job runs). Other arguments go to the configure step.
# Usage: scripts/build.sh [release|ci|asan|fuzz-app|package] [--target T]... [extra cmake args...]
set -eu
cd "$(dirname "$0")/.."
preset="${1:-release}"
[ $# -gt 0 ] && shift
case "$preset" in
  release|ci|asan|fuzz-app|package) ;;
  *) echo "build.sh: unknown preset '$preset' (known: release, ci, asan, fuzz-app, package)" >&2; exit 2 ;;
esac
targets=""
configure_args=""
while [ $# -gt 0 ]; do
  case "$1" in
    --target)
      [ $# -ge 2 ] || { echo "build.sh: --target needs a target name" >&2; exit 2; }
      targets="$targets --target $2"
      shift 2 ;;
    *)
      configure_args="$configure_args $1"
      shift ;;
  esac
done
jobs="$(nproc 2>/dev/null || echo 2)"
# shellcheck disable=SC2086
cmake --preset "$preset" $configure_args >/dev/null
# shellcheck disable=SC2086
cmake --build --preset "$preset" -j "$jobs" $targets
