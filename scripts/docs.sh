#!/usr/bin/env bash
# Generates the libgwot API reference with Doxygen: build/docs/html/index.html.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
if ! command -v doxygen >/dev/null 2>&1; then
  echo "docs.sh: doxygen is not installed." >&2
  echo "  Debian/Ubuntu: apt-get install doxygen   (as root, or with sudo)" >&2
  exit 1
fi
mkdir -p build/docs
doxygen docs/Doxyfile
echo "API reference: $root/build/docs/html/index.html"
