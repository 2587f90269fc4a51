// A finished run read back from its folder (for comparisons, sweeps and reports): every file
// checked against the run's seal before it is believed (output_folder.h), its figures
// checked against one another (heldout.csv against summary.json's means).
#pragma once

#include <string>

#include "src/experiments/run_result.h"
#include "src/plants/trajectory.h"

namespace taskff {

/// A finished run's results read back from its folder (summary.json, curve.csv,
/// timing.json): checkpoints, online ‖Y‖, summary and timing. Every file is checked
/// against the run's seal first (ReadRunFile). Throws std::invalid_argument naming the
/// folder or the file if it is not a finished run's, or a file is missing, cut, changed or
/// malformed.
RunResult LoadRunResult(const std::string& dir);
/// The text of a file of a finished run's folder, checked against the run's seal before it
/// is believed (output_folder.h: ReadSealedFile); std::invalid_argument naming the folder
/// or the file otherwise.
std::string ReadRunFile(const std::string& dir, const std::string& name);

/// Whether a finished run recorded a file (a plant without a test motion records none).
bool RunHas(const std::string& dir, const std::string& name);
/// A recorded motion of a finished run (test_motion_learned.csv, test_motion_zero.csv),
/// checked against the seal.
Trajectory ReadRunMotion(const std::string& dir, const std::string& name);

}  // namespace taskff
