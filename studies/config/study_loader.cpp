#include "studies/config/study_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "analysis/results/input_file.hpp"
#include "engine/limits.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/design_config.hpp"
#include "studies/config/grid.hpp"
#include "studies/config/key_schema.hpp"
#include "studies/config/overrides.hpp"
#include "studies/config/precision_config.hpp"
#include "studies/config/toml_fields.hpp"
#include "engine/toml_limits.hpp"
#include "studies/config/toml_text.hpp"
#include "studies/config/validate.hpp"

namespace hmco::config {

namespace {

// A count as plan_text shows it: exact below 1e15, else 3 digits.
std::string count_text(double x) {
  if (x < 1e15) return std::to_string(static_cast<long long>(x));
  std::ostringstream os;
  os.precision(3);
  os << x;
  return os.str();
}

}  // namespace

toml::table parse_toml(const std::string& text, const std::string& source_name) {
  // Depth and size first: toml++ recurses per dotted key part and would overflow the stack.
  const TomlScan scan = scan_toml(text);
  if (!scan.error.empty()) throw ConfigError("", toml_limit_message(scan, source_name));
  try {
    return toml::parse(std::string_view(text), std::string_view(source_name));
  } catch (const toml::parse_error& e) {
    const auto& where = e.source().begin;
    throw ConfigError("", source_name + ":" + std::to_string(where.line) + ":" + std::to_string(where.column) +
                              ": TOML syntax error: " + std::string(e.description()));
  }
}

namespace {

// The default study.name: the file's stem made a valid name (see kMaxStudyNameLength): characters
// outside [A-Za-z0-9_.-] become '_', leading dots are dropped, the length is cut. An explicit
// study.name is never changed, only checked.
std::string stem_of(const std::string& source_name) {
  std::string stem = std::filesystem::path(source_name).stem().string();
  for (char& c : stem)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  stem.erase(0, stem.find_first_not_of('.'));
  if (stem.size() > kMaxStudyNameLength) stem.resize(kMaxStudyNameLength);
  return stem.empty() ? Study{}.name : stem;
}

// cells × replicates within limits::kMaxRuns, named by the key that multiplies the cells.
void check_runs(std::int64_t cells, std::int64_t replicates) {
  if (replicates <= limits::kMaxRuns / cells) return;
  throw ConfigError("study.replicates",
                    "study.replicates = " + std::to_string(replicates) + " with " + std::to_string(cells) +
                        " sweep cells makes " + count_text(static_cast<double>(cells) * static_cast<double>(replicates)) +
                        " runs: allowed at most " + bound_text(static_cast<double>(limits::kMaxRuns)) +
                        " runs (cells × replicates), i.e. study.replicates in [1, " +
                        std::to_string(limits::kMaxRuns / cells) + "] for " + std::to_string(cells) + " cells");
}

// The resolved config is what a journal and a result file store and every reader parses again under
// the limits of toml_limits.hpp, so it must be within them too (defaults and the shortest float texts
// can make it longer than the study file, e.g. a long literal string written back escaped).
void check_resolved_text(const std::string& text) {
  const TomlScan scan = scan_toml(text);
  if (scan.error.empty()) return;
  throw ConfigError("", "the resolved study config (defaults filled in, as stored in the result file) is beyond a "
                        "limit: " + toml_limit_message(scan, "resolved config"));
}

}  // namespace

Study load_study_text(const std::string& toml_text, const std::vector<std::string>& overrides,
                      const std::string& source_name, const std::atomic<bool>* stop) {
  toml::table root = parse_toml(toml_text, source_name);
  normalize_agents(root);
  apply_overrides(root, overrides);
  const ScenarioKind kind = scenario_kind(root);
  validate_tree(root, kind);
  complete_precision(root);
  const std::vector<AxisDef> axes = validate_sweep(root, kind, stop);
  std::vector<std::string> sweep_keys;
  for (const AxisDef& a : axes) sweep_keys.push_back(a.key);
  const std::optional<DesignConfig> design = read_design(root, kind, sweep_keys);
  fill_defaults(root, kind, stem_of(source_name));
  if (design) fill_design_defaults(root, *design);

  std::set<std::string> swept(sweep_keys.begin(), sweep_keys.end());  // each cell derives its own defaults
  if (design)
    for (const DesignFactor& f : design->factors) swept.insert(f.key);
  fill_derived_defaults(root, kind, swept);

  Study study;
  read_fields(root, study_fields().fields(), "", &study);
  check_runs(grid_cells(axes, design ? design->points : 1), study.replicates);
  expand_grid(root, kind, axes, design ? &*design : nullptr, &study, stop);
  study.resolved_toml = config_text(root, kind);
  check_resolved_text(study.resolved_toml);
  return study;
}

Study load_study_file(const std::string& path, const std::vector<std::string>& overrides,
                      const std::atomic<bool>* stop) {
  const results::InputFile in(path);  // a FIFO or a device is refused, never waited on
  if (!in.ok()) throw ConfigError("", "cannot read study file " + path + ": " + in.problem());
  // At most one byte past the limit, so a huge file is refused without reading it all.
  std::string text;
  char buf[65536];
  while (text.size() <= kMaxTomlBytes) {
    const ssize_t n = ::read(in.fd(), buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ConfigError("", "cannot read study file " + path + ": " + std::strerror(errno));
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  if (text.size() > kMaxTomlBytes) {
    throw ConfigError("", path + ": the study file is larger than " + std::to_string(kMaxTomlBytes) +
                              " bytes (16 MiB), the most allowed");
  }
  return load_study_text(text, overrides, path, stop);
}

std::int64_t episode_bound(const CellOptions& cell) {
  const LearningOptions& l = cell.learning;
  std::int64_t bound = l.max_episodes;
  if (l.update_on_nmax) {
    const std::int64_t agents = std::max<std::int64_t>(1, static_cast<std::int64_t>(cell.agents.size()));
    const std::int64_t updates = l.sync ? l.max_updates : l.max_updates * agents;
    bound = std::min(bound, updates * l.n_max);
  }
  return bound;
}


std::string plan_text(const Study& s) {
  std::ostringstream os;
  const char* kind = s.cells.empty() ? "?" : kind_name(s.cells.front().scenario);
  os << "study " << s.name << " (" << kind << "), seed " << s.seed << ", streams "
     << to_string(s.streams) << "\n";
  os << "parameters:";
  const std::vector<std::string> names = s.param_names(), units = s.param_units();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i == 8 && names.size() > 10) {
      os << " … (" << names.size() << " in total)";
      break;
    }
    os << " " << names[i] << " [" << units[i] << "]";
  }
  os << "\n";
  if (s.axes.empty()) {
    os << "axes: none (one cell)\n";
  } else {
    const std::size_t sweep_axes = s.design ? s.design->first_factor : s.axes.size();
    os << "axes (first slowest):\n";
    for (std::size_t i = 0; i < sweep_axes; ++i) {
      const SweepAxis& a = s.axes[i];
      os << "  " << a.key << " → " << a.variable << " (" << a.labels.size() << "):";
      for (const std::string& l : a.labels) os << " " << l;
      os << "\n";
    }
    if (s.design) {
      const StudyDesign& d = *s.design;
      os << "design " << d.method << " (fastest): " << d.points << " points per sweep cell, samples " << d.samples
         << ", seed " << d.seed;
      if (d.method == "sobol" || d.method == "saltelli") os << ", scramble " << (d.scramble ? "true" : "false");
      if (d.levels > 0) os << ", levels " << d.levels;
      os << "\n";
      for (std::size_t i = sweep_axes; i < s.axes.size(); ++i) {
        const SweepAxis& a = s.axes[i];
        const auto [lo, hi] = std::minmax_element(a.numbers.begin(), a.numbers.end());
        os << "  " << a.key << " → " << a.variable << " (factor, values in [" << *lo << ", " << *hi << "])\n";
      }
    }
  }
  os << "cells: " << s.cells.size();
  if (s.design)
    os << " (" << static_cast<std::int64_t>(s.cells.size()) / s.design->points << " sweep cells × " << s.design->points
       << " design points)";
  os << "\n";
  double steps = 0;
  for (std::size_t c = 0; c < s.cells.size(); ++c) {
    const CellOptions& cell = s.cells[c];
    const double bound = static_cast<double>(episode_bound(cell));
    steps += static_cast<double>(s.replicates) * bound * cell.learning.horizon;
    os << "  cell " << c << ":";
    if (s.axes.empty()) os << " (base config)";
    for (std::size_t i = 0; i < s.axes.size(); ++i)
      os << (i ? ", " : " ") << s.axes[i].variable << " = " << s.axes[i].labels[s.cell_index[c][i]];
    os << "  [≤ " << count_text(bound) << " episodes × K " << cell.learning.horizon << " per run]\n";
  }
  if (s.precise()) {
    os << "precision: each cell gets batches of " << s.precision_batch << " replicates until the 95% CI of "
       << to_string(s.precision_metric) << " has half-width ≤ " << bound_text(s.precision_half_width) << ", at most "
       << s.precision_max_replicates << " replicates\n";
    os << "runs: at most " << s.num_runs() << " (" << s.cells.size() << " cells × " << s.precision_max_replicates
       << " max_replicates; a maximum, each cell stops when its CI is precise enough)\n";
  } else {
    os << "runs: " << s.num_runs() << " (" << s.cells.size() << " cells × " << s.replicates << " replicates)\n";
  }
  os << "env steps: ≤ " << count_text(steps) << " (upper bound: runs × episode bound × horizon)\n";
  return os.str();
}

}  // namespace hmco::config
