#pragma once
// Every enum of the options has one name table next to it (Ceres' XToString / StringToX):
// to_string(E) and parse(std::string_view, E*) read it, and so do the option descriptions
// (engine/fields.hpp), which give the study file's choices. A new value is added to the enum and to
// its table, nowhere else.
#include <concepts>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace hmco {

// One row of an enum's name table.
template <class E>
struct EnumName {
  E value;
  std::string_view name;  // as the study file writes it
};

// An enum with a name table: `enum_names(E)` (found by argument-dependent lookup) returns it.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  { enum_names(e) } -> std::convertible_to<std::span<const EnumName<E>>>;
};

// The name of `value`; "unknown" for a value outside the table (an integer cast to the enum).
// Table names are string literals, so the view is null-terminated.
template <NamedEnum E>
constexpr std::string_view to_string(E value) {
  for (const EnumName<E>& n : enum_names(value))
    if (n.value == value) return n.name;
  return "unknown";
}

// The value named `name` (exact, case-sensitive). False for an unknown name, and *value is left
// unchanged: there is no fall-through to some default value.
template <NamedEnum E>
constexpr bool parse(std::string_view name, E* value) {
  for (const EnumName<E>& n : enum_names(E{}))
    if (n.name == name) {
      *value = n.value;
      return true;
    }
  return false;
}

// True when `value` is a value of the table (not an out-of-range cast).
template <NamedEnum E>
constexpr bool is_named(E value) {
  for (const EnumName<E>& n : enum_names(value))
    if (n.value == value) return true;
  return false;
}

// `s` in double quotes, as messages show a string value. Appended, not "\"" + …: GCC 12 raises a
// false -Wrestrict on the latter.
inline std::string quoted(std::string_view s) {
  std::string out = "\"";
  out += s;
  out += '"';
  return out;
}

// Every name of E, quoted and comma-separated: the "allowed …" of a message.
template <NamedEnum E>
std::string choices_text() {
  std::string out;
  for (const EnumName<E>& n : enum_names(E{})) out += (out.empty() ? "" : ", ") + quoted(n.name);
  return out;
}

}  // namespace hmco
