#pragma once
// [study.precision] (engine/study.hpp; analysis/results/FORMAT.md §4.4): the rules between its keys
// and study.replicates that no single key's range states, and its defaults filled in so the resolved
// config states the whole rule. The keys and their ranges are study_fields()' (engine/option_fields.cpp).
#include <toml++/toml.h>

namespace hmco::config {

// Without a [study.precision] table: nothing. With one: half_width and max_replicates must be given,
// batch ≤ max_replicates, and study.replicates, if given, equals max_replicates (the stride of the
// run indices); then study.replicates = max_replicates and the defaults of metric and batch are set.
// Throws ConfigError naming the key and its allowed range. Call after validate_tree, before fill_defaults.
void complete_precision(toml::table& root);

}  // namespace hmco::config
