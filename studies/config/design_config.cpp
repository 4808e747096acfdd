#include "studies/config/design_config.hpp"

#include <algorithm>
#include <cmath>

#include "engine/limits.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/design_joe_kuo.hpp"
#include "studies/config/toml_text.hpp"
#include "studies/config/value_check.hpp"

namespace hmco::config {
namespace {

constexpr std::int64_t kDefaultSeed = 1;
constexpr bool kDefaultScramble = false;
constexpr int kDefaultLevels = 4;
constexpr int kMaxLevels = 1000;
constexpr std::int64_t kMaxSeed = INT64_MAX;  // a TOML integer

std::string methods_text() {  // "\"grid\", \"sobol\", …" from the name table
  std::string out;
  for (std::string_view name : kDesignMethodNames) out += (out.empty() ? "\"" : ", \"") + std::string(name) + "\"";
  return out;
}

bool uses_scramble(DesignMethod m) { return m == DesignMethod::kSobol || m == DesignMethod::kSaltelli; }

std::string range_key(const std::string& key) { return "design.ranges." + toml_key_text(key); }

std::int64_t integer_in(const toml::node& n, const std::string& key, std::int64_t lo, std::int64_t hi) {
  const auto* i = n.as_integer();
  if (!i || i->get() < lo || i->get() > hi)
    throw ConfigError(key, key + " = " + toml_value_text(n) + (i ? " is out of range" : " is not an integer") +
                               ": allowed an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return i->get();
}

double number_in(const toml::node& n, const std::string& key) {
  if (!(n.is_integer() || n.is_floating_point()) || !std::isfinite(number_of(n)))
    throw ConfigError(key, key + " = " + toml_value_text(n) + " is not a finite number");
  return number_of(n);
}

DesignMethod method_of(const toml::node* n) {
  const std::string key = "design.method";
  if (!n) throw ConfigError(key, "design.method is required in a [design] table: allowed " + methods_text());
  if (const auto* s = n->as_string())
    for (std::size_t i = 0; i < std::size(kDesignMethodNames); ++i)
      if (s->get() == kDesignMethodNames[i]) return static_cast<DesignMethod>(i);
  throw ConfigError(key, key + " = " + toml_value_text(*n) + " is not a design method: allowed " + methods_text());
}

// The key's row for the scenario kind, as a sweep axis is checked (validate.cpp validate_sweep).
const KeySpec* factor_spec(const toml::table& root, const std::string& key, ScenarioKind kind) {
  const std::string where = range_key(key);
  const std::vector<std::string> parts = split_path(key);
  if (parts[0] == "agents" && parts.size() >= 3 && !find_agent(root, parts[1]))
    throw ConfigError(where, where + ": " + key + " names no agent \"" + parts[1] + "\" (agents: " +
                                 agent_names_text(root) + ")");
  const KeySpec* spec = find_key(schema_path(key), kind);
  if (!spec)
    throw ConfigError(where, where + ": " + key + (find_key_any(schema_path(key))
                                                       ? " is not a key of a " + std::string(kind_name(kind)) + " study"
                                                       : " is not a known key, so it cannot be a design factor"));
  if (!spec->sweepable)
    throw ConfigError(where, where + ": " + key + " cannot be a design factor: it is the same for all cells "
                                                  "(a study-level setting or the parameter layout)");
  if (spec->type != ValueType::kInt && spec->type != ValueType::kFloat)
    throw ConfigError(where, where + ": " + key + " is a " + type_name(spec->type) +
                                 " key; a design factor must be a numeric (integer or float) key; vary it in [sweep]");
  return spec;
}

DesignFactor read_factor(const toml::table& root, const std::string& key, const toml::node& v,
                         std::optional<ScenarioKind> kind) {
  const std::string where = range_key(key);
  if (key.find('.') == std::string::npos)  // an unquoted dotted key made nested tables
    throw ConfigError(where, where + " is not a key path: write the key in quotes, e.g. \"learning.alpha0\" = "
                                     "{ low = 0.05, high = 2.0 }");
  const toml::table* t = v.as_table();
  if (!t)
    throw ConfigError(where, where + " = " + toml_value_text(v) +
                                 " is not a range: write { low = ..., high = ..., scale = \"linear\" | \"log\" }");
  for (auto&& [k, _] : *t)
    if (k.str() != "low" && k.str() != "high" && k.str() != "scale")
      throw ConfigError(where + "." + std::string(k.str()), where + "." + std::string(k.str()) +
                                                               " is not a known key: allowed low, high, scale");
  DesignFactor f;
  f.key = key;
  if (kind) f.spec = factor_spec(root, key, *kind);
  const toml::node* base = node_at(root, key);
  f.integer = f.spec ? f.spec->type == ValueType::kInt : (base && base->is_integer());
  for (const char* bound : {"low", "high"}) {
    const toml::node* n = t->get(bound);
    const std::string bkey = where + "." + bound;
    if (!n) throw ConfigError(bkey, bkey + " is required: a range is { low = ..., high = ... } with low < high");
    const double x = number_in(*n, bkey);
    if (f.spec) {
      try {
        check_value(*f.spec, *n, key);
      } catch (const ConfigError& e) {
        throw ConfigError(bkey, bkey + ": " + e.message());
      }
    }
    (std::string_view(bound) == "low" ? f.low : f.high) = x;
  }
  if (!(f.low < f.high))
    throw ConfigError(where, where + ": low = " + bound_text(f.low) + " must be below high = " + bound_text(f.high));
  if (const toml::node* s = t->get("scale")) {
    const auto* text = s->as_string();
    if (!text || (text->get() != "linear" && text->get() != "log"))
      throw ConfigError(where + ".scale", where + ".scale = " + toml_value_text(*s) +
                                              " is not a scale: allowed \"linear\", \"log\"");
    f.log = text->get() == "log";
  }
  if (f.log && !(f.low > 0))
    throw ConfigError(where, where + ": scale = \"log\" needs low > 0 (got low = " + bound_text(f.low) + ")");
  return f;
}

}  // namespace

std::string DesignConfig::method_name() const {
  return std::string(kDesignMethodNames[static_cast<std::size_t>(draws.method)]);
}

std::optional<DesignConfig> read_design(const toml::table& root, std::optional<ScenarioKind> kind,
                                        const std::vector<std::string>& swept) {
  const toml::node* node = root.get("design");
  if (!node) return std::nullopt;
  const toml::table* t = node->as_table();
  if (!t) throw ConfigError("design", "design must be a table, written [design] (got " + toml_value_text(*node) + ")");
  DesignConfig d;
  d.draws.method = method_of(t->get("method"));
  const DesignMethod m = d.draws.method;
  for (auto&& [k, v] : *t) {
    const std::string key = "design." + std::string(k.str());
    const bool known = k.str() == "method" || k.str() == "samples" || k.str() == "seed" || k.str() == "scramble" ||
                       k.str() == "levels" || k.str() == "ranges";
    if (!known)
      throw ConfigError(key, key + " is not a known key: allowed design keys are method, samples, seed, scramble, "
                                   "levels, ranges");
    if (m == DesignMethod::kGrid && k.str() != "method")
      throw ConfigError(key, key + ": method = \"grid\" is the plain [sweep] and takes no other [design] key");
    if (k.str() == "scramble" && !uses_scramble(m))
      throw ConfigError(key, key + " applies to method = \"sobol\" or \"saltelli\" only (method = \"" +
                                   d.method_name() + "\")");
    if (k.str() == "levels" && m != DesignMethod::kMorris)
      throw ConfigError(key, key + " applies to method = \"morris\" only (method = \"" + d.method_name() + "\")");
  }
  if (m == DesignMethod::kGrid) return d;

  const toml::node* samples = t->get("samples");
  if (!samples)
    throw ConfigError("design.samples", "design.samples is required for method = \"" + d.method_name() +
                                            "\": allowed an integer in [1, " + std::to_string(limits::kMaxCells) + "]");
  d.draws.samples = integer_in(*samples, "design.samples", 1, limits::kMaxCells);
  d.draws.seed = static_cast<std::uint64_t>(
      t->get("seed") ? integer_in(*t->get("seed"), "design.seed", 0, kMaxSeed) : kDefaultSeed);
  if (const toml::node* s = t->get("scramble")) {
    if (!s->is_boolean())
      throw ConfigError("design.scramble", "design.scramble = " + toml_value_text(*s) + " is not true or false");
    d.draws.scramble = s->as_boolean()->get();
  } else {
    d.draws.scramble = kDefaultScramble;
  }
  if (const toml::node* l = t->get("levels")) {
    d.draws.levels = static_cast<int>(integer_in(*l, "design.levels", 2, kMaxLevels));
    if (d.draws.levels % 2 != 0)
      throw ConfigError("design.levels", "design.levels = " + std::to_string(d.draws.levels) +
                                             " is odd: allowed an even integer in [2, " + std::to_string(kMaxLevels) +
                                             "] (a step of p/2 levels)");
  } else {
    d.draws.levels = kDefaultLevels;
  }

  const toml::node* ranges_node = t->get("ranges");
  const toml::table* ranges = ranges_node ? ranges_node->as_table() : nullptr;
  if (!ranges || ranges->empty())
    throw ConfigError("design.ranges", "design.ranges is required for method = \"" + d.method_name() +
                                           "\": a table of at least one \"<key>\" = { low = ..., high = ... }");
  if (ranges->size() > static_cast<std::size_t>(kMaxDesignFactors))
    throw ConfigError("design.ranges", "design.ranges has " + std::to_string(ranges->size()) +
                                           " factors: allowed at most " + std::to_string(kMaxDesignFactors) +
                                           " (the Sobol' direction numbers cover " + std::to_string(kSobolDims) +
                                           " dimensions, 2 per factor for saltelli)");
  if (ranges->size() + swept.size() > static_cast<std::size_t>(limits::kMaxSweepAxes))
    throw ConfigError("design.ranges", "design.ranges has " + std::to_string(ranges->size()) + " factors and [sweep] " +
                                           std::to_string(swept.size()) + " axes: allowed at most " +
                                           std::to_string(limits::kMaxSweepAxes) + " together (cell coordinates)");
  for (auto&& [k, v] : *ranges) {
    const std::string key(k.str());
    if (std::find(swept.begin(), swept.end(), key) != swept.end())
      throw ConfigError(range_key(key), range_key(key) + ": " + key +
                                            " is also a [sweep] axis; a key is either swept or a design factor");
    d.factors.push_back(read_factor(root, key, v, kind));
  }
  d.draws.factors = static_cast<int>(d.factors.size());
  d.points = design_point_count(d.draws);  // N ≤ 1e6, d ≤ 32: no overflow
  if (d.points > limits::kMaxCells)
    throw ConfigError("design.samples", "design.samples = " + std::to_string(d.draws.samples) + " with " +
                                            std::to_string(d.factors.size()) + " factors makes " +
                                            std::to_string(d.points) + " " + d.method_name() +
                                            " points: allowed at most " + std::to_string(limits::kMaxCells) +
                                            " cells, i.e. design.samples in [1, " +
                                            std::to_string(limits::kMaxCells / (d.points / d.draws.samples)) + "]");
  return d;
}

void fill_design_defaults(toml::table& root, const DesignConfig& design) {
  toml::table& t = *root["design"].as_table();
  const DesignMethod m = design.draws.method;
  if (m == DesignMethod::kGrid) return;
  if (!t.contains("seed")) t.insert("seed", static_cast<std::int64_t>(design.draws.seed));
  if (uses_scramble(m) && !t.contains("scramble")) t.insert("scramble", design.draws.scramble);
  if (m == DesignMethod::kMorris && !t.contains("levels")) t.insert("levels", std::int64_t{design.draws.levels});
  for (auto&& [k, v] : *t["ranges"].as_table())
    if (toml::table* r = v.as_table(); r && !r->contains("scale")) r->insert("scale", "linear");
}

std::vector<toml::array> design_values(const DesignConfig& design) {
  const std::vector<double> unit = design_unit_points(design.draws);
  const std::size_t d = design.factors.size();
  std::vector<toml::array> out(d);
  for (std::size_t j = 0; j < d; ++j) {
    const DesignFactor& f = design.factors[j];
    toml::array& values = out[j];
    values.reserve(static_cast<std::size_t>(design.points));
    for (std::int64_t i = 0; i < design.points; ++i) {
      const double u = unit[static_cast<std::size_t>(i) * d + j];
      // u = 0 gives low exactly; the clamp keeps a value that rounds past high inside the range.
      double x = f.log ? f.low * std::exp(u * std::log(f.high / f.low)) : f.low + u * (f.high - f.low);
      x = std::clamp(x, f.low, f.high);
      if (f.integer) values.push_back(static_cast<std::int64_t>(std::llround(x)));
      else values.push_back(x);
    }
  }
  return out;
}

}  // namespace hmco::config
