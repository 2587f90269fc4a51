#!/usr/bin/env bash
# Installs what is missing, builds taskff and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset default
cmake --build --preset default -j "$(nproc)"
ctest --preset default
