#!/bin/sh
# Configures and builds one of the presets of CMakePresets.json (default: release) into
# build/<preset>. Usage: scripts/build.sh [release|ci|asan|package] [extra cmake args...]
set -eu
cd "$(dirname "$0")/.."
preset="${1:-release}"
[ $# -gt 0 ] && shift
case "$preset" in
  release|ci|asan|package) ;;
  *) echo "build.sh: unknown preset '$preset' (known: release, ci, asan, package)" >&2; exit 2 ;;
esac
jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset "$preset" "$@" >/dev/null
cmake --build --preset "$preset" -j "$jobs"
