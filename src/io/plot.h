// Plots with gnuplot (pngcairo): each plot is a script written next to its data and
// run in that folder, so a researcher can edit and rerun it.
#pragma once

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
/// The files Plot writes for `name` (name.png, name.gp, name.gp.log), for an output's list.
std::vector<std::string> PlotFiles(const std::string& name);

}  // namespace taskff
