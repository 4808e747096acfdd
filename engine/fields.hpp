#pragma once
// How an options struct describes its fields (Drake's Serialize and MuJoCo's X-macro field lists,
// absorbed): one line per field names its study-file key, unit, allowed range and meaning beside a
// pointer to the member, and the member's initialiser is the default. Everything that handles
// options reads these lists — the range and choice rules (hmco::find_violation), the key table
// (`hmco keys`), the study-file reader and the defaults it fills in (studies/config/toml_fields.*),
// the tests' setters — so a field is added in one place: its member and its line.
//
//   const FieldList<LearningOptions>& learning_fields() {
//     static const FieldList<LearningOptions> fields = {
//         field<&LearningOptions::gamma>({.key = "learning.gamma", .range = open_hi(0, 1),
//                                         .meaning = "discount γ; thesis §5.1.2"}),
//     };
//     return fields;
//   }
//
// Plain data and function pointers: no TOML, no I/O. Where a cell keeps each struct is
// engine/option_groups.hpp.
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "engine/enum_names.hpp"

namespace hmco {

inline constexpr double kDegToRad = std::numbers::pi / 180.0;  // study-file degrees → engine radians

// A numeric range; an open end excludes its bound. contains() is false for NaN.
struct Interval {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  constexpr bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi); }
};
constexpr Interval closed(double lo, double hi) { return {lo, hi, false, false}; }   // [lo, hi]
constexpr Interval open_lo(double lo, double hi) { return {lo, hi, true, false}; }   // (lo, hi]
constexpr Interval open_hi(double lo, double hi) { return {lo, hi, false, true}; }   // [lo, hi)

// Number texts of the messages and the docs: a bound as people write it (100000, 1e12, 0.5, -inf); an
// interval ("[0, 1)", "(0, inf)"; an infinite end is never included); a float as a TOML literal
// (0.1, 70.0, 1e+300, nan, -inf), the shortest text that reads back to the same double.
std::string bound_text(double v);
std::string interval_text(const Interval& range);
std::string float_literal(double v);

// Text a string_view of a description may point into (a text built from the registry, such as
// scenario.kind's meaning): kept for the life of the process.
std::string_view intern(std::string text);

enum class FieldType {
  kFloat,       // TOML float or integer, finite
  kInt,         // TOML integer (10.0 is rejected)
  kBool,
  kEnum,        // a name of the enum's table, among the field's allowed values
  kName,        // identifier [A-Za-z_][A-Za-z0-9_]*
  kFileName,    // a plain file name (studies/config/value_check.cpp says which)
  kText,        // free string
  kNumberPair,  // [a, b] of numbers, each within the range (not NaN); `ordered`: a ≤ b
  kNameList,    // non-empty array of unique names of the enum's table
};

// A field's value in engine units, as the member holds it: kFloat double; kInt std::int64_t (or
// double, for a double member written as an integer); kEnum the enum's integer value; kBool bool;
// the text kinds std::string; kNumberPair its two doubles; kNameList the enum values' names.
using FieldValue =
    std::variant<double, std::int64_t, bool, std::string, std::array<double, 2>, std::vector<std::string>>;

// A number held in either numeric alternative (NaN for another kind).
double field_number(const FieldValue& value);

struct EnumChoice {
  std::int64_t value;
  std::string_view name;            // a name of the enum's table (a string literal)
};

// What a field line says. Designated initialisers, in this order.
struct FieldDoc {
  std::string_view key;             // "learning.gamma"; an agent's key has `*` for its name: "agents.*.sigma"
  std::string_view unit;            // of the study file's value; "deg": the member holds radians; "" = none
  Interval range{};                 // allowed study-file values (each value of a pair), in `unit`
  std::string_view range_doc;       // the range in words where another key bounds it; may say {lo}, {hi}
  std::string_view default_doc;     // the default in words where it follows other keys or is absent; may say {default}
  bool integer = false;             // a double member that the study file writes as an integer
  bool ordered = false;             // a pair [lo, hi] with lo ≤ hi
  bool optional = false;            // may be absent: no default is filled in and the member keeps its initialiser
  bool sweepable = true;            // may be a [sweep] axis (false: study-level, or it fixes the parameter layout)
  FieldType text = FieldType::kText;  // a std::string member: kText, kName or kFileName
  std::string_view meaning;         // what it is, and where its default comes from ("thesis §5.1.2", "chosen here")
};

