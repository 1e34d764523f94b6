"""Builds the alm Python package with the project's CMake (target alm_python) and installs it.

    pip install --no-build-isolation .        # Debian's pip and setuptools, dependencies from scripts/bootstrap
"""
import os
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = os.path.dirname(os.path.abspath(__file__))


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = os.path.join(ROOT, "build", "pip")
        os.makedirs(build, exist_ok=True)
        configure = ["cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DALM_BUILD_TESTS=OFF", "-DALM_BUILD_BENCH=OFF",
                     "-DALM_BUILD_APP=OFF", "-DALM_BUILD_PYTHON=ON", f"-DPython_EXECUTABLE={sys.executable}"]
        subprocess.run(configure, check=True)
        jobs = str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", build, "--target", "alm_python", "--parallel", jobs], check=True)
        package = os.path.join(build, "python", "alm")
        built = [f for f in os.listdir(package) if f.startswith("_alm.") and f.endswith(".so")]
        if not built:
            raise RuntimeError("the CMake build made no alm._alm module")
        target = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        shutil.copyfile(os.path.join(package, built[0]), target)


# The package alm: its Python (python/package/alm) and the compiled part alm._alm, built by CMake.
setup(ext_modules=[Extension("alm._alm", sources=[])], cmdclass={"build_ext": CMakeBuild}, packages=["alm"],
      package_dir={"alm": "python/package/alm"}, package_data={"alm": ["_alm.pyi", "py.typed"]}, py_modules=[])
