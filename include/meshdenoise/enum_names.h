// Names of enum values as users type them (CLI, bench manifests, JSON, Python). Each enum's
// names are given once, beside the enum, by specialising EnumNames: names[i] is the name of the
// value whose underlying integer is i.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace meshdenoise {

template <class E>
struct EnumNames;  // static constexpr std::array<std::string_view, N> names;

/// The name of `value`; "(out of range)" for a value cast from an integer no name has.
template <class E>
constexpr std::string_view enum_name(E value) {
  const auto i = static_cast<std::size_t>(value);  // a negative value wraps to a large one
  return i < EnumNames<E>::names.size() ? EnumNames<E>::names[i] : "(out of range)";
}

/// The value named `name`, or nullopt.
template <class E>
constexpr std::optional<E> enum_from_name(std::string_view name) {
  const auto& names = EnumNames<E>::names;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

/// "a, b or c": the names of E for error messages.
template <class E>
std::string enum_names_text() {
  const auto& names = EnumNames<E>::names;
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

}  // namespace meshdenoise
