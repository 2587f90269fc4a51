// The experiment layer: what a researcher runs. A scene (scene.h) describes one
// experiment; a run (run.h) learns its task sequence and measures the held-out set
// (heldout_pool.h), writing checkpoints (checkpoint.h) and results (run_files.h,
// run_plots.h; a run read back: run_folder.h); a saved learner is restored from its state
// (saved_learner.h); comparisons (comparison.h) and sweeps (sweep.h) are many runs. The layer
// includes learners/, plants, numerics and io, never rendering or the program.
#pragma once

#include "src/experiments/checkpoint.h"
#include "src/experiments/comparison.h"
#include "src/experiments/report.h"
#include "src/experiments/run.h"
#include "src/experiments/run_files.h"
#include "src/experiments/run_folder.h"
#include "src/experiments/run_plots.h"
#include "src/experiments/run_result.h"
#include "src/experiments/saved_learner.h"
#include "src/experiments/scene.h"
#include "src/experiments/sweep.h"
#include "src/io/stop.h"
