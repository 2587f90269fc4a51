#include "src/plants/trajectory.h"

#include <cstdlib>
#include <fstream>
#include <sstream>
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
  std::ifstream in(path);
  if (!in) throw std::runtime_error("trajectory '" + path + "' cannot be opened");
  Trajectory t;
  std::string line;
  if (!std::getline(in, line) || line.empty())
    throw std::runtime_error("trajectory '" + path + "' has no header");
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ',');) t.columns.push_back(name);
  for (int number = 2; std::getline(in, line); ++number) {
    std::stringstream row(line);
    std::size_t n = 0;
    for (std::string cell; std::getline(row, cell, ','); ++n) {
      char* end = nullptr;
      t.values.push_back(std::strtod(cell.c_str(), &end));
      if (cell.empty() || *end != '\0') n = t.columns.size() + 1;  // reported below
    }
    if (n != t.columns.size()) {
      throw std::runtime_error("trajectory '" + path + "': line " + std::to_string(number) +
                               " is malformed");
    }
  }
  return t;
}

}  // namespace taskff
