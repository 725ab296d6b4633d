"""setuptools entry point of the Python package gwot: the build itself is CMake's
(libgwot/python/cmake_build.py); pyproject.toml holds the metadata."""
import os
import sys

from setuptools import setup

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "libgwot", "python"))
import cmake_build  # noqa: E402

setup(version=cmake_build.project_version(),
      cmdclass={"build_ext": cmake_build.BuildWithCMake},
      distclass=cmake_build.BinaryDistribution)
