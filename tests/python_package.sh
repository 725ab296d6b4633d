#!/bin/sh
# The Python package as a user installs it: builds the wheel (python3 -m build --wheel
# --no-isolation), installs it into a fresh venv (--system-site-packages, for numpy, scipy and
# POT from Debian) with pip and no package index, checks the installed metadata, and runs the
# Python tests against the installed package, not the build tree. Then the same with
# `pip install --no-build-isolation <source>` into a second venv.
# Both builds reuse BUILD_DIR's compiled objects (GWOT_CMAKE_BUILD_DIR, libgwot/python/cmake_build.py).
# usage: python_package.sh BUILD_DIR SOURCE_DIR PYTHON
set -eu
build="$1"
src="$2"
py="$3"
work="$(mktemp -d "${TMPDIR:-/tmp}/gwot-wheel.XXXXXX")"
trap 'rm -rf "$work"' EXIT
export GWOT_CMAKE_BUILD_DIR="$build"
export PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1
for module in build venv ensurepip; do
  if ! "$py" -c "import $module" 2>/dev/null; then
    why="$py cannot import $module (install the Debian packages python3-build and python3-venv)"
    [ "${CI:-}" = "true" ] && { echo "python_package: CI=true: $why" >&2; exit 1; }
    echo "python_package: SKIP: $why"
    exit 0
  fi
done
version="$(sed -n 's/^project(gwot VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")"

echo "== wheel =="
"$py" -m build --wheel --no-isolation --outdir "$work/dist" "$src" > "$work/build.log" 2>&1 ||
  { cat "$work/build.log"; exit 1; }
wheel="$(ls "$work"/dist/gwot-"$version"-*.whl)"
echo "built $(basename "$wheel")"

check_install() {  # check_install VENV: the installed gwot is the venv's, with the library's version
  cd "$work"
  "$1/bin/python" - "$1" "$version" <<'PY'
import sys, importlib.metadata as md
import gwot
venv, version = sys.argv[1], sys.argv[2]
assert gwot.__file__.startswith(venv), f"gwot imported from {gwot.__file__}, not from {venv}"
assert gwot.__version__ == version == md.version("gwot"), (gwot.__version__, md.version("gwot"), version)
print(f"gwot {gwot.__version__} installed in {venv}")
PY
}

"$py" -m venv --system-site-packages "$work/venv"
"$work/venv/bin/python" -m pip install -q --no-deps "$wheel"
check_install "$work/venv"
echo "== tests/python against the installed wheel =="
cd "$work" && env -u PYTHONPATH "$work/venv/bin/python" -m pytest -q -p no:cacheprovider "$src/tests/python"

echo "== pip install --no-build-isolation SOURCE =="
"$py" -m venv --system-site-packages "$work/venv2"
"$work/venv2/bin/python" -m pip install -q --no-deps --no-build-isolation "$src" > "$work/pip.log" 2>&1 ||
  { cat "$work/pip.log"; exit 1; }
check_install "$work/venv2"
echo "python package: OK"
