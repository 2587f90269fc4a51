// The names of enumerators, for files, messages and Python: one table per enum, declared
// beside the enum ({value, "name"} for every enumerator), and these three functions over it
// instead of a switch per enum.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

namespace taskff {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// The name of `value` in `table` ("unknown" if the table lacks it).
template <class E, std::size_t N>
constexpr const char* NameOf(E value, const EnumName<E> (&table)[N]) {
  for (const EnumName<E>& entry : table)
    if (entry.value == value) return entry.name;
  return "unknown";
}

/// The value named `name` in `table`, if any.
template <class E, std::size_t N>
std::optional<E> ValueOf(const std::string& name, const EnumName<E> (&table)[N]) {
  for (const EnumName<E>& entry : table)
    if (name == entry.name) return entry.value;
  return std::nullopt;
}

/// The names of `table` for a message: "a, b or c".
template <class E, std::size_t N>
std::string NamesOf(const EnumName<E> (&table)[N]) {
  std::string names;
  for (std::size_t i = 0; i < N; ++i)
    names += (i == 0 ? "" : i + 1 == N ? " or " : ", ") + std::string(table[i].name);
  return names;
}

}  // namespace taskff
