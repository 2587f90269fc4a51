// JSON as the program reads it (nlohmann's): the one alias Json, and a parser that refuses a
// text by its structure before it is built (size, nesting, duplicate keys, its encoding).
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace taskff {

using Json = nlohmann::json;

/// What a JSON text the program reads may be (docs/reliability.md: the limits): its size in
/// bytes and the nesting of its arrays and objects. The program's own files nest 6 deep.
struct JsonLimits {
  std::size_t max_bytes = std::size_t{2} << 30;  // state and checkpoint files: 2 GiB
  int max_depth = 64;
  bool comments = false;  // `//` and `/* */` comments (scene files)
};
/// A scene file's limits: 64 MiB (a million listed tasks) and comments.
inline constexpr JsonLimits kSceneJsonLimits{std::size_t{64} << 20, 64, true};

/// A JSON text refused for its structure (size, depth, a duplicate key, its encoding),
/// not its syntax.
struct JsonStructureError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Parses a JSON text within `limits`, refusing with std::invalid_argument naming `what`:
/// a text larger than max_bytes, nesting deeper than max_depth (before it is built: deep
/// JSON would exhaust the stack later), a key given twice in one object (named by its
/// path), a UTF-16 or UTF-32 text (by its byte-order mark; a UTF-8 one is skipped),
/// invalid UTF-8, numbers beyond the range of a double, and any other syntax error. The
/// structural refusals are JsonStructureError.
Json ParseJson(const std::string& text, const std::string& what, const JsonLimits& limits = {});

}  // namespace taskff
