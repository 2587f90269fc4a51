"""Builds the extension taskff._taskff with CMake (the project's own CMakeLists.txt, the
module's target only) for `pip install .`; everything else is in pyproject.toml. Debian
has no scikit-build-core, so this is setuptools' build_ext, running CMake and Ninja."""

import importlib.util
import os
import pathlib
import shutil
import subprocess
import sys
import sysconfig

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


def missing_for_build() -> list:
    """What this interpreter lacks to build and install taskff (empty: nothing)."""
    missing = [name for name in ("wheel", "numpy") if importlib.util.find_spec(name) is None]
    if not (pathlib.Path(sysconfig.get_paths()["include"]) / "Python.h").is_file():
        missing.append("its C headers (Python.h)")
    return missing


def check_interpreter() -> None:
    """Stops at once, the cause in the first line, where this interpreter cannot build taskff
    (pip's own message would be "invalid command 'bdist_wheel'" or a CMake error minutes in)."""
    missing = missing_for_build()
    if not missing:
        return
    sys.exit(
        f"taskff: cannot be built with {sys.executable}: it lacks {', '.join(missing)}.\n"
        "  Debian's interpreter has them (tools/setup.sh installs python3-wheel, python3-numpy,\n"
        "  python3-dev): /usr/bin/python3 -m venv --system-site-packages ~/taskff-venv &&\n"
        "  ~/taskff-venv/bin/pip install --no-build-isolation --no-index .\n"
        f"  Or give this one what it lacks: {sys.executable} -m pip install wheel numpy "
        "(and its development headers).")


def reusable_build() -> "pathlib.Path | None":
    """build/ of this tree when it was configured for this interpreter (or the one this
    virtual environment is made from): its module is built already."""
    cache = ROOT / "build" / "CMakeCache.txt"
    if not cache.is_file():
        return None
    for line in cache.read_text(errors="replace").splitlines():
        if line.startswith(("Python_EXECUTABLE:", "_Python_EXECUTABLE:")):
            configured = os.path.realpath(line.split("=", 1)[1].strip())
            ours = os.path.realpath(getattr(sys, "_base_executable", sys.executable))
            return ROOT / "build" if configured == ours else None
    return None


class CMakeExtension(Extension):
    def __init__(self, name: str) -> None:
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    """Configures the project in build_temp and builds the target taskff_python."""

    def build_extension(self, ext: Extension) -> None:
        # TASKFF_CMAKE_BUILD: an existing CMake build folder of this tree (tools/test.sh gives
        # its own, so the module is not built twice); else a fresh one under build-python/.
        given = os.environ.get("TASKFF_CMAKE_BUILD")
        if not given and reusable_build() is not None:
            given = str(reusable_build())
            print(f"taskff: reusing the CMake build {given} (configured for this Python)",
                  file=sys.stderr)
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


check_interpreter()
setup(ext_modules=[CMakeExtension("taskff._taskff")], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-python"}})  # beside CMake's build/, not in it
