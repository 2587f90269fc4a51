// CSV output with full precision and explicit non-finite values ("nan", "inf", "-inf"),
// written to `path.tmp` and renamed onto `path` by Close(), so a file that exists under its
// final name is complete; and CSV text read back checked, never guessed. Part of the io layer
// (src/io/, library taskff_io), the bottom one: CSV (csv.h), text (text.h), files (files.h), caches
// (cache.h), JSON (json_util.h) and plots (plot.h); it includes nothing else of taskff's.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "src/io/files.h"
#include "src/io/text.h"

namespace taskff {

/// A CSV text's header and rows, split at commas (taskff's own CSV files quote nothing).
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // each of header.size() fields
  /// The index of a column; std::invalid_argument naming `what` and the column if absent.
  std::size_t Column(const std::string& name, const std::string& what) const;
};

/// Parses a CSV text whole, `what` naming it in messages (std::invalid_argument): an empty
/// text ("is empty"), a last line without its line break ("is cut: its last line ends
/// without a line break", a file cut mid-write), and a row with another number of fields
/// than the header ("row N has M fields, the header K") are refused.
CsvTable ParseCsv(const std::string& text, const std::string& what);
/// A number of a CSV cell as FormatDouble writes it (nan, inf and -inf too); anything else
/// is std::invalid_argument naming `what` and the text.
double CsvNumber(const std::string& cell, const std::string& what);

class CsvWriter {
 public:
  /// Throws std::runtime_error naming the file if it cannot be opened.
  CsvWriter(std::string path, const std::vector<std::string>& header);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// One row of header.size() numbers.
  void Row(const double* values);
  /// One row of header.size() fields as written (no comma or line break in them).
  void Row(const std::vector<std::string>& fields);
  /// Flushes, closes and renames onto the final name.
  void Close();

 private:
  std::string path_;
  std::string tmp_path_;
  std::size_t width_;
  std::FILE* file_ = nullptr;
};

}  // namespace taskff
