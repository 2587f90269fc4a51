#!/usr/bin/env bash
# The main job: what the testbed is for, in one run. Installs what is missing, builds
# taskff, and runs on the same chained Fig. 5 tasks (seed 1) and held-out set:
#   the papers' learner        scenes/fig5.json        (adaptive affine RBF, 500 tasks)
#                              -> out/fig5/papers/
#   the least-squares learner  scenes/fig5_ls.json     (the same network, 1000 tasks)
#                              -> out/fig5/least_squares/
#   probed Gauss–Newton        scenes/fig5_probe.json  (the same network, 230 tasks of 13
#                              runs each: 12 probes measure every task's Jacobian)
#                              -> out/fig5/probed/
#   identify, then invert      scenes/fig5_identified.json  (a wrong model of the arm,
#                              identified from its runs, every task planned on it: 50 tasks)
#                              -> out/fig5/identified/
# (the first two one per core, then the third and the fourth on both), then `taskff report`:
# one table (R at every checkpoint, the learning runs spent, R within budgets of runs, the
# refinement R_j), R against the learning runs (runs_plot.png), the learning
# curves, the test motion with zero and each learner's feedforward, a motion strip and a
# video (out/fig5/report/test_motion.mp4, where ffmpeg is installed), into out/fig5/report/
# (a writer never writes into a folder of its inputs).
# Extra arguments go to every `taskff run` (e.g. --seed 2, --set heldout.count=100).
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
bash tools/configure.sh default
# The program and the Python package (build/python/taskff, for learners written in Python),
# which python3 -m taskff then finds from any folder (tools/python_site.sh: one path file).
cmake --build --preset default -j "$(nproc)" --target taskff taskff_python
bash tools/python_site.sh
start=$SECONDS
./build/taskff run scenes/fig5.json --out out/fig5/papers --threads 1 "$@" &
papers=$!
./build/taskff run scenes/fig5_ls.json --out out/fig5/least_squares --threads 1 "$@" &
least_squares=$!
status=0
wait $papers || status=$?
wait $least_squares || status=$?
if [ "$status" != 0 ]; then
  echo "tools/main.sh: a run failed (exit $status); its folder says why" >&2
  exit "$status"
fi
./build/taskff run scenes/fig5_probe.json --out out/fig5/probed --threads 2 "$@"
./build/taskff run scenes/fig5_identified.json --out out/fig5/identified --threads 2 "$@"
echo "== the four runs done in $((SECONDS - start)) s =="
./build/taskff report --out out/fig5/report --video out/fig5/report/test_motion.mp4 \
  papers=out/fig5/papers least_squares=out/fig5/least_squares probed=out/fig5/probed \
  identified=out/fig5/identified
echo "== the Python package is built: python3 -m taskff run SCENE (docs/python.md) =="
