#pragma once
// Addressing keys of a parsed study by their user-facing path. Agents live in the [[agents]] array
// but are addressed by name ("agents.machine.sigma"), so every lookup goes through these helpers.
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace hmco::config {

std::vector<std::string> split_path(std::string_view path);  // on '.', names never contain one
std::string join_path(const std::vector<std::string>& parts, std::size_t from = 0);

// "agents.machine.init.kd" → "agents.*.init.kd"; other paths unchanged.
std::string schema_path(std::string_view path);

toml::table* find_agent(toml::table& root, std::string_view name);
const toml::table* find_agent(const toml::table& root, std::string_view name);
std::string agent_names_text(const toml::table& root);  // "machine, m2" for error messages

// The node at a user path, or nullptr (no such agent, table or key).
const toml::node* node_at(const toml::table& root, std::string_view path);
// Set a value, creating intermediate tables; throws ConfigError for an unknown agent name.
void set_at(toml::table& root, std::string_view path, const toml::node& value);
// Removes the key at `path` if it is there (its parent tables stay).
void erase_at(toml::table& root, std::string_view path);

}  // namespace hmco::config
