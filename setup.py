"""Builds the extension fwuav._core with the project's CMake (see pyproject.toml).

    pip install --no-build-isolation .      # needs cmake, ninja or make, a C++20 compiler,
                                            # pybind11, Eigen, toml++, nlohmann-json, CLI11
Environment: FWUAV_CMAKE_ARGS (extra CMake arguments), FWUAV_BUILD_JOBS (default 2).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent
VERSION = re.search(r"project\(fwuav VERSION ([0-9.]+)",
                    (ROOT / "CMakeLists.txt").read_text()).group(1)


class CMakeBuild(build_ext):
    def build_extension(self, ext: Extension) -> None:
        build = Path(self.build_temp).resolve() / "cmake"
        build.mkdir(parents=True, exist_ok=True)
        args = ["-DCMAKE_BUILD_TYPE=Release", "-DFWUAV_WITH_PYTHON=ON", "-DFWUAV_WITH_MPI=OFF",
                "-DFWUAV_BUILD_TESTS=OFF", "-DFWUAV_BUILD_BENCH=OFF", "-DFWUAV_NATIVE=OFF",
                f"-DPython_EXECUTABLE={sys.executable}"]
        args += os.environ.get("FWUAV_CMAKE_ARGS", "").split()
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), *args], check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "fwuav_python", "-j",
                        os.environ.get("FWUAV_BUILD_JOBS", "2")], check=True)
        built = build / "python" / "fwuav"
        target = Path(self.get_ext_fullpath(ext.name)).parent
        target.mkdir(parents=True, exist_ok=True)
        for so in built.glob("_core*.so"):
            shutil.copy2(so, target / so.name)
        shutil.copy2(built / "_version.py", target / "_version.py")


setup(version=VERSION, ext_modules=[Extension("fwuav._core", sources=[])],
      cmdclass={"build_ext": CMakeBuild})
