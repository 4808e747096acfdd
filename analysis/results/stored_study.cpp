#include "analysis/results/stored_study.hpp"

#include <algorithm>
#include <cmath>

namespace hmco::results {

hmco::Study stored_study(const ResultFile& f) {
  hmco::Study s;
  s.name = f.study_name;
  s.seed = f.seed;
  if (!parse(f.streams, &s.streams))
    throw FormatError(f.path + ": root attribute 'streams' = \"" + f.streams + "\" is not a stream layout");
  s.replicates = f.replicates;
  s.resolved_toml = f.config_toml;

  // Every cell has the file's parameter layout: agents by name, each with its parameters (the
  // param_name prefix "<agent>.") in file order.
  CellOptions cell;
  cell.learning.sync = true;                       // trace rows = 1 + max_updates, as stored
  cell.learning.max_updates = static_cast<int>(std::max<std::int64_t>(f.updates - 1, 0));
  cell.record_episodes = f.episodes > 0;           // episode rows = max_episodes, as stored
  cell.learning.update_on_nmax = false;
  cell.learning.max_episodes = f.episodes;
  for (const std::string& agent : f.agent_names) {
    AgentOptions a;
    a.name = agent;
    for (std::size_t h = 0; h < f.param_names.size(); ++h) {
      const std::string& name = f.param_names[h];
      if (name.size() <= agent.size() || name.compare(0, agent.size(), agent) != 0 || name[agent.size()] != '.')
        continue;
      a.param_names.push_back(name.substr(agent.size() + 1));
      a.param_units.push_back(f.param_units[h]);
      a.init.push_back(0.0);
    }
    cell.agents.push_back(std::move(a));
  }
  s.cells.assign(static_cast<std::size_t>(f.cells), cell);

  // Each axis as its per-cell values: value i is cell i's, so the stored per-cell variable is the same.
  for (const CellCoordinate& c : f.axes) {
    SweepAxis a;
    a.key = c.config_key;
    a.variable = c.variable;
    a.numeric = c.numeric;
    a.numbers = c.numbers;
    a.labels = c.labels;
    s.axes.push_back(std::move(a));
  }
  if (!s.axes.empty())
    for (std::int64_t c = 0; c < f.cells; ++c) s.cell_index.emplace_back(s.axes.size(), static_cast<int>(c));

  if (s.param_names() != f.param_names)
    throw FormatError(f.path + ": its param_name values are not <agent>.<parameter> of its agents in order");
  if (std::any_of(f.human_kp_final.begin(), f.human_kp_final.end(), [](double x) { return !std::isnan(x); }))
    throw FormatError(f.path + ": it holds an adapting human's variables, which only a built-in scenario writes");
  return s;
}

}  // namespace hmco::results