// One described field: its line, its type (from the member's) and its accessors. Made by field<>()
// and pair_field<>() below, never by hand.
struct Field : FieldDoc {
  FieldType type = FieldType::kFloat;
  int members = 1;                  // struct members it reads: 2 for a pair of two scalars (start_x, start_y)
  std::vector<EnumChoice> names;    // kEnum, kNameList: the enum's whole name table
  std::vector<EnumChoice> allowed;  // the values allowed here: `names`, or a subset of it, in order
  FieldValue (*get)(const void* options) = nullptr;
  // False when `value` is of another kind than the member, cannot be held by it (an integer member
  // and 2.5) or names no choice (a name list).
  bool (*set)(void* options, const FieldValue& value) = nullptr;

  double to_engine() const { return unit == "deg" ? kDegToRad : 1.0; }  // engine = study-file value × this
  // The study-file value that reads back as `engine`: the shortest text x with x · to_engine() == engine
  // bit for bit when there is one (every value a study file can give has one), engine / to_engine() else.
  double to_config(double engine) const;
  bool allows(std::int64_t value) const;                  // kEnum: among `allowed`
  std::string_view name_of(std::int64_t value) const;     // kEnum, kNameList: "" for a value outside the table
  const EnumChoice* find_choice(std::string_view name) const;  // among `allowed`, or nullptr
};

// A field of struct T (so that a list cannot mix structs).
template <class T>
struct TypedField {
  Field field;
};

// The description of struct T: its fields in the order `hmco keys` and the resolved config show them.
template <class T>
class FieldList {
 public:
  FieldList(std::initializer_list<TypedField<T>> fields) {
    for (const TypedField<T>& f : fields) fields_.push_back(f.field);
  }
  std::span<const Field> fields() const { return fields_; }
  const Field* find(std::string_view key) const {
    for (const Field& f : fields_)
      if (f.key == key) return &f;
    return nullptr;
  }

 private:
  std::vector<Field> fields_;
};

namespace field_detail {

template <class>
struct Member;
template <class C, class M>
struct Member<M C::*> {
  using Class = C;
  using Type = M;
};

template <class M>
struct EnumList : std::false_type {};
template <NamedEnum E>
struct EnumList<std::vector<E>> : std::true_type {
  using Enum = E;
};

template <class>
inline constexpr bool kUnsupported = false;

template <NamedEnum E>
std::vector<EnumChoice> choices_of(std::span<const EnumName<E>> table) {
  std::vector<EnumChoice> out;
  for (const EnumName<E>& n : table) out.push_back({static_cast<std::int64_t>(n.value), n.name});
  return out;
}

template <class M>
FieldType type_of(const FieldDoc& doc) {
  if constexpr (std::is_same_v<M, bool>) return FieldType::kBool;
  else if constexpr (std::is_same_v<M, double>) return doc.integer ? FieldType::kInt : FieldType::kFloat;
  else if constexpr (std::is_enum_v<M>) return FieldType::kEnum;
  else if constexpr (std::is_integral_v<M>) return FieldType::kInt;
  else if constexpr (std::is_same_v<M, std::string>) return doc.text;
  else if constexpr (std::is_same_v<M, std::array<double, 2>>) return FieldType::kNumberPair;
  else if constexpr (EnumList<M>::value) return FieldType::kNameList;
  else static_assert(kUnsupported<M>, "a member type fields.hpp cannot describe");
}

template <class M>
FieldValue encode(const M& m) {
  if constexpr (std::is_same_v<M, bool> || std::is_same_v<M, double> || std::is_same_v<M, std::string> ||
                std::is_same_v<M, std::array<double, 2>>)
    return m;
  else if constexpr (std::is_enum_v<M> || std::is_integral_v<M>)
    return static_cast<std::int64_t>(m);
  else if constexpr (EnumList<M>::value) {
    std::vector<std::string> names;
    for (const auto& e : m) names.emplace_back(to_string(e));
    return names;
  } else
    static_assert(kUnsupported<M>);
}

template <class M>
bool decode(const FieldValue& v, M* m) {
  if constexpr (std::is_same_v<M, bool> || std::is_same_v<M, std::string> ||
                std::is_same_v<M, std::array<double, 2>>) {
    const M* p = std::get_if<M>(&v);
    if (p) *m = *p;
    return p != nullptr;
  } else if constexpr (std::is_same_v<M, double>) {
    if (const double* d = std::get_if<double>(&v)) *m = *d;
    else if (const std::int64_t* i = std::get_if<std::int64_t>(&v)) *m = static_cast<double>(*i);
    else return false;
    return true;
  } else if constexpr (std::is_enum_v<M>) {
    const std::int64_t* i = std::get_if<std::int64_t>(&v);
    if (i) *m = static_cast<M>(*i);  // any integer: the rules, not the setter, judge an unnamed value
    return i != nullptr;
  } else if constexpr (std::is_integral_v<M>) {
    std::int64_t i = 0;
    if (const std::int64_t* p = std::get_if<std::int64_t>(&v)) {
      i = *p;
    } else if (const double* d = std::get_if<double>(&v); d && *d == std::trunc(*d) && std::fabs(*d) < 0x1p63) {
      i = static_cast<std::int64_t>(*d);
    } else {
      return false;
    }
    if (i < static_cast<std::int64_t>(std::numeric_limits<M>::min()) ||
        (i > 0 && static_cast<std::uint64_t>(i) > static_cast<std::uint64_t>(std::numeric_limits<M>::max())))
      return false;
    *m = static_cast<M>(i);
    return true;
  } else if constexpr (EnumList<M>::value) {
    const auto* names = std::get_if<std::vector<std::string>>(&v);
    if (!names) return false;
    M out;
    for (const std::string& name : *names) {
      typename EnumList<M>::Enum e{};
      if (!parse(name, &e)) return false;
      out.push_back(e);
    }
    *m = std::move(out);
    return true;
  } else {
    static_assert(kUnsupported<M>);
  }
}

}  // namespace field_detail

