#pragma once
// hmco::ConfigValues (engine/scenarios/config_values.hpp) over a parsed study tree: how a scenario's
// registration reads its keys, checks its study-file rules and fills its derived defaults.
#include <toml++/toml.h>

#include "engine/scenarios/config_values.hpp"

namespace hmco::config {

class TomlValues final : public ConfigValues {
 public:
  explicit TomlValues(const toml::table& root) : root_(&root) {}
  explicit TomlValues(toml::table& root) : root_(&root), writable_(&root) {}

  void read_fields(std::span<const Field> fields, void* options, std::string_view agent) const override;
  bool has(std::string_view path) const override;
  double number(std::string_view path) const override;
  std::string text(std::string_view path) const override;
  std::vector<double> numbers(std::string_view path) const override;
  std::vector<std::string> texts(std::string_view path) const override;
  std::string literal(std::string_view path) const override;
  void copy(std::string_view from, std::string_view to) override;
  void set_numbers(std::string_view path, const std::vector<double>& values) override;
  // The paths copy and set_numbers wrote, in order.
  const std::vector<std::string>& written() const { return written_; }

 private:
  const toml::node& at(std::string_view path) const;

  const toml::table* root_;
  toml::table* writable_ = nullptr;  // null for a read-only tree
  std::vector<std::string> written_;
};

}  // namespace hmco::config
