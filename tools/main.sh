#!/usr/bin/env bash
# The main job: installs what is missing, builds taskff, and runs the papers' main
# experiment — the Fig. 5 run of scenes/fig5.json: the adaptive affine RBF learner on the
# flexible arm, 500 chained random tasks, no prior model — into out/fig5 (curve.csv,
# heldout.csv, summary.json, learner_state.json, fig5–fig8 PNG plots, motion_strip.png),
# then the learned test motion beside zero feedforward as a video, out/fig5/test_motion.mp4
# (where ffmpeg is installed).
# Extra arguments go to `taskff run` (e.g. --seed 2, --set learner.options.rho=1e-7).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cmake --preset default
cmake --build --preset default -j "$(nproc)" --target taskff
./build/taskff run scenes/fig5.json --out out/fig5 "$@"
if ./build/taskff render --help > /dev/null 2>&1; then  # a build without rendering has no render
  ./build/taskff render --state out/fig5/learner_state.json --side-by-side \
    --video out/fig5/test_motion.mp4 --out out/fig5/test_motion_frames
fi
