#include "src/io/text.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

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

std::string FormatDoubleOrEmpty(double x) { return std::isnan(x) ? "" : FormatDouble(x); }

std::string FormatShortest(double x) {
  if (!std::isfinite(x)) return FormatDouble(x);
  char buffer[32];
  if (x == std::floor(x) && std::abs(x) < 1e15) {  // an integer: its digits, never 1e+01
    std::snprintf(buffer, sizeof buffer, "%.0f", x);
    return buffer;
  }
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, x);
    if (std::strtod(buffer, nullptr) == x) break;
  }
  return buffer;
}

namespace {

// A table cell's text for a non-finite x (and false for a finite one).
bool NonFiniteCell(double x, std::string* text) {
  if (std::isfinite(x)) return false;
  *text = std::isnan(x) ? "—" : x > 0 ? "inf" : "-inf";
  return true;
}

// x by a printf conversion with a precision ("%.*f", "%.*g"), a non-finite x as a cell.
std::string FormatWith(const char* format, int precision, double x) {
  std::string text;
  if (NonFiniteCell(x, &text)) return text;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, precision, x);
  return buffer;
}

}  // namespace

std::string FormatFixed(double x, int decimals) { return FormatWith("%.*f", decimals, x); }

std::string FormatSignificant(double x, int digits) { return FormatWith("%.*g", digits, x); }

std::string FormatCount(double x) {
  std::string text;
  if (NonFiniteCell(x, &text)) return text;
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

bool IsValidUtf8(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    // The length of the sequence and the range of its second byte (RFC 3629, table 3-7).
    int n = 0;
    unsigned char lo = 0x80, hi = 0xBF;
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    if (i + static_cast<std::size_t>(n) >= s.size()) return false;  // cut short
    for (int k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + static_cast<std::size_t>(k)]);
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return false;
    }
    i += static_cast<std::size_t>(n) + 1;
  }
  return true;
}

namespace {
std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}
}  // namespace

int EditDistance(const std::string& a, const std::string& b) {
  // Optimal string alignment distance: Levenshtein with adjacent transpositions.
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

std::string Suggestion(const std::string& given, const std::vector<std::string>& names) {
  if (names.empty()) return "";
  if (given.size() > 256) return "valid: " + Join(names);  // no quadratic work on a huge name
  const int limit = std::max(1, static_cast<int>(given.size()) / 3);
  int best = limit + 1;
  std::vector<std::string> closest;
  for (const std::string& name : names) {
    if (name.size() > 256) continue;
    const int d = EditDistance(given, name);
    if (d < best) {
      best = d;
      closest = {name};
    } else if (d == best && d <= limit) {
      closest.push_back(name);
    }
  }
  if (best > limit) return "valid: " + Join(names);
  std::string out = "did you mean ";
  for (std::size_t i = 0; i < closest.size() && i < 3; ++i)
    out += (i ? (i + 1 == closest.size() || i == 2 ? " or '" : ", '") : "'") + closest[i] + "'";
  return out + "?";
}

std::string OneOf(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

std::string FormatDuration(double seconds) {
  const long s = seconds > 0 ? static_cast<long>(std::min(seconds, 1e9)) : 0;
  char buf[48];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%ld s", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%ld min %ld s", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", s / 3600, (s / 60) % 60);
  }
  return buf;
}

}  // namespace taskff
