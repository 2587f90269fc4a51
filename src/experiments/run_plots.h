// A run's plots: the learning curve (Fig. 5) with the held-out means and the scene's events,
// and, where a test motion was recorded, the feedforward and the joints' deformation
// (Figs. 6–8), a line per joint named by the recorded channels, T and the window of Y marked.
#pragma once

#include <string>
#include <vector>

#include "src/experiments/run_result.h"
#include "src/experiments/scene.h"

namespace taskff {

/// fig5_learning_curve.png and, when a test motion was recorded (its channels, t, q1 … qN,
/// gamma1 …, u1 …: motion_columns; none: empty), Figs. 6–8, per joint by the channels'
/// names, T (motion_time) marked.
void DrawRunPlots(const std::string& dir, const Scene& scene, const RunResult& result, int np,
                  const std::vector<std::string>& motion_columns, double motion_time);
/// The links of a recorded motion: its channels q1, q2, … (0 for none).
std::size_t LinksOf(const std::vector<std::string>& motion_columns);

}  // namespace taskff
