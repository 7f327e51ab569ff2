#pragma once

// Enum values and their names, written once per enum as a table, and read both ways.

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace deltabench {

/// Every value of the enum E with its name, in enumerator order.
template <typename E, std::size_t N>
using EnumNames = std::array<std::pair<E, const char*>, N>;

/// The name of `value` ("invalid(7)" for a value the table does not hold).
template <typename E, std::size_t N>
std::string NameOf(const EnumNames<E, N>& names, E value) {
  for (const auto& [v, text] : names) {
    if (v == value) return text;
  }
  return "invalid(" + std::to_string(static_cast<int>(value)) + ")";
}

/// Whether `value` is one of the table's.
template <typename E, std::size_t N>
bool Holds(const EnumNames<E, N>& names, E value) {
  for (const auto& entry : names) {
    if (entry.first == value) return true;
  }
  return false;
}

/// The value named `name`, if any.
template <typename E, std::size_t N>
std::optional<E> FindName(const EnumNames<E, N>& names, std::string_view name) {
  for (const auto& [value, text] : names) {
    if (name == text) return value;
  }
  return std::nullopt;
}

/// "a, b, c": the names, in order.
template <typename E, std::size_t N>
std::string NameList(const EnumNames<E, N>& names) {
  std::string out;
  for (const auto& entry : names) out += (out.empty() ? "" : ", ") + std::string(entry.second);
  return out;
}

/// The value named `name`; throws std::invalid_argument "unknown WHAT 'NAME' (expected a, b,
/// c)" for another name.
template <typename E, std::size_t N>
E ParseName(const EnumNames<E, N>& names, std::string_view name, const std::string& what) {
  if (const std::optional<E> value = FindName(names, name)) return *value;
  throw std::invalid_argument("unknown " + what + " '" + std::string(name) + "' (expected " +
                              NameList(names) + ")");
}

}  // namespace deltabench
