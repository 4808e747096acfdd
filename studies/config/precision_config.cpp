#include "studies/config/precision_config.hpp"

#include <string>

#include "engine/study.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/key_schema.hpp"
#include "studies/config/toml_fields.hpp"
#include "studies/config/toml_values.hpp"

namespace hmco::config {

namespace {

const Field& study_field(std::string_view key) { return *study_fields().find(key); }

std::int64_t integer_at(const toml::table& root, std::string_view key) {
  return *node_at(root, key)->value<std::int64_t>();  // validate_tree checked it is an integer in range
}

void set_default(toml::table& root, std::string_view key) {
  if (node_at(root, key)) return;
  const Field& f = study_field(key);
  const toml::table value = toml_value(f, f.get(&static_cast<const Study&>(Study{})));
  set_at(root, key, *value.get("v"));
}

}  // namespace

void complete_precision(toml::table& root) {
  if (!node_at(root, "study.precision")) return;
  for (const char* key : {"study.precision.half_width", "study.precision.max_replicates"})
    if (!node_at(root, key))
      throw ConfigError(key, std::string(key) + " is required with [study.precision]: allowed " +
                                 allowed_text(*find_key_any(key)));
  const std::int64_t max = integer_at(root, "study.precision.max_replicates");
  if (const toml::node* batch = node_at(root, "study.precision.batch"); batch && *batch->value<std::int64_t>() > max)
    throw ConfigError("study.precision.batch", "study.precision.batch = " + std::to_string(*batch->value<std::int64_t>()) +
                                                   " is more than study.precision.max_replicates = " +
                                                   std::to_string(max) + ": allowed [1, " + std::to_string(max) + "]");
  if (const toml::node* given = node_at(root, "study.replicates"); given && *given->value<std::int64_t>() != max)
    throw ConfigError("study.replicates",
                      "study.replicates = " + std::to_string(*given->value<std::int64_t>()) +
                          " with [study.precision]: the precision rule decides the replicates per cell; study.replicates "
                          "may be left out, or must equal study.precision.max_replicates = " + std::to_string(max) +
                          " (the stride of the run indices and random streams)");
  set_at(root, "study.replicates", toml::value<std::int64_t>(max));
  set_default(root, "study.precision.metric");
  set_default(root, "study.precision.batch");
}

}  // namespace hmco::config
