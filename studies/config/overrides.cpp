#include "studies/config/overrides.hpp"

#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/key_schema.hpp"

namespace hmco::config {

static std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

static bool is_bare_word(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

// Dotted key with optional "quoted" components (sweep."scenario.twist_deg").
static std::vector<std::string> split_key(const std::string& key, const std::string& text) {
  std::vector<std::string> parts;
  std::string cur;
  bool in_quotes = false, quoted_part = false;
  auto bad = [&](const std::string& why) {
    return ConfigError(key, "--set '" + text + "': malformed key " + key + ": " + why);
  };
  for (char c : key) {
    if (c == '"') {
      if (!in_quotes && !cur.empty()) throw bad("a quote must start a key component");
      in_quotes = !in_quotes;
      quoted_part = true;
    } else if (c == '.' && !in_quotes) {
      if (cur.empty() && !quoted_part) throw bad("empty key component");
      parts.push_back(trim(cur));
      cur.clear();
      quoted_part = false;
    } else {
      cur += c;
    }
  }
  if (in_quotes) throw bad("unterminated quote");
  if (cur.empty() && !quoted_part) throw bad("empty key component");
  parts.push_back(quoted_part ? cur : trim(cur));
  return parts;
}

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    throw ConfigError(trim(text), "--set '" + text + "': expected key=value (e.g. learning.gamma=0.9)");
  }
  const std::string key = trim(std::string_view(text).substr(0, eq));
  const std::string value = trim(std::string_view(text).substr(eq + 1));
  if (key.empty()) throw ConfigError("", "--set '" + text + "': the key before '=' is empty");
  Override o;
  o.path = split_key(key, text);
  if (value.empty()) throw ConfigError(key, "--set '" + text + "': " + key + " has no value after '='");
  try {
    const std::string doc = "v = " + value;
    o.value = toml::parse(std::string_view(doc), std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    if (!is_bare_word(value)) {
      throw ConfigError(key, "--set '" + text + "': the value of " + key + " is not valid TOML (" +
                                 std::string(e.description()) + "); quote strings, e.g. " + key + "='\"text\"'");
    }
    o.value = toml::table{{"v", value}};
  }
  return o;
}

static void apply_one(toml::table& root, const Override& o, const std::string& text) {
  const toml::node& value = *o.value.get("v");
  const std::string path = join_path(o.path);
  if (o.path[0] == "sweep") {
    if (o.path.size() != 2) {
      throw ConfigError(path, "--set '" + text + "': a sweep axis is written sweep.\"<key>\"=[values], e.g. "
                              "sweep.\"scenario.twist_deg\"=[10, 50]");
    }
    if (!root["sweep"].is_table()) root.insert_or_assign("sweep", toml::table{});
    root["sweep"].as_table()->insert_or_assign(o.path[1], value);
    return;
  }
  const std::string schema = schema_path(path);
  if (!find_key_any(schema)) {
    if (is_table_prefix_any(schema)) {
      throw ConfigError(path, "--set '" + text + "': " + path + " is a table; set one of its keys (e.g. " + path +
                                  ".<key>=value)");
    }
    throw ConfigError(path, "--set '" + text + "': unknown key " + path);
  }
  set_at(root, path, value);
  // One value replaces the axis of the same key (DESIGN.md: --set on a sweep axis).
  if (toml::table* sweep = root["sweep"].as_table()) sweep->erase(path);
}

void apply_overrides(toml::table& root, const std::vector<std::string>& overrides) {
  for (const std::string& text : overrides) apply_one(root, parse_override(text), text);
}

}  // namespace hmco::config
