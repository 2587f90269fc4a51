#!/usr/bin/env bash
# The main job: installs what is missing, builds taskff, and runs the papers' main
# experiment — the Fig. 5 run of scenes/fig5.json: the adaptive affine RBF learner on the
# flexible arm, 500 chained random tasks, no prior model — into out/fig5 (curve.csv,
# heldout.csv, summary.json, learner_state.json, fig5–fig8 PNG plots).
# Extra arguments go to `taskff run` (e.g. --seed 2, --set learner.options.rho=1e-7).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset default
cmake --build --preset default -j "$(nproc)" --target taskff
./build/taskff run scenes/fig5.json --out out/fig5 "$@"
