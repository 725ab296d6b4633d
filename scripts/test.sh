#!/bin/sh
# Builds and runs the whole test suite: the CI build (warnings are errors) with every test,
# then the library tests once more under AddressSanitizer + UndefinedBehaviorSanitizer, built
# with clang, with a short run of every libFuzzer target (tests/fuzz, docs/reliability.md).
set -eu
cd "$(dirname "$0")/.."
start=$(date +%s)
echo "== build (ci preset: -Werror) =="
scripts/build.sh ci
echo "== tests =="
ctest --test-dir build/ci --output-on-failure -j 2
echo "== build (asan preset: clang, AddressSanitizer + UndefinedBehaviorSanitizer, fuzz targets) =="
scripts/build.sh asan
echo "== library tests and fuzz smoke runs under ASan + UBSan =="
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build/asan --output-on-failure -j 2
echo "== all tests passed in $(( $(date +%s) - start )) s =="
