// A recorded motion: named columns sampled at the integrator's steps (t first).
#pragma once

#include <string>
#include <vector>

namespace taskff {

struct Trajectory {
  std::vector<std::string> columns;  // e.g. t, q1, q2, gamma1, gamma2, ...
  std::vector<double> values;        // row-major, rows() × columns.size()

  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  /// Index of a column; throws std::out_of_range naming the column if absent.
  std::size_t column(const std::string& name) const;
  double at(std::size_t row, std::size_t col) const { return values[row * columns.size() + col]; }
  /// One column as a vector.
  std::vector<double> Column(const std::string& name) const;
  void Clear() { values.clear(); }
};

/// Writes the trajectory as CSV with a header row; full double precision.
/// Throws std::runtime_error naming the file if it cannot be written.
void WriteTrajectoryCsv(const Trajectory& trajectory, const std::string& path);
/// Reads a file written by WriteTrajectoryCsv (the values round-trip exactly). Throws
/// std::runtime_error naming the file if it cannot be read, std::invalid_argument naming
/// it and the row if it is malformed (ParseTrajectoryCsv).
Trajectory ReadTrajectoryCsv(const std::string& path);
/// The same from the text of such a file, `what` naming it in messages: an empty or cut
/// text, a row of another width and a cell that is not a number are refused.
Trajectory ParseTrajectoryCsv(const std::string& text, const std::string& what);

/// Joint i's name (0-based) in plots of an arm of `links` links: the papers' shoulder and
/// elbow for two links, else shoulder, joint 2, joint 3, ….
std::string JointLabel(std::size_t i, std::size_t links);

}  // namespace taskff
