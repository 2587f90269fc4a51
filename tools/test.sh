#!/usr/bin/env bash
# Installs what is missing, checks the formatting, builds taskff and runs the whole test
# suite four ways, the fast stages first and no build twice (ccache, when installed,
# makes a rebuild compile only what changed; precompiled headers parse Eigen, JSON and
# GoogleTest once per build):
#   1. the default build (RelWithDebInfo, OSMesa rendering): every test (the Python
#      module's too, ctest -L python); the Python package installed with pip into a fresh
#      venv and imported from elsewhere, and mypy on it; then the Slurm
#      test (ctest -L slurm: a one-node Slurm on this machine runs a sweep's job array);
#   2. EGL (Mesa's surfaceless platform), chosen at run time in the same build: the
#      render tests again, and the same frames from OSMesa, EGL surfaceless and EGL
#      device, byte for byte;
#   3. the sanitizer build (AddressSanitizer + UndefinedBehaviorSanitizer, clang, -O1),
#      which builds the libFuzzer targets too: the scene reader, the state loader, the
#      checkpoint reader, the command-line lists and the readers of taskff's own folders,
#      FUZZ_SECONDS (default 12) each, on a corpus seeded with the shipped scenes and a
#      run's files; then the tests of that build under the sanitizers: all but the plants'
#      and the learners' unit tests (the learners run through the experiments' and the
#      program's tests) and the end-to-end kills and resumes (label e2e), so that CI stays
#      within 15 minutes; the soak test too, so that LeakSanitizer checks every taskff
#      that exits.
# Set TASKFF_QUICK=1 to run the first stage only.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
echo "== formatting: .clang-format (Google, 100 columns) on every C++ file =="
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  git ls-files -z '*.h' '*.cc' | xargs -0 clang-format --dry-run --Werror
  echo "== sizes: no file of src/ or learners/ over 450 lines, no function over 60 =="
  python3 tools/sizes.py
fi
bash tools/configure.sh default
start=$SECONDS
cmake --build --preset default -j "$(nproc)"
echo "default build: $((SECONDS - start)) s"
compgen -G "build/python/taskff/_taskff*.so" > /dev/null ||
  { echo "tools/test.sh: the Python module was not built (pybind11-dev, python3-dev)"; exit 1; }
ctest --preset default
echo "== the Python package: pip install . into a fresh venv, import it elsewhere, mypy (at ${SECONDS} s) =="
package=$(mktemp -d)
/usr/bin/python3 -m venv --system-site-packages "$package/V"
# The module built above is installed, not built again (setup.py: TASKFF_CMAKE_BUILD).
TASKFF_CMAKE_BUILD="$PWD/build" "$package/V/bin/pip" install --quiet --no-build-isolation --no-index .
(cd "$package" && "$package/V/bin/python" -c \
  'import taskff; print("taskff", taskff.__version__, "imports from", taskff.__file__)')
rm -rf "$package" build-python src/python/taskff.egg-info
/usr/bin/python3 -m mypy --config-file pyproject.toml src/python/taskff tools/model_error.py \
  tools/real_arm_effects.py tools/heldout_subset.py tools/new_learner.py tools/sizes.py \
  tools/hinge_rows.py
if [ "${TASKFF_QUICK:-0}" = 1 ]; then exit 0; fi
echo "== a sweep on a one-node Slurm (at ${SECONDS} s) =="
ctest --preset slurm
echo "== rendering under EGL (EGL_PLATFORM=surfaceless) (at ${SECONDS} s) =="
# Both backends are in every build; TASKFF_GL_BACKEND picks one at run time, so the EGL
# stage reruns the render tests and compares frames without building anything again.
ctest --preset render_egl
frames=$(mktemp -d)
trap 'rm -rf "$frames"' EXIT
u=1,2,3,4,5,6,7,8,9,10,11,12
TASKFF_GL_BACKEND=osmesa ./build/taskff render --out "$frames/osmesa" --fps 4 --side-by-side --u $u
TASKFF_GL_BACKEND=egl EGL_PLATFORM=surfaceless ./build/taskff render --out "$frames/egl" --fps 4 --side-by-side --u $u
TASKFF_GL_BACKEND=egl TASKFF_EGL_PLATFORM=device ./build/taskff render --out "$frames/egl_device" --fps 4 \
  --side-by-side --u $u
diff -r "$frames/osmesa" "$frames/egl" && diff -r "$frames/osmesa" "$frames/egl_device" &&
  echo "OSMesa, EGL surfaceless and EGL device frames are byte-identical"
echo "== the sanitizer build (ASan + UBSan, clang, with the libFuzzer targets) (at ${SECONDS} s) =="
bash tools/configure.sh asan
cmake --build --preset asan -j "$(nproc)"
echo "== fuzzing (at ${SECONDS} s) =="
FUZZ_PRESET=asan FUZZ_SECONDS=${FUZZ_SECONDS:-12} bash tools/fuzz.sh
echo "== every test under the sanitizers (at ${SECONDS} s) =="
ctest --preset asan
echo "tools/test.sh: every stage passed in ${SECONDS} s"
