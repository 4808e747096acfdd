#pragma once
// An error that ends a subcommand with an exit code (commands.hpp) and a message for stderr,
// thrown by the steps a command is made of so that the command prints it in one place.
#include <stdexcept>
#include <string>

namespace hmco::cli {

class CommandError : public std::runtime_error {
 public:
  // `message` follows "hmco <command>: "; a second line starts with that prefix itself.
  CommandError(int exit_code, const std::string& message) : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

}  // namespace hmco::cli