// The field of member `Member` (&T::member): double, int, std::int64_t, std::uint64_t, bool, a named
// enum, std::string, std::array<double, 2> (a pair) or std::vector of a named enum (a name list).
template <auto Member>
TypedField<typename field_detail::Member<decltype(Member)>::Class> field(FieldDoc doc) {
  using C = typename field_detail::Member<decltype(Member)>::Class;
  using M = typename field_detail::Member<decltype(Member)>::Type;
  Field f;
  static_cast<FieldDoc&>(f) = doc;
  f.type = field_detail::type_of<M>(doc);
  if constexpr (std::is_enum_v<M>) f.names = field_detail::choices_of<M>(enum_names(M{}));
  if constexpr (field_detail::EnumList<M>::value) {
    using E = typename field_detail::EnumList<M>::Enum;
    f.names = field_detail::choices_of<E>(enum_names(E{}));
  }
  f.allowed = f.names;
  f.get = [](const void* o) -> FieldValue { return field_detail::encode(static_cast<const C*>(o)->*Member); };
  f.set = [](void* o, const FieldValue& v) { return field_detail::decode(v, &(static_cast<C*>(o)->*Member)); };
  return {std::move(f)};
}

// An enum field that allows only `allowed` of its table (a scenario's start modes), in that order.
template <auto Member, NamedEnum E>
TypedField<typename field_detail::Member<decltype(Member)>::Class> field(FieldDoc doc, std::span<const E> allowed) {
  static_assert(std::is_same_v<typename field_detail::Member<decltype(Member)>::Type, E>);
  TypedField<typename field_detail::Member<decltype(Member)>::Class> f = field<Member>(doc);
  f.field.allowed.clear();
  for (E e : allowed) f.field.allowed.push_back({static_cast<std::int64_t>(e), to_string(e)});
  return f;
}

// A pair [a, b] of two double members of one struct (a start position's x and y).
template <auto First, auto Second>
TypedField<typename field_detail::Member<decltype(First)>::Class> pair_field(FieldDoc doc) {
  using C = typename field_detail::Member<decltype(First)>::Class;
  static_assert(std::is_same_v<decltype(First), double C::*> && std::is_same_v<decltype(Second), double C::*>);
  Field f;
  static_cast<FieldDoc&>(f) = doc;
  f.type = FieldType::kNumberPair;
  f.members = 2;
  f.get = [](const void* o) -> FieldValue {
    const C& c = *static_cast<const C*>(o);
    return std::array<double, 2>{c.*First, c.*Second};
  };
  f.set = [](void* o, const FieldValue& v) {
    const auto* p = std::get_if<std::array<double, 2>>(&v);
    if (!p) return false;
    static_cast<C*>(o)->*First = (*p)[0];
    static_cast<C*>(o)->*Second = (*p)[1];
    return true;
  };
  return {std::move(f)};
}

}  // namespace hmco
