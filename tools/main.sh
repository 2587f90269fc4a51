#!/usr/bin/env bash
# The main job: installs what is missing, builds taskff, and runs the papers' test
# motion (λ = [0°, 60°], ν = [70°, 105°]) with zero feedforward on the MuJoCo arm,
# writing its trajectory to out/test_motion.csv. (Later issues make this the papers'
# Fig. 5 learning run.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset default
cmake --build --preset default -j "$(nproc)" --target taskff
mkdir -p out
./build/taskff simulate --trajectory out/test_motion.csv "$@"
echo "main: trajectory written to out/test_motion.csv"
