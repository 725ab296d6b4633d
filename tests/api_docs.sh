#!/bin/sh
# The C++ API reference builds with no Doxygen warning (scripts/docs.sh: every public symbol
# documented). Skipped without doxygen, except under CI=true, where it is installed.
# usage: api_docs.sh SOURCE_DIR OUT_DIR
set -eu
if ! command -v doxygen >/dev/null 2>&1; then
  [ "${CI:-}" = "true" ] && { echo "api_docs: CI=true but doxygen is not installed" >&2; exit 1; }
  echo "api_docs: SKIP: doxygen is not installed (Debian package doxygen)"
  exit 0
fi
rm -rf "$2"
exec bash "$1/scripts/docs.sh" "$2"
