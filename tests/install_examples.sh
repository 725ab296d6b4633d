#!/bin/sh
# Installs the build tree into a temporary prefix, then configures and builds examples/ as a
# project of its own against the installed package and runs every example
# (find_package(gwot) + gwot::gwot). Catches a broken export or a missing installed file.
# usage: install_examples.sh BUILD_DIR SOURCE_DIR
set -eu
build="$1"
src="$2"
work="$(mktemp -d "${TMPDIR:-/tmp}/gwot-install.XXXXXX")"
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
test -f "$work/prefix/lib/cmake/gwot/gwotConfig.cmake" || { echo "gwotConfig.cmake not installed" >&2; exit 1; }
test -f "$work/prefix/lib/pkgconfig/gwot.pc" || { echo "gwot.pc not installed" >&2; exit 1; }
gen=""
command -v ninja >/dev/null 2>&1 && gen="-G Ninja"
# shellcheck disable=SC2086
cmake -S "$src/examples" -B "$work/examples" $gen -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/examples" >/dev/null
for dir in "$src"/examples/*/; do
  name="$(basename "$dir")"
  echo "== example $name =="
  case "$name" in
    graph_matching) "$work/examples/$name/$name" --help ;;
    *) "$work/examples/$name/$name" ;;
  esac
done
# The static library links too: a two-line consumer of gwot::gwot_static.
mkdir -p "$work/static_consumer"
cat > "$work/static_consumer/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.20)
project(static_consumer LANGUAGES CXX)
find_package(gwot 0.1 CONFIG REQUIRED)
add_executable(static_consumer main.cpp)
target_link_libraries(static_consumer PRIVATE gwot::gwot_static)
CM
cat > "$work/static_consumer/main.cpp" <<'CPP'
#include <gwot/gwot.hpp>
int main() {
  gwot::Matrix<double> C(2, 2);
  C << 1, 0, 0, 1;
  return gwot::linear_sum_assignment(C).cost == 0.0 ? 0 : 1;
}
CPP
# shellcheck disable=SC2086
cmake -S "$work/static_consumer" -B "$work/static_consumer/build" $gen -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/static_consumer/build" >/dev/null
"$work/static_consumer/build/static_consumer"
echo "install and examples: OK"
