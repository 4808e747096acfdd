#include "studies/config/config_error.hpp"

#include <cstdio>

namespace hmco::config {

static std::string with_key(const std::string& key, std::string message) {
  if (key.empty() || message.find(key) != std::string::npos) return message;
  return key + ": " + message;
}

ConfigError::ConfigError(std::string key, std::string message)
    : std::runtime_error("config: " + with_key(key, message)),
      key_(std::move(key)),
      message_(with_key(key_, std::move(message))) {}

std::string shown(std::string_view s) {
  constexpr std::size_t kShown = 100;
  std::size_t cut = s.size();
  if (s.size() > kShown + 20) {
    cut = kShown;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
  }
  std::string out;
  for (char c : s.substr(0, cut)) {
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  if (cut < s.size()) out += "… (" + std::to_string(s.size()) + " bytes)";
  return out;
}

}  // namespace hmco::config
