#!/usr/bin/env bash
# Generates the libgwot API reference with Doxygen (docs/Doxyfile): OUT/html/index.html, OUT
# being build/docs unless given. Every public symbol must be documented: any Doxygen warning
# (an undocumented member, a broken reference) is printed and the script exits with status 1.
#   scripts/docs.sh [OUT]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
if ! command -v doxygen >/dev/null 2>&1; then
  echo "docs.sh: doxygen is not installed." >&2
  echo "  Debian/Ubuntu: apt-get install doxygen   (as root, or with sudo)" >&2
  exit 1
fi
out="$(mkdir -p "${1:-build/docs}" && cd "${1:-build/docs}" && pwd)"
warnings="$out/warnings.txt"
{ cat docs/Doxyfile; echo "OUTPUT_DIRECTORY = $out"; echo "WARN_LOGFILE = $warnings"; } | doxygen - >/dev/null
if [ -s "$warnings" ]; then
  echo "docs.sh: Doxygen warnings ($(wc -l < "$warnings")):" >&2
  cat "$warnings" >&2
  exit 1
fi
echo "API reference: $out/html/index.html (no warnings)"
