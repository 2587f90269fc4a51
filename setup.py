"""Builds the extension taskff._taskff with CMake (the project's own CMakeLists.txt, the
module's target only) for `pip install .`; everything else is in pyproject.toml. Debian
has no scikit-build-core, so this is setuptools' build_ext, running CMake and Ninja."""

import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeExtension(Extension):
    def __init__(self, name: str) -> None:
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    """Configures the project in build_temp and builds the target taskff_python."""

    def build_extension(self, ext: Extension) -> None:
        # TASKFF_CMAKE_BUILD: an existing CMake build folder of this tree (tools/test.sh gives
        # its own, so the module is not built twice); else a fresh one under build-python/.
        given = os.environ.get("TASKFF_CMAKE_BUILD")
        build = pathlib.Path(given or pathlib.Path(self.build_temp) / "cmake").resolve()
        build.mkdir(parents=True, exist_ok=True)
        if not (given and (build / "CMakeCache.txt").is_file()):
            generator = ["-G", "Ninja"] if shutil.which("ninja") else []
            subprocess.run(
                ["cmake", "-S", str(ROOT), "-B", str(build), *generator,
                 "-DCMAKE_BUILD_TYPE=RelWithDebInfo",
                 "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG",
                 "-DTASKFF_BUILD_TESTS=OFF", "-DTASKFF_BUILD_BENCHMARKS=OFF",
                 f"-DPython_EXECUTABLE={sys.executable}"],
                check=True)
        jobs = str(os.cpu_count() or 1)
        subprocess.run(["cmake", "--build", str(build), "--target", "taskff_python", "-j", jobs],
                       check=True)
        built = next((build / "python" / "taskff").glob("_taskff*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)
        models = target.parent / "models"  # the arm's model travels with the package
        models.mkdir(exist_ok=True)
        shutil.copy2(ROOT / "models" / "flexible_arm.xml", models / "flexible_arm.xml")


setup(ext_modules=[CMakeExtension("taskff._taskff")], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-python"}})  # beside CMake's build/, not in it
