// CSV output with full precision and explicit non-finite values ("nan", "inf", "-inf"),
// written to `path.tmp` and renamed onto `path` by Close(), so a file that exists under its
// final name is complete. Part of the io layer (src/io/, library taskff_io), the bottom one:
// CSV (csv.h), text (text.h), files (files.h), caches (cache.h), JSON (json_util.h) and
// plots (plot.h); it includes nothing else of taskff's.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "src/io/files.h"
#include "src/io/text.h"

namespace taskff {

class CsvWriter {
 public:
  /// Throws std::runtime_error naming the file if it cannot be opened.
  CsvWriter(std::string path, const std::vector<std::string>& header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// One row of header.size() numbers.
  void Row(const double* values);
  /// Flushes, closes and renames onto the final name.
  void Close();

 private:
  std::string path_;
  std::string tmp_path_;
  std::size_t width_;
  std::FILE* file_ = nullptr;
};

}  // namespace taskff
