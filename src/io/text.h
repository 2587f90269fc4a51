// Text: numbers written and read back exactly, lists split, names made safe for files and
// shells, and the one formatter of table cells. Part of the io layer (src/io/).
#pragma once

#include <string>
#include <vector>

namespace taskff {

/// Shortest decimal text that reads back to the same double; non-finite values as
/// nan, inf, -inf.
std::string FormatDouble(double x);
/// FormatDouble, or "" for NaN (a CSV's empty field: no number).
std::string FormatDoubleOrEmpty(double x);
/// The shortest text that reads back as x ("0.1", not FormatDouble's "0.10000000000000001"),
/// for messages; "nan", "inf", "-inf" as FormatDouble.
std::string FormatShortest(double x);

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

/// `s` as one shell word: single-quoted, each ' as '\''. Refuses (std::invalid_argument,
/// naming `what`) a text with a control character: a newline would end a line of a job
/// list, and the rest of it would run as a command of its own.
std::string ShellQuote(const std::string& s, const std::string& what = "a shell word");

/// A name safe in a file name: letters, digits and . _ = + - kept, anything else '-'.
std::string SafeName(const std::string& s);
/// Whether s is well-formed UTF-8 (no overlong forms, surrogates or code points past
/// U+10FFFF): what JSON strings, and so every name taskff writes, must be.
bool IsValidUtf8(const std::string& s);

/// SafeName as one folder name inside a parent: never empty, "." or ".." (a leading '_'
/// is added), so that out/<name> stays under out/.
std::string FolderName(const std::string& s);

/// The one formatter of table cells (Markdown tables, printed tables). NaN (a figure that
/// does not exist: a missing checkpoint) is "—", ±∞ "inf" and "-inf", in every form:
/// FormatFixed with `decimals` decimals ("44.11"), FormatSignificant with `digits`
/// significant digits ("115.2", "1e-05"), FormatCount whole, thousands apart ("210 000").
std::string FormatFixed(double x, int decimals);
std::string FormatSignificant(double x, int digits);
std::string FormatCount(double x);

/// A wall-clock duration for a progress line: "45 s", "3 min 20 s", "2 h 05 min" (rounded
/// down to its last unit; negative or NaN as "0 s").
std::string FormatDuration(double seconds);

/// The edit distance (insertions, deletions, substitutions; a transposition counts as one)
/// between two names, in bytes.
int EditDistance(const std::string& a, const std::string& b);
/// What an error about the unknown name `given` should add: "did you mean 'x'?" for the
/// closest of `names` within an edit distance of max(1, |given| / 3) (the closest few if
/// they tie), else "valid: a, b, …" (every name); empty when there are no names.
std::string Suggestion(const std::string& given, const std::vector<std::string>& names);

/// One word list for messages: "a", "a or b", "a, b or c".
std::string OneOf(const std::vector<std::string>& names);

}  // namespace taskff
