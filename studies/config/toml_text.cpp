#include "studies/config/toml_text.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "studies/config/key_schema.hpp"

namespace hmco::config {

std::string double_text(double v) { return float_literal(v); }  // one definition: engine/options.cpp

static std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string toml_key_text(std::string_view key) {
  bool bare = !key.empty();
  for (char c : key)
    bare = bare && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-');
  return bare ? std::string(key) : quoted(key);
}

std::string toml_value_text(const toml::node& v) {
  if (auto i = v.as_integer()) return std::to_string(i->get());
  if (auto f = v.as_floating_point()) return double_text(f->get());
  if (auto b = v.as_boolean()) return b->get() ? "true" : "false";
  if (auto s = v.as_string()) return quoted(s->get());
  if (auto a = v.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + toml_value_text(*a->get(i));
    return out + "]";
  }
  if (auto t = v.as_table()) {
    std::string out = "{";
    bool first = true;
    for (auto&& [k, x] : *t) {
      out += (first ? " " : ", ") + toml_key_text(k.str()) + " = " + toml_value_text(x);
      first = false;
    }
    return out + (first ? "}" : " }");
  }
  // Dates and times are never valid config values; show them the way toml++ does.
  std::ostringstream os;
  os << toml::node_view<const toml::node>(v);
  return os.str();
}

// Children of `tbl` in schema order (keys below `schema_prefix`), then any others in table order.
static std::vector<std::string> ordered_keys(const toml::table& tbl, std::string_view schema_prefix,
                                             ScenarioKind kind) {
  std::vector<std::string> keys;
  std::set<std::string> seen;
  const std::string prefix = std::string(schema_prefix) + ".";
  for (const KeySpec& s : key_schema()) {
    if (!in_scope(s, kind) || s.path.substr(0, prefix.size()) != prefix) continue;
    std::string child(s.path.substr(prefix.size()));
    child = child.substr(0, child.find('.'));
    if (tbl.contains(child) && seen.insert(child).second) keys.push_back(child);
  }
  for (auto&& [k, v] : tbl)
    if (seen.insert(std::string(k.str())).second) keys.emplace_back(k.str());
  return keys;
}

static std::string inline_table_text(const toml::table& tbl, const std::string& schema_prefix,
                                     ScenarioKind kind) {
  std::string out = "{";
  bool first = true;
  for (const std::string& k : ordered_keys(tbl, schema_prefix, kind)) {
    const toml::node& v = *tbl.get(k);
    out += (first ? " " : ", ") + toml_key_text(k) + " = " +
           (v.is_table() ? inline_table_text(*v.as_table(), schema_prefix + "." + k, kind) : toml_value_text(v));
    first = false;
  }
  return out + (first ? "}" : " }");
}

static void section_body(std::ostringstream& os, const toml::table& tbl, const std::string& schema_prefix,
                         ScenarioKind kind) {
  for (const std::string& k : ordered_keys(tbl, schema_prefix, kind)) {
    const toml::node& v = *tbl.get(k);
    os << toml_key_text(k) << " = "
       << (v.is_table() ? inline_table_text(*v.as_table(), schema_prefix + "." + k, kind) : toml_value_text(v))
       << "\n";
  }
}

std::string config_text(const toml::table& root, ScenarioKind kind) {
  std::ostringstream os;
  for (const char* section : {"study", "scenario", "learning", "human", "record"}) {
    if (const toml::table* t = root[section].as_table()) {
      os << "[" << section << "]\n";
      section_body(os, *t, section, kind);
      os << "\n";
    }
  }
  if (const toml::array* agents = root["agents"].as_array()) {
    for (const toml::node& a : *agents) {
      os << "[[agents]]\n";
      if (const toml::table* t = a.as_table()) section_body(os, *t, "agents.*", kind);
      os << "\n";
    }
  }
  if (const toml::table* sweep = root["sweep"].as_table()) {
    os << "[sweep]\n";
    for (auto&& [k, v] : *sweep) os << toml_key_text(k.str()) << " = " << toml_value_text(v) << "\n";
  }
  if (const toml::table* design = root["design"].as_table()) {
    if (root["sweep"].is_table()) os << "\n";
    os << "[design]\n";
    for (auto&& [k, v] : *design)
      if (!v.is_table()) os << toml_key_text(k.str()) << " = " << toml_value_text(v) << "\n";
    if (const toml::table* ranges = (*design)["ranges"].as_table()) {
      os << "[design.ranges]\n";
      for (auto&& [k, v] : *ranges) os << toml_key_text(k.str()) << " = " << toml_value_text(v) << "\n";
    }
  }
  std::string text = os.str();
  while (text.size() >= 2 && text[text.size() - 1] == '\n' && text[text.size() - 2] == '\n') text.pop_back();
  return text;
}

}  // namespace hmco::config
