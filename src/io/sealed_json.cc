#include "src/io/sealed_json.h"

#include <cstdint>
#include <cstdio>
#include <stdexcept>

namespace taskff {

std::string Fnv1a64Hex(const std::string& text) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

std::string SealJson(const std::string& format, int version, const Json& payload) {
  const std::string text = payload.dump();
  // The payload is written as the exact text that was checksummed.
  return "{\"format\":" + Json(format).dump() + ",\"version\":" + std::to_string(version) +
         ",\"checksum\":\"" + Fnv1a64Hex(text) + "\",\"payload\":" + text + "}\n";
}

Json OpenSealedJson(const std::string& text, const std::string& format, int version,
                    const std::string& what, std::string* checksum) {
  Json j;
  try {
    j = ParseJson(text, what);
  } catch (const JsonStructureError&) {  // size, depth, keys, encoding: named as they are
    throw;
  } catch (const std::invalid_argument&) {  // parse errors, numbers out of range (1e777)
    throw std::invalid_argument(what + " is truncated or corrupt (not valid JSON)");
  }
  if (!j.is_object() || !j.contains("format") || j["format"] != format) {
    throw std::invalid_argument(what + " is not a " + format + " file");
  }
  if (!j.contains("version") || j["version"] != version) {
    throw std::invalid_argument(what + " has format version " + j.value("version", Json()).dump() +
                                "; this taskff reads version " + std::to_string(version));
  }
  if (!j.contains("payload") || !j.contains("checksum") || !j["checksum"].is_string()) {
    throw std::invalid_argument(what + " is truncated or corrupt (no payload or checksum)");
  }
  // The payload's text in the file, exactly as written.
  const std::size_t start = text.find("\"payload\":");
  const std::size_t end = text.find_last_of('}');
  const std::string payload =
      start == std::string::npos || end == std::string::npos || end <= start + 10
          ? std::string()
          : text.substr(start + 10, end - start - 10);
  if (Fnv1a64Hex(payload) != j["checksum"].get<std::string>()) {
    throw std::invalid_argument(what + " is corrupt: its checksum does not match its contents");
  }
  if (checksum != nullptr) *checksum = j["checksum"].get<std::string>();
  return j["payload"];
}

}  // namespace taskff
