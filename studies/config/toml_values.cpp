#include "studies/config/toml_values.hpp"

#include <stdexcept>

#include "studies/config/config_tree.hpp"
#include "studies/config/toml_fields.hpp"
#include "studies/config/toml_text.hpp"
#include "studies/config/value_check.hpp"

namespace hmco::config {

const toml::node& TomlValues::at(std::string_view path) const {
  const toml::node* n = node_at(*root_, path);
  if (!n) throw std::logic_error(std::string(path) + " is missing (internal: defaults not filled)");
  return *n;
}

void TomlValues::read_fields(std::span<const Field> fields, void* options, std::string_view agent) const {
  config::read_fields(*root_, fields, agent, options);
}

bool TomlValues::has(std::string_view path) const { return node_at(*root_, path) != nullptr; }

double TomlValues::number(std::string_view path) const { return number_of(at(path)); }

std::string TomlValues::text(std::string_view path) const {
  const toml::node& n = at(path);
  if (!n.is_string()) throw std::logic_error(std::string(path) + " is not a string (internal: not validated)");
  return n.as_string()->get();
}

std::vector<double> TomlValues::numbers(std::string_view path) const {
  std::vector<double> out;
  for (const toml::node& v : *at(path).as_array()) out.push_back(number_of(v));
  return out;
}

std::vector<std::string> TomlValues::texts(std::string_view path) const {
  std::vector<std::string> out;
  for (const toml::node& v : *at(path).as_array()) out.push_back(v.as_string()->get());
  return out;
}

std::string TomlValues::literal(std::string_view path) const { return toml_value_text(at(path)); }

void TomlValues::copy(std::string_view from, std::string_view to) {
  if (!writable_) throw std::logic_error("TomlValues: a read-only tree");
  set_at(*writable_, to, at(from));
  written_.emplace_back(to);
}

void TomlValues::set_numbers(std::string_view path, const std::vector<double>& values) {
  if (!writable_) throw std::logic_error("TomlValues: a read-only tree");
  toml::array a;
  for (double v : values) a.push_back(v);
  set_at(*writable_, path, a);
  written_.emplace_back(path);
}

}  // namespace hmco::config
