#include "src/trajectory.h"

#include <stdexcept>

#include "src/csv.h"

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

}  // namespace taskff
