#pragma once
// What the per-cell computations of the summary know about each parameter of a result file.
#include <numbers>
#include <string>
#include <vector>

#include "analysis/results/result_reader.hpp"

namespace hmco::summary {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct ParamInfo {
  std::string agent, gain;  // "machine.kd" → "machine", "kd" (split at the first '.')
  bool angle = false;       // an angle (units "rad" of a scenario with angles), shown and judged in degrees
};

// One entry per parameter, file order; `angles` says whether "rad" parameters are angles.
inline std::vector<ParamInfo> param_info(const results::ResultFile& f, bool angles) {
  std::vector<ParamInfo> info(static_cast<std::size_t>(f.params));
  for (std::size_t h = 0; h < info.size(); ++h) {
    const std::string& name = f.param_names[h];
    const std::size_t dot = name.find('.');
    info[h].agent = name.substr(0, dot);
    info[h].gain = dot == std::string::npos ? name : name.substr(dot + 1);
    info[h].angle = angles && f.param_units[h] == "rad";
  }
  return info;
}

// θ_final of run r, parameter h.
inline double final_theta(const results::ResultFile& f, std::int64_t r, std::int64_t h) {
  return f.theta_final[static_cast<std::size_t>(r * f.params + h)];
}

}  // namespace hmco::summary
