#include "src/io/csv.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace taskff {

CsvWriter::CsvWriter(std::string path, const std::vector<std::string>& header)
    : path_(std::move(path)), tmp_path_(path_ + ".tmp"), width_(header.size()) {
  file_ = std::fopen(tmp_path_.c_str(), "w");
  if (file_ == nullptr) {
    throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
  }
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
