"""The setuptools side of the Python package: builds the extension with the project's CMake and
copies the package (pure-Python files and _gwot) into the wheel.

Environment:
  GWOT_CMAKE_BUILD_DIR  an existing or new CMake build directory to use (default: build/python
                        under the source tree). The test suite points it at its own build, so
                        the wheel reuses the objects it already compiled.
  GWOT_CMAKE_ARGS       extra configure arguments, e.g. "-DGWOT_NATIVE=ON" for a wheel tuned to
                        this CPU (the default is portable: GWOT_NATIVE=OFF).
  GWOT_BUILD_JOBS       parallel compile jobs (default: the number of CPUs).
"""
import os
import re
import shlex
import shutil
import subprocess
import sys

from setuptools import Distribution
from setuptools.command.build_ext import build_ext

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def project_version():
    """The version of the C++ library, from the top-level CMakeLists.txt's project()."""
    with open(os.path.join(SOURCE_DIR, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(gwot\s+VERSION\s+([0-9.]+)", f.read())
    if not m:
        raise RuntimeError("cmake_build: no 'project(gwot VERSION x.y.z' in CMakeLists.txt")
    return m.group(1)


class BinaryDistribution(Distribution):
    """The wheel holds a compiled module: tag it for this interpreter and platform."""

    def has_ext_modules(self):
        return True


def _run(cmd):
    print("cmake_build:", " ".join(shlex.quote(c) for c in cmd), flush=True)
    subprocess.run(cmd, check=True)


class BuildWithCMake(build_ext):
    """build_ext runs for a distribution with compiled modules: here it runs CMake instead."""

    def run(self):
        build_dir = os.environ.get("GWOT_CMAKE_BUILD_DIR") or os.path.join(SOURCE_DIR, "build", "python")
        build_dir = os.path.abspath(build_dir)
        if shutil.which("cmake") is None:
            raise RuntimeError("cmake_build: cmake is not installed (Debian: apt-get install cmake)")
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            args = ["-DCMAKE_BUILD_TYPE=Release", "-DGWOT_NATIVE=OFF", "-DGWOT_BUILD_PYTHON=ON",
                    "-DGWOT_BUILD_TESTS=OFF", "-DGWOT_BUILD_BENCHMARKS=OFF", "-DGWOT_BUILD_EXAMPLES=OFF",
                    "-DGWOT_BUILD_APP=OFF", f"-DPython_EXECUTABLE={sys.executable}"]
            if shutil.which("ninja"):
                args += ["-G", "Ninja"]
            args += shlex.split(os.environ.get("GWOT_CMAKE_ARGS", ""))
            _run(["cmake", "-S", SOURCE_DIR, "-B", build_dir] + args)
        jobs = os.environ.get("GWOT_BUILD_JOBS") or str(os.cpu_count() or 2)
        _run(["cmake", "--build", build_dir, "--target", "gwot_python", "gwot_python_files", "-j", jobs])
        package = os.path.join(build_dir, "libgwot", "python", "gwot")
        if not any(n.startswith("_gwot") and n.endswith(".so") for n in os.listdir(package)):
            raise RuntimeError(f"cmake_build: no compiled _gwot module in {package} (was the Python "
                               "module configured? pybind11-dev and python3-dev are needed)")
        target = os.path.join(self.build_lib, "gwot")
        if os.path.exists(target):
            shutil.rmtree(target)
        shutil.copytree(package, target, ignore=shutil.ignore_patterns("__pycache__"))
