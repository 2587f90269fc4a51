#!/usr/bin/env bash
# Installs what is missing, builds taskff and runs the whole test suite three ways:
#   1. the default build (RelWithDebInfo): every test;
#   2. the sanitizer build (AddressSanitizer + UndefinedBehaviorSanitizer): every test;
#   3. the libFuzzer targets for the scene parser and the state loader, FUZZ_SECONDS
#      (default 20) each, on a corpus seeded with the shipped scenes.
# Set TASKFF_QUICK=1 to run the first stage only.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset default
cmake --build --preset default -j "$(nproc)"
ctest --preset default
if [ "${TASKFF_QUICK:-0}" = 1 ]; then exit 0; fi
echo "== sanitizers (ASan + UBSan) =="
cmake --preset asan
cmake --build --preset asan -j "$(nproc)"
ctest --preset asan
echo "== fuzzing =="
bash tools/fuzz.sh
