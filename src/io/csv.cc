#include "src/io/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace taskff {

std::size_t CsvTable::Column(const std::string& name, const std::string& what) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw std::invalid_argument(what + " has no column '" + name + "'");
}

CsvTable ParseCsv(const std::string& text, const std::string& what) {
  if (text.empty()) throw std::invalid_argument(what + " is empty");
  if (text.back() != '\n')
    throw std::invalid_argument(what + " is cut: its last line ends without a line break");
  CsvTable table;
  std::size_t start = 0;
  for (std::size_t line = 1; start < text.size(); ++line) {
    const std::size_t end = text.find('\n', start);
    std::vector<std::string> fields = SplitAt(text.substr(start, end - start), ',');
    start = end + 1;
    if (line == 1) {
      table.header = std::move(fields);
      continue;
    }
    if (fields.size() != table.header.size()) {
      throw std::invalid_argument(what + ": row " + std::to_string(line - 1) + " has " +
                                  std::to_string(fields.size()) + " fields, the header " +
                                  std::to_string(table.header.size()));
    }
    table.rows.push_back(std::move(fields));
  }
  return table;
}

double CsvNumber(const std::string& cell, const std::string& what) {
  if (cell == "inf") return INFINITY;
  if (cell == "-inf") return -INFINITY;
  if (cell == "nan") return NAN;
  double x = 0;
  if (!ParseDouble(cell, &x))
    throw std::invalid_argument(what + ": '" + cell + "' is not a number");
  return x;
}

CsvWriter::CsvWriter(std::string path, const std::vector<std::string>& header)
    : path_(std::move(path)), tmp_path_(path_ + ".tmp"), width_(header.size()) {
  file_ = OpenNewFile(tmp_path_, path_);
  for (std::size_t i = 0; i < header.size(); ++i) {
    std::fputs(header[i].c_str(), file_);
    std::fputc(i + 1 < header.size() ? ',' : '\n', file_);
  }
}

CsvWriter::~CsvWriter() {
  if (file_ != nullptr) {
    std::fclose(file_);
    std::remove(tmp_path_.c_str());  // never leave a partial file under a final name
  }
}

void CsvWriter::Row(const double* values) {
  for (std::size_t i = 0; i < width_; ++i) {
    std::fputs(FormatDouble(values[i]).c_str(), file_);
    std::fputc(i + 1 < width_ ? ',' : '\n', file_);
  }
}

void CsvWriter::Row(const std::vector<std::string>& fields) {
  if (fields.size() != width_)
    throw std::logic_error("CsvWriter: a row of " + std::to_string(fields.size()) + " fields for " +
                           std::to_string(width_) + " columns");
  for (std::size_t i = 0; i < width_; ++i) {
    std::fputs(fields[i].c_str(), file_);
    std::fputc(i + 1 < width_ ? ',' : '\n', file_);
  }
}

void CsvWriter::Close() {
  if (file_ == nullptr) return;
  const bool write_failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (write_failed || close_failed || std::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_path_.c_str());
    throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
  }
}

}  // namespace taskff
