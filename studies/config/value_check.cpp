#include "studies/config/value_check.hpp"

#include <cctype>
#include <cmath>
#include <set>

#include "studies/config/config_error.hpp"
#include "studies/config/toml_text.hpp"

namespace hmco::config {

double number_of(const toml::node& v) {
  if (auto i = v.as_integer()) return static_cast<double>(i->get());
  if (auto f = v.as_floating_point()) return f->get();
  return std::nan("");
}

static const char* node_type_name(const toml::node& v) {
  switch (v.type()) {
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::string: return "string";
    case toml::node_type::array: return "array";
    case toml::node_type::table: return "table";
    default: return "date/time";
  }
}

[[noreturn]] static void type_error(const KeySpec& spec, const toml::node& v, const std::string& key) {
  throw ConfigError(key, key + " = " + toml_value_text(v) + " has the wrong type: expected " +
                             type_name(spec.type) + ", got " + node_type_name(v) + " (allowed " +
                             allowed_text(spec) + ")");
}

[[noreturn]] static void range_error(const KeySpec& spec, const toml::node& v, const std::string& key) {
  throw ConfigError(key, key + " = " + toml_value_text(v) + " is out of range: allowed " + allowed_text(spec));
}

// The range semantics are hmco::Interval's (false for NaN), the same test hmco::is_valid applies.
static bool in_range(const KeySpec& spec, double x) {
  return Interval{spec.lo, spec.hi, spec.lo_open, spec.hi_open}.contains(x);
}

static bool is_identifier(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

// study.name becomes the default output file name: a plain name, no path, no hidden file. Returns
// what is wrong with `s`, or "" when it is a valid name.
static std::string file_name_problem(std::string_view s) {
  if (s.empty()) return "it is empty";
  if (s.size() > kMaxStudyNameLength) return "it is " + std::to_string(s.size()) + " characters long";
  if (s[0] == '.') return "it starts with '.'";
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') continue;
    if (c == '/' || c == '\\') return "it contains a path separator";
    return "it contains a character other than letters, digits, _ - .";
  }
  return "";
}

// A string value for a message, cut (on a UTF-8 boundary) when long.
static std::string shown_string(const std::string& s) {
  constexpr std::size_t kShown = 60;
  if (s.size() <= kShown + 20) return toml_value_text(toml::value<std::string>(s));
  std::size_t cut = kShown;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  return toml_value_text(toml::value<std::string>(s.substr(0, cut))) + "…";
}

static bool is_choice(const KeySpec& spec, std::string_view s) {
  for (const std::string& c : spec.choices)
    if (c == s) return true;
  return false;
}

void check_value(const KeySpec& spec, const toml::node& v, const std::string& key) {
  switch (spec.type) {
    case ValueType::kInt:
      if (!v.is_integer()) type_error(spec, v, key);
      if (!in_range(spec, number_of(v))) range_error(spec, v, key);
      return;
    case ValueType::kFloat:
      if (!v.is_number()) type_error(spec, v, key);
      if (!std::isfinite(number_of(v))) {
        throw ConfigError(key, key + " = " + toml_value_text(v) + " must be finite: allowed " + allowed_text(spec));
      }
      if (!in_range(spec, number_of(v))) range_error(spec, v, key);
      return;
    case ValueType::kBool:
      if (!v.is_boolean()) type_error(spec, v, key);
      return;
    case ValueType::kEnum:
      if (!v.is_string()) type_error(spec, v, key);
      if (!is_choice(spec, v.as_string()->get())) {
        throw ConfigError(key, key + " = " + toml_value_text(v) + " is not an allowed value: allowed " +
                                   allowed_text(spec));
      }
      return;
    case ValueType::kName: {
      if (!v.is_string()) type_error(spec, v, key);
      const std::string& s = v.as_string()->get();
      if (s.size() > kMaxStudyNameLength) {
        throw ConfigError(key, key + " = " + shown_string(s) + " is not a valid name (it is " +
                                   std::to_string(s.size()) + " characters long): allowed " + allowed_text(spec));
      }
      if (!is_identifier(s)) {
        throw ConfigError(key, key + " = " + toml_value_text(v) + " is not a valid name: allowed " +
                                   allowed_text(spec));
      }
      return;
    }
    case ValueType::kFileName: {
      if (!v.is_string()) type_error(spec, v, key);
      const std::string& s = v.as_string()->get();
      if (const std::string problem = file_name_problem(s); !problem.empty()) {
        throw ConfigError(key, key + " = " + shown_string(s) + " is not a valid name (" + problem + "): allowed " +
                                   allowed_text(spec));
      }
      return;
    }
    case ValueType::kText:
      if (!v.is_string()) type_error(spec, v, key);
      return;
    case ValueType::kNumberPair: {
      const toml::array* a = v.as_array();
      if (!a || a->size() != 2 || !a->get(0)->is_number() || !a->get(1)->is_number()) type_error(spec, v, key);
      const double first = number_of(*a->get(0)), second = number_of(*a->get(1));
      if (!in_range(spec, first) || !in_range(spec, second)) range_error(spec, v, key);
      if (spec.ordered && first > second) {
        throw ConfigError(key, key + " = " + toml_value_text(v) + " has lo > hi: allowed " + allowed_text(spec));
      }
      return;
    }
    case ValueType::kNameList: {
      const toml::array* a = v.as_array();
      if (!a || a->empty()) {
        if (a) throw ConfigError(key, key + " = [] is empty: allowed " + allowed_text(spec));
        type_error(spec, v, key);
      }
      std::set<std::string> seen;
      for (const toml::node& e : *a) {
        if (!e.is_string()) type_error(spec, v, key);
        const std::string s = e.as_string()->get();
        if (!is_choice(spec, s)) {
          throw ConfigError(key, key + " = " + toml_value_text(v) + ": \"" + s +
                                     "\" is not an allowed name: allowed " + allowed_text(spec));
        }
        if (!seen.insert(s).second) {
          throw ConfigError(key, key + " = " + toml_value_text(v) + " lists \"" + s + "\" twice: allowed " +
                                     allowed_text(spec));
        }
      }
      return;
    }
  }
}

}  // namespace hmco::config
