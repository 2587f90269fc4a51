// `taskff report`: finished runs of the same tasks side by side (the main job's last
// step, tools/main.sh): the table and plots of src/experiments/report.h, and where the
// render library is built, a motion strip with a row per run and zero feedforward, and
// a video with a panel per run and zero feedforward.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

struct ReportArgs {
  std::string out;
  std::vector<std::string> runs;  // LABEL=DIR
  std::string video;              // "" = none
  std::string cache;
};

void AddReport(CLI::App& app, ReportArgs* a);
int RunReport(const ReportArgs& a);
