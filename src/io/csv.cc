#include "src/io/csv.h"

#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace taskff {

bool ParseDouble(const std::string& text, double* out) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0]))) return false;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(x)) return false;
  *out = x;
  return true;
}

std::vector<std::string> SplitAt(const std::string& text, char sep) {
  std::vector<std::string> pieces;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find(sep, start)) != std::string::npos; start = end + 1)
    pieces.push_back(text.substr(start, end - start));
  pieces.push_back(text.substr(start));
  return pieces;
}

std::vector<double> ParseNumberList(const std::string& text, char sep, const std::string& what) {
  if (text.empty()) throw std::invalid_argument(what + " is empty");
  std::vector<double> values;
  for (const std::string& item : SplitAt(text, sep)) {
    double x = 0;
    if (!ParseDouble(item, &x)) {
      throw std::invalid_argument(what + ": entry " + std::to_string(values.size() + 1) + " '" +
                                  item + "' is not a finite number");
    }
    values.push_back(x);
  }
  return values;
}

std::string FormatDouble(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[32];
  // %.17g always reads back exactly; it is longer than needed but portable.
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

std::string FormatCount(double x) {
  if (std::isnan(x)) return "—";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f", x);
  std::string digits = buffer, grouped;
  const std::size_t sign = digits[0] == '-' ? 1 : 0;
  for (std::size_t i = sign; i < digits.size(); ++i) {
    if (i > sign && (digits.size() - i) % 3 == 0 && digits.size() - sign > 4) grouped += ' ';
    grouped += digits[i];
  }
  return digits.substr(0, sign) + grouped;
}

void EnsureWritableDir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string probe = dir + "/.taskff_write_test";
  std::ofstream out(probe);
  if (ec || !out) {
    throw std::runtime_error("output folder '" + dir + "' cannot be written" +
                             (ec ? ": " + ec.message() : std::string()));
  }
  out.close();
  std::remove(probe.c_str());
}

bool ReadJsonCache(const std::string& file, const Json& key, const std::string& what,
                   const std::function<void(const Json&)>& decode) {
  std::ifstream in(file);
  if (!in) return false;
  try {
    Json j;
    in >> j;
    if (j.at("key") != key) return false;
    decode(j);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s cache '%s' is unreadable (%s): recomputing\n", what.c_str(),
                 file.c_str(), e.what());
    return false;
  }
  return true;
}

void WriteJsonCache(const std::string& file, const Json& key, Json payload,
                    const std::string& what) {
  try {
    EnsureWritableDir(std::filesystem::path(file).parent_path().string());
    payload["key"] = key;
    WriteFileDurably(file, payload.dump());
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "warning: cannot write the %s cache (%s); the results are kept in memory\n",
                 what.c_str(), e.what());
  }
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string ShellQuote(const std::string& s, const std::string& what) {
  std::string q = "'";
  for (const char ch : s) {
    if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
      throw std::invalid_argument(what + " '" + s +
                                  "' holds a control character (a newline, a tab, …)");
    }
    q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  }
  return q + "'";
}

std::string FolderName(const std::string& s) {
  const std::string safe = SafeName(s);
  return safe.find_first_not_of('.') == std::string::npos ? "_" + safe : safe;
}

std::string SafeName(const std::string& s) {
  std::string out;
  for (char ch : s)
    out += std::isalnum(static_cast<unsigned char>(ch)) || std::strchr("._=+-", ch) ? ch : '-';
  return out;
}

void WriteFileDurably(const std::string& path, const std::string& text) {
  // A temporary of this machine, process and thread: several runs, threads and machines
  // sharing a folder may write one file (the last rename wins; no file is ever torn).
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  std::ostringstream tmp_name;
  tmp_name << path << ".tmp." << host << "." << getpid() << "." << std::this_thread::get_id();
  const std::string tmp = tmp_name.str();
  auto fail = [&](const char* what) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write '" + path + "' (" + what + "): " + why);
  };
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (file == nullptr) fail("open");
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const bool flushed = std::fflush(file) == 0 && fsync(fileno(file)) == 0;
  if (std::fclose(file) != 0 || !written || !flushed) fail("write");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename");
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  const int fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    fsync(fd);  // the rename itself is durable only once the folder is
    close(fd);
  }
}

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
