#pragma once
// Learning time of each kept run (summarize.hpp, "Settle"): the first update after which θ stays
// within its tolerance of θ_final, and the loop episodes up to it.
#include <cstdint>
#include <vector>

#include "analysis/summary/run_params.hpp"
#include "analysis/summary/summarize.hpp"

namespace hmco::summary {

struct SettleTimes {
  std::vector<double> updates, episodes;  // one per kept run, in `kept` order
};

SettleTimes settle_times(const results::ResultFile& f, const std::vector<ParamInfo>& info,
                         const std::vector<std::int64_t>& kept, const SummaryOptions& o);

}  // namespace hmco::summary
