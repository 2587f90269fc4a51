// Plots with gnuplot (pngcairo): each plot is a script written next to its data and
// run in that folder, so a researcher can edit and rerun it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace taskff {

/// True if `gnuplot` runs.
bool GnuplotAvailable();

/// `text` as a gnuplot string literal: single-quoted (where gnuplot substitutes no
/// command and no macro), quotes doubled, control characters as spaces. Every string that
/// comes from a user (labels, titles, field names, values, file names) enters a script
/// through it, never as script text.
std::string GnuplotQuote(const std::string& text);

/// Writes dir/name.gp (the terminal and output lines are prepended) and runs gnuplot
/// on it in dir (no shell: the folder's name is not interpreted), producing dir/name.png. Returns
/// false (with a warning on stderr) if gnuplot is missing or fails; plots never fail a run.
bool Plot(const std::string& dir, const std::string& name, const std::string& script,
          int width = 900, int height = 560);
/// The colour of the i-th learner or run of a comparison's or a report's plots, the same in
/// every plot of it: twelve distinct colours ("rgb '#1b9e77'"; gnuplot's own cycle repeats
/// after eight). Index 0 is grey.
std::string SeriesColor(std::size_t i);
/// The files Plot writes for `name` (name.png, name.gp, name.gp.log), for an output's list.
std::vector<std::string> PlotFiles(const std::string& name);

}  // namespace taskff
