#pragma once
// The joystick's adapting human (engine/MODEL.md §6.4): visuomotor-rotation adaptation by the
// two-state model (Smith, Ghazizadeh & Shadmehr 2006, PLoS Biol 4:e179). The human aims with its
// compensation x, u_h = R(η − x) d, so ψ = β(p) + η − x − θ(p). After every episode n
//     x_f ← A_f x_f + B_f e_n,   x_s ← A_s x_s + B_s e_n,   x = x_f + x_s,
// e_n = the mean over the episode's moving steps of the signed angle from d to the cursor's step
// [rad] (positive counter-clockwise, so e > 0 when ψ > 0 and x moves towards β − θ). "one_state"
// is the slow process alone (B_f = 0, x_f = 0). Options live in CellOptions::registered (a cell
// without them has the fixed human of §6.1, so every existing study builds the same CellOptions).
#include <cmath>
#include <span>

#include "engine/options.hpp"

namespace hmco {

enum class JoystickAdapt { kNone, kOneState, kTwoState };
inline constexpr EnumName<JoystickAdapt> kJoystickAdaptNames[] = {{JoystickAdapt::kNone, "none"},
                                                                  {JoystickAdapt::kOneState, "one_state"},
                                                                  {JoystickAdapt::kTwoState, "two_state"}};
constexpr std::span<const EnumName<JoystickAdapt>> enum_names(JoystickAdapt) { return kJoystickAdaptNames; }

struct JoystickHumanOptions {
  JoystickAdapt adapt = JoystickAdapt::kNone;
  double retention_fast = 0.59;     // A_f ∈ [0, 1]; Smith et al. 2006
  double rate_fast = 0.21;          // B_f ∈ [0, 1]
  double retention_slow = 0.992;    // A_s ∈ [0, 1]
  double rate_slow = 0.02;          // B_s ∈ [0, 1]
  double x0_rad = 0.0;              // initial compensation, all of it in the slow process [rad]

  bool operator==(const JoystickHumanOptions&) const = default;
};

// The two processes of one human.
struct TwoState {
  double fast = 0.0, slow = 0.0;
  double total() const { return fast + slow; }
};

// One trial's update (the hand recursion the tests compare against). one_state: x_f stays 0.
inline TwoState adapt_two_state(const JoystickHumanOptions& o, TwoState x, double error) {
  const bool two = o.adapt == JoystickAdapt::kTwoState;
  return {two ? o.retention_fast * x.fast + o.rate_fast * error : 0.0,
          o.retention_slow * x.slow + o.rate_slow * error};
}

// Signed angle from direction (dx, dy) to step (mx, my) [rad], (−π, π].
inline double signed_angle(double dx, double dy, double mx, double my) {
  return std::atan2(dx * my - dy * mx, dx * mx + dy * my);
}

// The cell's adapting-human options, or nullptr for the fixed human.
inline const JoystickHumanOptions* joystick_human(const CellOptions& cell) {
  const JoystickHumanOptions* h = cell.registered.get<JoystickHumanOptions>();
  return h && h->adapt != JoystickAdapt::kNone ? h : nullptr;
}

}  // namespace hmco
