#pragma once
// ConfigError: the one exception the study-config layer throws for bad user input (a study file,
// a --set override). It always names the full key path, so the CLI can print it verbatim and exit 2.
#include <stdexcept>
#include <string>
#include <string_view>

namespace hmco::config {

class ConfigError : public std::runtime_error {
 public:
  // `message` should start with the key path (e.g. "learning.gamma = 1.5 is out of range: ...");
  // when it does not, the key is prefixed so the path is always in what().
  ConfigError(std::string key, std::string message);
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }  // what() without the "config: " prefix

 private:
  std::string key_;
  std::string message_;
};

// User input as it appears inside a message: control characters escaped (\n, \t, \x01) and long
// text cut on a UTF-8 boundary with its length said, so a hostile value neither breaks the
// message's line nor floods the terminal. Short, printable text is returned unchanged.
std::string shown(std::string_view text);

}  // namespace hmco::config
