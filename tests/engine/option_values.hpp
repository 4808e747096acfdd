#pragma once
// Values for the tests of the option descriptions (engine/fields.hpp), engine and config alike: a
// valid value other than a field's present one, bit-exact comparison, and an agent key as a user
// writes it.
#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "engine/fields.hpp"

namespace hmco::testing {

// "agents.*.sigma" → "agents.machine.sigma"; other keys unchanged.
inline std::string user_key(std::string_view key, std::string_view agent = "machine") {
  std::string k(key);
  if (k.rfind("agents.*", 0) == 0) k = "agents." + std::string(agent) + k.substr(8);
  return k;
}

// Equal bit for bit (0.0 and -0.0 differ; the descriptions never hold NaN here).
inline bool same_value(const FieldValue& a, const FieldValue& b) {
  if (a.index() != b.index()) return false;
  if (const double* x = std::get_if<double>(&a))
    return std::bit_cast<std::uint64_t>(*x) == std::bit_cast<std::uint64_t>(std::get<double>(b));
  if (const auto* p = std::get_if<std::array<double, 2>>(&a)) {
    const auto& q = std::get<std::array<double, 2>>(b);
    return std::bit_cast<std::uint64_t>((*p)[0]) == std::bit_cast<std::uint64_t>(q[0]) &&
           std::bit_cast<std::uint64_t>((*p)[1]) == std::bit_cast<std::uint64_t>(q[1]);
  }
  return a == b;
}

// Equal as the field's member holds them: an integer field of a double member reads back from TOML
// as an integer, and compares by value.
inline bool same_value(const Field& f, const FieldValue& a, const FieldValue& b) {
  if (f.type != FieldType::kInt) return same_value(a, b);
  const auto integer = [](const FieldValue& v) {
    const std::int64_t* i = std::get_if<std::int64_t>(&v);
    return i ? *i : static_cast<std::int64_t>(std::get<double>(v));
  };
  return integer(a) == integer(b);
}

// A value of the field other than `now`, in engine units: a number a little off it, inside its range
// (reached from a study-file value, so that degrees convert exactly), the next allowed choice, the
// other boolean, a box, other names. Chosen small so that the cross-field rules stay met (n_min ≤ n_max,
// the start on the screen, kp_min ≤ human_kp ≤ kp_max).
inline FieldValue other_value(const Field& f, const FieldValue& now) {
  switch (f.type) {
    case FieldType::kFloat: {
      const double x = f.to_config(field_number(now));
      const double step = (x == 0 ? 1.0 : std::fabs(x)) * 0x1p-10;
      return (f.range.contains(x + step) ? x + step : x - step) * f.to_engine();
    }
    case FieldType::kInt: {
      const double x = field_number(now);
      const double y = f.range.contains(x + 1) ? x + 1 : x - 1;
      if (std::holds_alternative<double>(now)) return y;
      return static_cast<std::int64_t>(y);
    }
    case FieldType::kBool: return !std::get<bool>(now);
    case FieldType::kEnum: {
      const std::int64_t v = std::get<std::int64_t>(now);
      for (std::size_t i = 0; i < f.allowed.size(); ++i)
        if (f.allowed[i].value == v) return f.allowed[(i + 1) % f.allowed.size()].value;
      return f.allowed.front().value;
    }
    case FieldType::kNumberPair: {
      const auto [a, b] = std::get<std::array<double, 2>>(now);
      const double k = f.to_engine();
      // Two different steps, so that swapped members show.
      return std::array<double, 2>{std::isfinite(a) ? (f.to_config(a) + 1) * k : -1.0 * k,
                                   std::isfinite(b) ? (f.to_config(b) + 2) * k : 2.0 * k};
    }
    case FieldType::kNameList: {
      const auto& names = std::get<std::vector<std::string>>(now);
      std::vector<std::string> all;
      for (const EnumChoice& c : f.names) all.emplace_back(c.name);
      return names == all ? std::vector<std::string>{all.front()} : all;
    }
    case FieldType::kName:
    case FieldType::kFileName:
    case FieldType::kText: return std::get<std::string>(now) + "_x";
  }
  return now;
}

}  // namespace hmco::testing
