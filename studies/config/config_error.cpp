#include "studies/config/config_error.hpp"

namespace hmco::config {

static std::string with_key(const std::string& key, std::string message) {
  if (key.empty() || message.find(key) != std::string::npos) return message;
  return key + ": " + message;
}

ConfigError::ConfigError(std::string key, std::string message)
    : std::runtime_error("config: " + with_key(key, message)),
      key_(std::move(key)),
      message_(with_key(key_, std::move(message))) {}

}  // namespace hmco::config
