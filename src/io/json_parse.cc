#include "src/io/json_parse.h"

#include <functional>
#include <string>
#include <vector>

#include "src/io/text.h"

namespace taskff {

namespace {

// The byte-order marks of the encodings JSON may not be read in.
bool StartsWithWideBom(const std::string& text) {
  static const std::string kBoms[] = {std::string("\x00\x00\xFE\xFF", 4),
                                      std::string("\xFF\xFE\x00\x00", 4), "\xFE\xFF", "\xFF\xFE"};
  for (const std::string& bom : kBoms)
    if (text.compare(0, bom.size(), bom) == 0) return true;
  return false;
}

// The structure seen so far while parsing: per open container, its keys (objects) and the
// key the parser is in, so that a duplicate is named by its path.
class StructureGuard {
 public:
  StructureGuard(const std::string& what, int max_depth) : what_(what), max_depth_(max_depth) {}

  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        if (static_cast<int>(open_.size()) >= max_depth_) {
          throw JsonStructureError(what_ + " nests arrays and objects deeper than " +
                                   std::to_string(max_depth_) + " (at " + Path() + ")");
        }
        open_.push_back({event == Json::parse_event_t::object_start, {}, ""});
        break;
      case Json::parse_event_t::key: {
        Open& o = open_.back();
        o.current = parsed.get<std::string>();
        if (!o.keys.insert(o.current).second)
          throw JsonStructureError(what_ + ": field '" + Path() + "' is given twice");
        break;
      }
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        open_.pop_back();
        break;
      case Json::parse_event_t::value:
        break;
    }
    return true;
  }

 private:
  struct Open {
    bool object;
    std::set<std::string> keys;
    std::string current;
  };
  std::string Path() const {
    std::string path;
    for (const Open& o : open_) {
      if (!o.object)
        path += "[]";
      else if (!o.current.empty())
        path += (path.empty() ? "" : ".") + o.current;
    }
    return path.empty() ? "the top" : path;
  }

  const std::string& what_;
  const int max_depth_;
  std::vector<Open> open_;
};

}  // namespace

Json ParseJson(const std::string& text, const std::string& what, const JsonLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw JsonStructureError(what + " has " + std::to_string(text.size()) +
                             " bytes, more than the limit of " + std::to_string(limits.max_bytes));
  }
  if (StartsWithWideBom(text)) {
    throw JsonStructureError(what +
                             " is UTF-16 or UTF-32 (it starts with a byte-order mark); JSON "
                             "is read as UTF-8");
  }
  StructureGuard guard(what, limits.max_depth);
  try {
    return Json::parse(text, std::ref(guard), /*allow_exceptions=*/true, limits.comments);
  } catch (const Json::exception& e) {  // syntax, invalid UTF-8, numbers beyond double range
    throw std::invalid_argument(what + " is not valid JSON: " + e.what());
  }
}

}  // namespace taskff
