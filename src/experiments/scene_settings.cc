#include "src/experiments/scene_settings.h"

#include <stdexcept>
#include <utility>

#include "src/io/text.h"

namespace taskff {

void ApplySetting(Json* scene, const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument("set '" + assignment +
                                "': expected key=value, e.g. learner.options.rho=1e-6");
  }
  if (!IsValidUtf8(assignment))
    throw std::invalid_argument("set: an assignment that is not valid UTF-8");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  Json value;
  try {
    value = ParseJson(text, "set '" + assignment + "'");
  } catch (const JsonStructureError&) {  // too deep, a key twice: refused as it is
    throw;
  } catch (const std::invalid_argument&) {  // not JSON (and numbers out of range, 1e777)
    value = text;                           // a bare word is a string
  }
  Json* node = scene;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw std::invalid_argument("set '" + assignment + "': empty key in the path");
    if (!node->is_object()) {
      throw std::invalid_argument("set '" + assignment + "': '" + path.substr(0, start - 1) +
                                  "' is not an object");
    }
    if (dot == std::string::npos) {
      (*node)[key] = value;
      return;
    }
    node = &(*node)[key];
    if (node->is_null()) *node = Json::object();
    start = dot + 1;
  }
}

namespace {

// The key path of a setting "a.b=value" ("a.b"), "" if malformed (ApplySetting names it).
std::string SettingKey(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  return eq == std::string::npos ? "" : assignment.substr(0, eq);
}

// Whether a setting names `field` or a field around or inside it.
bool SettingTouches(const std::vector<std::string>& settings, const std::string& field) {
  for (const std::string& s : settings) {
    const std::string key = SettingKey(s);
    if (key == field || field.rfind(key + ".", 0) == 0 || key.rfind(field + ".", 0) == 0)
      return true;
  }
  return false;
}

// The integer at `*value` if it is one in (count, file_count], else nothing: the entries a
// shortened run cannot reach but the file's own count could.
bool Unreachable(const Json& value, long long count, long long file_count) {
  if (!value.is_number_integer() && !value.is_number_unsigned()) return false;
  const long long at = value.get<long long>();
  return at > count && at <= file_count;
}

// Removes the unreachable entries of an array (of indices, or of objects whose `key` is
// one); the dropped indices are appended to *dropped.
void DropUnreachable(Json* list, const std::string& key, long long count, long long file_count,
                     std::vector<long long>* dropped) {
  if (list == nullptr || !list->is_array()) return;
  Json kept = Json::array();
  for (const Json& entry : *list) {
    const Json* at = key.empty()                                ? &entry
                     : entry.is_object() && entry.contains(key) ? &entry.at(key)
                                                                : nullptr;
    if (at != nullptr && Unreachable(*at, count, file_count)) {
      dropped->push_back(at->get<long long>());
    } else {
      kept.push_back(entry);
    }
  }
  *list = std::move(kept);
}

// The member a.b of a JSON object, or nullptr.
template <class J>
J* Member(J* j, const std::string& a, const std::string& b = "") {
  if (!j->is_object() || !j->contains(a)) return nullptr;
  J* m = &j->at(a);
  if (b.empty()) return m;
  return m->is_object() && m->contains(b) ? &m->at(b) : nullptr;
}

}  // namespace

Json TaskCountOf(const Json& scene) {
  const Json* count = Member(&scene, "tasks", "count");
  return count ? *count : Json();
}

std::vector<std::string> ShortenToTaskCount(Json* scene, const Json& file_count_json,
                                            const std::vector<std::string>& settings) {
  std::vector<std::string> notices;
  const Json* set_count = Member(scene, "tasks", "count");
  const long long file_count = file_count_json.is_number_integer()
                                   ? file_count_json.get<long long>()
                               : file_count_json.is_null() ? 500  // ParseTasks' default
                                                           : -1;
  if (!SettingTouches(settings, "tasks.count") || set_count == nullptr ||
      !set_count->is_number_integer() || set_count->get<long long>() >= file_count) {
    return notices;
  }
  const long long count = set_count->get<long long>();
  struct Field {
    const char* name;  // as in messages
    Json* list;
    const char* key;  // the index inside each entry, "" for a list of indices
  };
  const Field fields[] = {{"heldout.at", Member(scene, "heldout", "at"), ""},
                          {"compare.table_at", Member(scene, "compare", "table_at"), ""},
                          {"events", Member(scene, "events"), "at"}};
  for (const Field& f : fields) {
    if (SettingTouches(settings, f.name)) continue;  // the user's own setting is checked as is
    std::vector<long long> dropped;
    DropUnreachable(f.list, f.key, count, file_count, &dropped);
    if (dropped.empty()) continue;
    std::string list;
    for (long long d : dropped) list += (list.empty() ? "" : ", ") + std::to_string(d);
    notices.push_back(std::string(f.name) + (f.key[0] ? " at " : " ") + list +
                      " dropped: beyond tasks.count = " + std::to_string(count) + " (set)");
  }
  return notices;
}

}  // namespace taskff
