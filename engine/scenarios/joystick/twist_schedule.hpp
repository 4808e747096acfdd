#pragma once
// The joystick's task change (engine/MODEL.md §6.5): the share of Δβ in force after the run's t-th
// policy update. One definition for the engine (JoystickScenario) and `hmco summarize` (the final
// β a run is judged against); hmco.scenarios.joystick.twist_change_fraction is its Python twin.
#include <algorithm>

namespace hmco {

// clamp((t − u + 1) / D, 0, 1): 0 before update u, Δβ/D more after each update from u on, 1 from
// update u + D − 1 on (D = 1: a step after update u). Exact 0 and 1 at the ends.
inline double twist_change_fraction(long long t, long long change_update, long long span) {
  if (t < change_update) return 0.0;
  if (t - change_update + 1 >= span) return 1.0;
  return static_cast<double>(t - change_update + 1) / static_cast<double>(span);
}

// The first update count t from which the task no longer changes (u + D − 1).
inline long long twist_settled_update(long long change_update, long long span) {
  return change_update + std::max(span, 1LL) - 1;
}

}  // namespace hmco
