#include "engine/study.hpp"

#include <algorithm>

namespace hmco {

const char* status_name(Status s) {
  switch (s) {
    case Status::kPending: return "pending";
    case Status::kConverged: return "converged";
    case Status::kMaxUpdates: return "max_updates";
    case Status::kBudget: return "budget";
    case Status::kDiverged: return "diverged";
  }
  return "unknown";
}

int total_params(const CellOptions& cell) {
  int p = 0;
  for (const AgentOptions& a : cell.agents) p += static_cast<int>(a.init.size());
  return p;
}

RunSpec Study::run_spec(std::int64_t run) const {
  RunSpec s;
  s.run = run;
  s.cell = static_cast<std::int32_t>(run / replicates);
  s.replicate = static_cast<std::int32_t>(run % replicates);
  s.stream_id = streams == Streams::kPaired ? static_cast<std::uint64_t>(s.replicate)
                                            : static_cast<std::uint64_t>(run);
  return s;
}

int Study::num_params() const { return cells.empty() ? 0 : total_params(cells.front()); }
int Study::num_agents() const { return cells.empty() ? 0 : static_cast<int>(cells.front().agents.size()); }

// Without sync, agents update at their own times and each update is one row of the trace.
static int trace_rows(const CellOptions& c) {
  const int per_agent = c.learning.max_updates;
  const int agents = static_cast<int>(c.agents.size());
  return 1 + (c.learning.sync || agents <= 1 ? per_agent : per_agent * agents);
}

int Study::max_trace_rows() const {
  int rows = 1;
  for (const CellOptions& c : cells) rows = std::max(rows, trace_rows(c));
  return rows;
}

std::int64_t Study::max_episode_rows() const {
  std::int64_t rows = 0;
  for (const CellOptions& c : cells) {
    std::int64_t bound = c.learning.max_episodes;
    if (c.learning.update_on_nmax) {
      // Every loop ends in an update, so updates × n_max bounds the episodes too.
      const std::int64_t by_updates =
          static_cast<std::int64_t>(trace_rows(c) - 1) * c.learning.n_max;
      bound = std::min(bound, by_updates);
    }
    rows = std::max(rows, bound);
  }
  return rows;
}

std::vector<std::string> Study::param_names() const {
  std::vector<std::string> names;
  if (cells.empty()) return names;
  for (const AgentOptions& a : cells.front().agents)
    for (const std::string& p : a.param_names) names.push_back(a.name + "." + p);
  return names;
}

std::vector<std::string> Study::param_units() const {
  std::vector<std::string> units;
  if (cells.empty()) return units;
  for (const AgentOptions& a : cells.front().agents)
    for (const std::string& u : a.param_units) units.push_back(u);
  return units;
}

std::vector<std::string> Study::agent_names() const {
  std::vector<std::string> names;
  if (cells.empty()) return names;
  for (const AgentOptions& a : cells.front().agents) names.push_back(a.name);
  return names;
}

}  // namespace hmco
