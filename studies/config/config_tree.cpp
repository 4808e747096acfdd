#include "studies/config/config_tree.hpp"

#include <functional>
#include <optional>
#include <unordered_map>

#include "studies/config/config_error.hpp"

namespace hmco::config {

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const auto dot = path.find('.', start);
    parts.emplace_back(path.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::string join_path(const std::vector<std::string>& parts, std::size_t from) {
  std::string out;
  for (std::size_t i = from; i < parts.size(); ++i) {
    if (i > from) out += '.';
    out += parts[i];
  }
  return out;
}

std::string schema_path(std::string_view path) {
  std::vector<std::string> parts = split_path(path);
  if (parts.size() >= 2 && parts[0] == "agents") parts[1].assign(1, '*');  // not = "*": GCC 12 false -Wrestrict
  return join_path(parts);
}

namespace {

struct NameHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};

std::optional<std::string_view> name_of(const toml::node& agent) {
  const toml::table* t = agent.as_table();
  if (!t) return std::nullopt;
  return (*t)["name"].value<std::string_view>();
}

}  // namespace

// Every agent key of every cell is looked up by its agent's name, and a scan of the array per lookup
// made a study of A agents cost O(A²) per cell (minutes at the agent limit). An index of the last
// array's names answers in O(1); a hit is used only after checking the array itself still has that
// name at that place, and a miss rebuilds the index, so the answer is always the scan's.
const toml::table* find_agent(const toml::table& root, std::string_view name) {
  const toml::array* agents = root["agents"].as_array();
  if (!agents) return nullptr;
  thread_local const toml::array* indexed = nullptr;
  thread_local std::unordered_map<std::string, std::size_t, NameHash, std::equal_to<>> index;
  if (indexed == agents) {
    if (const auto it = index.find(name); it != index.end() && it->second < agents->size() &&
                                          name_of(*agents->get(it->second)) == name)
      return agents->get(it->second)->as_table();
  }
  indexed = agents;
  index.clear();
  const toml::table* found = nullptr;
  for (std::size_t i = 0; i < agents->size(); ++i) {
    const std::optional<std::string_view> n = name_of(*agents->get(i));
    if (!n) continue;
    index.emplace(std::string(*n), i);  // the first of equal names, as the scan finds it
    if (!found && *n == name) found = agents->get(i)->as_table();
  }
  return found;
}

toml::table* find_agent(toml::table& root, std::string_view name) {
  return const_cast<toml::table*>(find_agent(static_cast<const toml::table&>(root), name));
}

std::string agent_names_text(const toml::table& root) {
  std::string out;
  if (const toml::array* agents = root["agents"].as_array())
    for (const toml::node& a : *agents)
      if (const toml::table* t = a.as_table())
        if (auto n = (*t)["name"].value<std::string>()) {
          if (!out.empty()) out += ", ";
          out += *n;
        }
  return out.empty() ? "none" : out;
}

// The table that holds the key `parts.back()`, and the index where the in-table path starts.
static const toml::table* base_table(const toml::table& root, const std::vector<std::string>& parts,
                                     std::size_t* first) {
  if (parts.size() >= 2 && parts[0] == "agents") {
    *first = 2;
    return find_agent(root, parts[1]);
  }
  *first = 0;
  return &root;
}

// Looked up once per key of every cell (build_cell), so it walks the path without allocating.
const toml::node* node_at(const toml::table& root, std::string_view path) {
  const auto next = [&](std::string_view& rest) {
    const auto dot = rest.find('.');
    const std::string_view part = rest.substr(0, dot);
    rest = dot == std::string_view::npos ? std::string_view() : rest.substr(dot + 1);
    return part;
  };
  std::string_view rest = path;
  const toml::table* t = &root;
  std::string_view part = next(rest);
  if (part == "agents" && !rest.empty()) {
    t = find_agent(root, next(rest));
    if (!t || rest.empty()) return nullptr;
    part = next(rest);
  }
  while (!rest.empty()) {
    const toml::node* child = t->get(part);
    t = child ? child->as_table() : nullptr;
    if (!t) return nullptr;
    part = next(rest);
  }
  return t->get(part);
}

void set_at(toml::table& root, std::string_view path, const toml::node& value) {
  const std::vector<std::string> parts = split_path(path);
  std::size_t i = 0;
  toml::table* t = const_cast<toml::table*>(base_table(root, parts, &i));
  if (!t) {
    throw ConfigError(std::string(path), std::string(path) + ": no agent named \"" + parts[1] +
                                             "\" (agents: " + agent_names_text(root) + ")");
  }
  if (i >= parts.size()) throw ConfigError(std::string(path), std::string(path) + " is not a key");
  for (; i + 1 < parts.size(); ++i) {
    toml::node* child = t->get(parts[i]);
    if (!child || !child->is_table()) {
      t->insert_or_assign(parts[i], toml::table{});
      child = t->get(parts[i]);
    }
    t = child->as_table();
  }
  t->insert_or_assign(parts.back(), value);
}

void erase_at(toml::table& root, std::string_view path) {
  const auto dot = path.rfind('.');
  if (dot == std::string_view::npos) {
    root.erase(path);
    return;
  }
  if (const toml::node* parent = node_at(root, path.substr(0, dot)); parent && parent->is_table())
    const_cast<toml::table*>(parent->as_table())->erase(path.substr(dot + 1));
}

}  // namespace hmco::config
