#include "analysis/summary/cell_config.hpp"

namespace hmco::summary {

const toml::node* config_node(const toml::table& root, const std::string& key) {
  if (key.rfind("agents.", 0) == 0) {
    const std::size_t dot = key.find('.', 7);
    if (dot == std::string::npos) return nullptr;
    const std::string name = key.substr(7, dot - 7), rest = key.substr(dot + 1);
    const toml::array* agents = root["agents"].as_array();
    if (!agents) return nullptr;
    for (const toml::node& a : *agents) {
      const toml::table* t = a.as_table();
      if (t && (*t)["name"].value<std::string>() == name) return t->at_path(rest).node();
    }
    return nullptr;
  }
  return root.at_path(key).node();
}

std::optional<double> CellConfig::number(std::int32_t cell, const std::string& key) const {
  if (const results::CellCoordinate* axis = axis_of(key)) {
    if (axis->numeric) return axis->numbers[static_cast<std::size_t>(cell)];
    return std::nullopt;
  }
  const toml::node* n = config_node(root_, key);
  if (!n) return std::nullopt;
  return n->value<double>();
}

std::optional<std::string> CellConfig::text(std::int32_t cell, const std::string& key) const {
  if (const results::CellCoordinate* axis = axis_of(key)) {
    if (!axis->numeric) return axis->labels[static_cast<std::size_t>(cell)];
    return std::nullopt;
  }
  const toml::node* n = config_node(root_, key);
  if (!n) return std::nullopt;
  return n->value<std::string>();
}

const results::CellCoordinate* CellConfig::axis_of(const std::string& key) const {
  for (const results::CellCoordinate& a : file_.axes)
    if (a.config_key == key) return &a;
  return nullptr;
}

}  // namespace hmco::summary
