#pragma once
// A cell's value of a config key, as the summary needs it: the cell's coordinate when the key is a
// sweep axis, else the value in the study config stored in the file.
#include <toml++/toml.h>

#include <cstdint>
#include <optional>
#include <string>

#include "analysis/results/result_reader.hpp"

namespace hmco::summary {

// The node at a dotted key path; "agents.<name>.rest" addresses the [[agents]] entry of that name.
const toml::node* config_node(const toml::table& root, const std::string& key);

class CellConfig {
 public:
  // Both are borrowed and must outlive this object.
  CellConfig(const results::ResultFile& file, const toml::table& root) : file_(file), root_(root) {}

  // The number at `key` for `cell`; nullopt when absent or not a number (a label axis).
  std::optional<double> number(std::int32_t cell, const std::string& key) const;
  double number_or(std::int32_t cell, const std::string& key, double fallback) const {
    return number(cell, key).value_or(fallback);
  }
  // The string at `key` for `cell`; nullopt when absent or not a string (a numeric axis).
  std::optional<std::string> text(std::int32_t cell, const std::string& key) const;

 private:
  const results::CellCoordinate* axis_of(const std::string& key) const;
  const results::ResultFile& file_;
  const toml::table& root_;
};

}  // namespace hmco::summary
