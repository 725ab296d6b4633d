#!/bin/sh
# Installs the Debian 12 packages gwot needs to build, test and benchmark, if any is missing.
# Idempotent and silent when everything is already installed. Run as root (or with sudo).
#   scripts/install-deps.sh            build, test and peer-benchmark dependencies
#   scripts/install-deps.sh --torch    also python3-torch (PyTorch peers of the RL benchmarks)
set -eu

PACKAGES="g++ cmake ninja-build pkg-config make
libeigen3-dev libbenchmark-dev doctest-dev
python3 python3-dev pybind11-dev python3-pytest python3-numpy python3-scipy python3-pot libopenblas0-pthread
python3-setuptools python3-wheel python3-build python3-venv
libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libopenmpi-dev openmpi-bin doxygen
clang-14 libclang-rt-14-dev libomp-14-dev python3-hypothesis"
for arg in "$@"; do
  case "$arg" in
    --torch) PACKAGES="$PACKAGES python3-torch" ;;
    *) echo "install-deps.sh: unknown option '$arg' (known: --torch)" >&2; exit 2 ;;
  esac
done

missing=""
for p in $PACKAGES; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
[ -z "$missing" ] && exit 0

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps.sh: missing packages:$missing; run as root to install them" >&2; exit 1
  fi
fi
echo "install-deps.sh: installing$missing"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
# shellcheck disable=SC2086
$SUDO apt-get install -y -qq --no-install-recommends $missing >/dev/null
echo "install-deps.sh: done"
