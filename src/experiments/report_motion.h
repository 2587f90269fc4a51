// A report's test motion (taskff report; the papers' Figs. 6–8 side by side): the motion of
// the test task with zero feedforward and with each run's, read from the runs' folders —
// test_motion.csv (t, then per motion the feedforward u and the deformations q − γ of every
// joint) and test_motion.png (the feedforward above, the last joint's deformation below, T
// and the window of Y marked, the task in degrees in the title).
#pragma once

#include <string>
#include <vector>

namespace taskff {

/// Writes them into dir for the runs in run_dirs, labelled by labels; nothing if a run
/// recorded no test motion (a plant without one). std::invalid_argument if the runs' arms
/// differ in their links.
void WriteReportTestMotion(const std::string& dir, const std::vector<std::string>& labels,
                           const std::vector<std::string>& run_dirs);

}  // namespace taskff
