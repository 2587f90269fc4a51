#!/usr/bin/env bash
# Installs what is missing, builds taskff and runs the whole test suite four ways, the
# fast stages first (ccache, when installed, lets the EGL build reuse the default one's
# objects; precompiled headers parse Eigen, JSON and GoogleTest once per build):
#   1. the default build (RelWithDebInfo, OSMesa rendering): every test, then the Slurm
#      test (ctest -L slurm: a one-node Slurm on this machine runs a sweep's job array);
#   2. the EGL build (Mesa's surfaceless platform): the render tests (ctest -L render),
#      and the same frames from OSMesa, EGL surfaceless and EGL device, byte for byte;
#   3. the libFuzzer targets for the scene parser, the state loader and the command-line
#      lists, FUZZ_SECONDS (default 20) each, on a corpus seeded with the shipped scenes;
#   4. the sanitizer build (AddressSanitizer + UndefinedBehaviorSanitizer, -O1): every test.
# Set TASKFF_QUICK=1 to run the first stage only.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset default
start=$SECONDS
cmake --build --preset default -j "$(nproc)"
echo "default build: $((SECONDS - start)) s"
ctest --preset default
if [ "${TASKFF_QUICK:-0}" = 1 ]; then exit 0; fi
echo "== a sweep on a one-node Slurm (at ${SECONDS} s) =="
ctest --preset slurm
echo "== rendering under EGL (EGL_PLATFORM=surfaceless) (at ${SECONDS} s) =="
cmake --preset egl
cmake --build --preset egl -j "$(nproc)" --target renderer_test taskff
ctest --preset egl
frames=$(mktemp -d)
trap 'rm -rf "$frames"' EXIT
./build/taskff render --out "$frames/osmesa" --fps 4 --side-by-side --u 1,2,3,4,5,6,7,8,9,10,11,12
EGL_PLATFORM=surfaceless ./build-egl/taskff render --out "$frames/egl" --fps 4 --side-by-side \
  --u 1,2,3,4,5,6,7,8,9,10,11,12
TASKFF_EGL_PLATFORM=device ./build-egl/taskff render --out "$frames/egl_device" --fps 4 --side-by-side \
  --u 1,2,3,4,5,6,7,8,9,10,11,12
diff -r "$frames/osmesa" "$frames/egl" && diff -r "$frames/osmesa" "$frames/egl_device" &&
  echo "OSMesa, EGL surfaceless and EGL device frames are byte-identical"
echo "== fuzzing (at ${SECONDS} s) =="
bash tools/fuzz.sh
echo "== sanitizers (ASan + UBSan) (at ${SECONDS} s) =="
cmake --preset asan
cmake --build --preset asan -j "$(nproc)"
ctest --preset asan
echo "tools/test.sh: every stage passed in ${SECONDS} s"
