#include "studies/config/overrides.hpp"

#include <cctype>

#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/key_schema.hpp"
#include "engine/toml_limits.hpp"

namespace hmco::config {

namespace {

// Spaces only: a tab (like every control character) is rejected before trimming.
std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(' ');
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(' ');
  return std::string(s.substr(b, e - b + 1));
}

bool is_bare_word(std::string_view s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

bool is_control(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }

// The '=' that ends the key: the first one outside a "quoted" key component.
std::size_t key_end(std::string_view text) {
  bool in_quotes = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '"') in_quotes = !in_quotes;
    else if (text[i] == '=' && !in_quotes) return i;
  }
  return std::string_view::npos;
}

// Dotted key with optional "quoted" components (sweep."scenario.twist_deg").
std::vector<std::string> split_key(const std::string& key, const std::string& label) {
  std::vector<std::string> parts;
  std::string cur;
  bool in_quotes = false, quoted_part = false;
  auto bad = [&](const std::string& why) {
    return ConfigError(shown(key), "--set '" + label + "': malformed key " + shown(key) + ": " + why);
  };
  std::size_t n_parts = 1;
  for (char c : key) {
    if (c == '"') in_quotes = !in_quotes;
    else if (c == '.' && !in_quotes) ++n_parts;
  }
  if (n_parts > kMaxKeyParts) {
    throw ConfigError("", "--set '" + label + "': key has " + std::to_string(n_parts) +
                                      " dotted parts, at most " + std::to_string(kMaxKeyParts) + " allowed");
  }
  in_quotes = false;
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

}  // namespace

Override parse_override(const std::string& text) {
  const std::string label = shown(text);
  // One override is one key = one value on one line: a newline would smuggle in a second key
  // (toml++ reads "v = 0.5\nlearning.alpha0=3" as two), so no control character is accepted.
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (is_control(text[i])) {
      throw ConfigError("", "--set '" + label + "': contains a control character (" + shown(text.substr(i, 1)) +
                                " at byte " + std::to_string(i + 1) +
                                "): an override is one key=value on one line, without tabs or newlines "
                                "(write a tab or newline inside a string as \\t or \\n)");
    }
  }
  if (text.size() > kMaxTomlBytes) {
    throw ConfigError("", "--set '" + label + "': is " + std::to_string(text.size()) + " bytes, at most " +
                              std::to_string(kMaxTomlBytes) + " (16 MiB) allowed");
  }
  const auto eq = key_end(text);
  if (eq == std::string::npos) {
    const std::string key = trim(text);
    throw ConfigError(shown(key) == key ? key : "",
                      "--set '" + label + "': expected key=value (e.g. learning.gamma=0.9)");
  }
  const std::string full_key = trim(std::string_view(text).substr(0, eq));
  const std::string value = trim(std::string_view(text).substr(eq + 1));
  if (full_key.empty()) throw ConfigError("", "--set '" + label + "': the key before '=' is empty");
  Override o;
  o.path = split_key(full_key, label);
  const std::string key = shown(full_key);  // for messages: cut when long
  if (value.empty()) throw ConfigError(key, "--set '" + label + "': " + key + " has no value after '='");
  const std::string doc = "v = " + value;
  const TomlScan scan = scan_toml(doc);
  if (!scan.error.empty()) {
    throw ConfigError(key, "--set '" + label + "': the value of " + key + ": " + scan.error);
  }
  if (scan.first_comment != std::string::npos) {
    throw ConfigError(key, "--set '" + label + "': the value of " + key + " is followed by a comment (" +
                               shown(doc.substr(scan.first_comment)) +
                               "); an override is exactly one key = one TOML value, nothing after it (quote a string that "
                               "contains '#')");
  }
  try {
    o.value = toml::parse(std::string_view(doc), std::string_view("--set"));
  } catch (const toml::parse_error& e) {
    if (!is_bare_word(value)) {
      throw ConfigError(key, "--set '" + label + "': the value of " + key + " is not valid TOML (" +
                                 std::string(e.description()) +
                                 "); an override is exactly one key = one TOML value, nothing after it; quote strings, e.g. " +
                                 key + "='\"text\"'");
    }
    o.value = toml::table{{"v", value}};
  }
  if (o.value.size() != 1 || !o.value.get("v")) {  // cannot happen on one line; never apply a second key
    throw ConfigError(key, "--set '" + label + "': the value of " + key + " must be exactly one TOML value");
  }
  return o;
}

static void apply_one(toml::table& root, const Override& o, const std::string& text) {
  const toml::node& value = *o.value.get("v");
  const std::string full_path = join_path(o.path);
  const std::string path = shown(full_path), label = shown(text);
  if (o.path[0] == "sweep") {
    if (o.path.size() != 2) {
      throw ConfigError(path, "--set '" + label + "': a sweep axis is written sweep.\"<key>\"=[values], e.g. "
                              "sweep.\"scenario.twist_deg\"=[10, 50]");
    }
    if (!root["sweep"].is_table()) root.insert_or_assign("sweep", toml::table{});
    root["sweep"].as_table()->insert_or_assign(o.path[1], value);
    return;
  }
  if (o.path[0] == "design") {  // its keys are checked with the table (design_config.cpp)
    const bool range = o.path.size() == 3 && o.path[1] == "ranges";
    if (o.path.size() != 2 && !range) {
      throw ConfigError(path, "--set '" + label + "': a design key is written design.<key>=value or "
                              "design.ranges.\"<key>\"={ low = ..., high = ... }");
    }
    if (!root["design"].is_table()) root.insert_or_assign("design", toml::table{});
    toml::table& design = *root["design"].as_table();
    if (!range) {
      design.insert_or_assign(o.path[1], value);
      return;
    }
    if (!design["ranges"].is_table()) design.insert_or_assign("ranges", toml::table{});
    design["ranges"].as_table()->insert_or_assign(o.path[2], value);
    return;
  }
  const std::string schema = schema_path(full_path);
  if (!find_key_any(schema)) {
    if (is_table_prefix_any(schema)) {
      throw ConfigError(path, "--set '" + label + "': " + path + " is a table; set one of its keys (e.g. " + path +
                                  ".<key>=value)");
    }
    throw ConfigError(path, "--set '" + label + "': unknown key " + path);
  }
  set_at(root, full_path, value);
  // One value replaces the axis of the same key (DESIGN.md: --set on a sweep axis).
  if (toml::table* sweep = root["sweep"].as_table()) sweep->erase(full_path);
  if (toml::table* design = root["design"].as_table())  // and the design factor of the same key
    if (toml::table* ranges = (*design)["ranges"].as_table()) ranges->erase(full_path);
}

void apply_overrides(toml::table& root, const std::vector<std::string>& overrides) {
  for (const std::string& text : overrides) apply_one(root, parse_override(text), text);
}

}  // namespace hmco::config
