// The io layer (src/io/, library taskff_io), the bottom one: CSV, JSON, durable files,
// caches and plots; it includes nothing else of taskff's.
//
// CSV output with full precision and explicit non-finite values ("nan", "inf", "-inf");
// durable whole-file writes and the JSON caches of offline results.
//
// Written to `path.tmp` and renamed onto `path` by Close(), so a file that exists
// under its final name is complete.
#pragma once

#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "src/io/json_util.h"

namespace taskff {

/// Shortest decimal text that reads back to the same double; non-finite values as
/// nan, inf, -inf.
std::string FormatDouble(double x);
/// A count for a table: whole ("2990"), with thousands apart as 210 000 reads; NaN as "—".
std::string FormatCount(double x);

/// A finite number written whole, as strtod reads it ("0.5x", "", " 1", "1e400" and "nan"
/// are refused). Returns false, *out untouched, if not.
bool ParseDouble(const std::string& text, double* out);
/// The pieces of text between the separators (one piece for a text without any; an
/// empty text gives one empty piece).
std::vector<std::string> SplitAt(const std::string& text, char sep);
/// Numbers separated by `sep`, each parsed whole by ParseDouble. Throws
/// std::invalid_argument naming `what`, the entry (1-based) and its text; an empty text
/// is refused too.
std::vector<double> ParseNumberList(const std::string& text, char sep, const std::string& what);

/// The whole text of a file. Throws std::runtime_error naming it if it cannot be read.
std::string ReadTextFile(const std::string& path);

/// `s` as one shell word: single-quoted, each ' as '\''. Refuses (std::invalid_argument,
/// naming `what`) a text with a control character: a newline would end a line of a job
/// list, and the rest of it would run as a command of its own.
std::string ShellQuote(const std::string& s, const std::string& what = "a shell word");

/// A name safe in a file name: letters, digits and . _ = + - kept, anything else '-'.
std::string SafeName(const std::string& s);

/// SafeName as one folder name inside a parent: never empty, "." or ".." (a leading '_'
/// is added), so that out/<name> stays under out/.
std::string FolderName(const std::string& s);

/// Creates the folder (and parents) and checks that a file can be written in it.
/// Throws std::runtime_error naming the folder.
void EnsureWritableDir(const std::string& dir);

/// Writes a whole file so that a crash leaves either the old file or the new one: a
/// temporary in the same folder (of this process and thread), flushed and fsync'ed,
/// renamed, and the folder fsync'ed.
/// Throws std::runtime_error naming the file.
void WriteFileDurably(const std::string& path, const std::string& text);

/// Offline results cached in a JSON file {"key": key, …}. If the file exists, parses and
/// holds `key`, calls decode(the whole object) and returns true. A file that does not
/// parse or decode is reported on stderr (naming `what`) and counts as absent.
bool ReadJsonCache(const std::string& file, const Json& key, const std::string& what,
                   const std::function<void(const Json&)>& decode);
/// Writes payload with "key" added, durably (WriteFileDurably; the folder is created).
/// A cache that cannot be written costs a warning on stderr, never the results.
void WriteJsonCache(const std::string& file, const Json& key, Json payload,
                    const std::string& what);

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
