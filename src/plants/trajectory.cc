#include "src/plants/trajectory.h"

#include <stdexcept>

#include "src/io/csv.h"

namespace taskff {

std::size_t Trajectory::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return i;
  }
  throw std::out_of_range("trajectory has no column '" + name + "'");
}

std::vector<double> Trajectory::Column(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < out.size(); ++r) out[r] = at(r, c);
  return out;
}

void WriteTrajectoryCsv(const Trajectory& trajectory, const std::string& path) {
  CsvWriter csv(path, trajectory.columns);
  for (std::size_t r = 0; r < trajectory.rows(); ++r) {
    csv.Row(&trajectory.values[r * trajectory.columns.size()]);
  }
  csv.Close();
}

Trajectory ReadTrajectoryCsv(const std::string& path) {
  return ParseTrajectoryCsv(ReadTextFile(path), "trajectory '" + path + "'");
}

Trajectory ParseTrajectoryCsv(const std::string& text, const std::string& what) {
  const CsvTable csv = ParseCsv(text, what);
  Trajectory t;
  t.columns = csv.header;
  t.values.reserve(csv.rows.size() * csv.header.size());
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    for (const std::string& cell : csv.rows[r])
      t.values.push_back(CsvNumber(cell, what + ": row " + std::to_string(r + 1)));
  }
  return t;
}

std::string JointLabel(std::size_t i, std::size_t links) {
  if (i == 0) return "shoulder";
  return links == 2 ? "elbow" : "joint " + std::to_string(i + 1);
}

}  // namespace taskff
