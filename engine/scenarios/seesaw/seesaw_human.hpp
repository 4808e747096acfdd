#pragma once
// The seesaw's adapting human (engine/MODEL.md §6.4): error-and-effort learning with forgetting
// (Emken, Benitez, Sideris, Bobrow & Reinkensmeyer 2007, J Neurophysiol 97:3997). After every
// episode n the human's stiffness becomes
//     k_ph ← clamp(f·k_ph + g·E_n, kp_min, kp_max),   E_n = (1/K_n) Σ_k |φ_{k+1}|,
// the mean absolute beam angle after each of the episode's K_n steps (the error e_t of the reward,
// thesis Eq. 5.14) [rad]. f < 1 is the effort-saving forgetting, g [N m/rad²] the error gain.
// Options live in CellOptions::registered (a cell without them has the fixed human of §6.2, so every
// existing study builds the same CellOptions as before).
#include <algorithm>
#include <string_view>
#include <span>

#include "engine/options.hpp"

namespace hmco {

enum class HumanAdapt { kNone, kErrorEffort };
inline constexpr EnumName<HumanAdapt> kHumanAdaptNames[] = {{HumanAdapt::kNone, "none"},
                                                            {HumanAdapt::kErrorEffort, "error_effort"}};
constexpr std::span<const EnumName<HumanAdapt>> enum_names(HumanAdapt) { return kHumanAdaptNames; }

struct SeesawHumanOptions {
  HumanAdapt adapt = HumanAdapt::kNone;
  double retention = 0.95;          // f ∈ (0, 1]: per-episode retention (1 − f = forgetting); chosen here
  double rate = 5.0;                // g ≥ 0 [N m/rad per rad of mean |φ|]; chosen here (MODEL §6.4)
  double kp_min = 0.0;              // clamp of k_ph [N m/rad]
  double kp_max = 1000.0;

  bool operator==(const SeesawHumanOptions&) const = default;
};

// One adaptation step (the hand recursion the tests compare against).
inline double adapt_human_kp(const SeesawHumanOptions& o, double kp, double mean_abs_angle) {
  return std::clamp(o.retention * kp + o.rate * mean_abs_angle, o.kp_min, o.kp_max);
}

// The cell's adapting-human options, or nullptr for the fixed human.
inline const SeesawHumanOptions* seesaw_human(const CellOptions& cell) {
  const SeesawHumanOptions* h = cell.registered.get<SeesawHumanOptions>();
  return h && h->adapt != HumanAdapt::kNone ? h : nullptr;
}

}  // namespace hmco
