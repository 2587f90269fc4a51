// Sealed JSON: a state file's envelope {"format", "version", "checksum", "payload"}, the
// checksum FNV-1a 64 of the payload's compact text, so that a file cut or changed is refused.
#pragma once

#include <string>

#include "src/io/json_parse.h"

namespace taskff {

/// A state file's envelope: {"format", "version", "checksum", "payload"}, the checksum
/// being FNV-1a 64 of the payload's compact text. Open() refuses another format, another
/// version, a truncated file and a checksum mismatch, each with a message naming `what`.
/// FNV-1a 64 of a text, as 16 hex digits (checksums, cache keys).
std::string Fnv1a64Hex(const std::string& text);

std::string SealJson(const std::string& format, int version, const Json& payload);
/// The payload of a sealed text; *checksum (if given) receives its checksum.
Json OpenSealedJson(const std::string& text, const std::string& format, int version,
                    const std::string& what, std::string* checksum = nullptr);

}  // namespace taskff
