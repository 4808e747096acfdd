#pragma once
// The joystick's [scenario] options (engine/MODEL.md §6.1, thesis §5.1). A cell keeps them in its
// boxes (CellOptions::registered, engine/any_options.hpp); joystick_options reads them back, the
// defaults below for a cell that states none. Described field by field in joystick_registration.cpp.
#include <span>

#include "engine/options.hpp"

namespace hmco {

enum class TwistField { kUniform, kLinearX, kVortex };          // engine/MODEL.md §6.1 `twist_field`
inline constexpr EnumName<TwistField> kTwistFieldNames[] = {
    {TwistField::kUniform, "uniform"}, {TwistField::kLinearX, "linear_x"}, {TwistField::kVortex, "vortex"}};
constexpr std::span<const EnumName<TwistField>> enum_names(TwistField) { return kTwistFieldNames; }

// The families a joystick agent may have (`agents.*.policy`).
inline constexpr PolicyFamily kJoystickPolicies[] = {PolicyFamily::kRotation, PolicyFamily::kRbf};

// Joystick, indirect shared control (engine/MODEL.md §6.1, thesis §5.1).
struct JoystickOptions {
  double screen = 70.0;             // side L of the square screen [units]; thesis §5.1.2
  double twist_rad = 0.0;           // joystick twist β (uniform field) or β at x = 0 [rad]
  TwistField twist_field = TwistField::kUniform;
  double twist_end_rad = 0.0;       // β at x = L for `linear_x`; vortex: β at the screen corners [rad]
  StartMode start = StartMode::kFixed;
  double start_x = 35.0;            // fixed start cursor [units]; default the centre
  double start_y = 35.0;
  double reach_radius = 1.0;        // target reached when ‖q − p'‖ ≤ this [units]; chosen here
  double human_noise_rad = 0.0;     // η ~ U(−η_max, η_max) on the human's direction [rad]; thesis §6.3
  // A task that changes (engine/MODEL.md §6.5): after the run's t-th policy update β is shifted by
  // twist_change_rad · clamp((t − twist_change_update + 1) / twist_change_span, 0, 1).
  double twist_change_rad = 0.0;    // Δβ [rad]; 0 = a stationary task (default)
  int twist_change_update = 1;      // u: the first update after which the shift applies
  int twist_change_span = 1;        // D: updates over which Δβ is reached (1 = a step, more = a drift)

  bool operator==(const JoystickOptions&) const = default;  // field by field (tests)
};

// The cell's joystick options (the defaults when it keeps none).
inline const JoystickOptions& joystick_options(const CellOptions& cell) {
  static const JoystickOptions kDefault{};
  const JoystickOptions* o = cell.registered.get<JoystickOptions>();
  return o ? *o : kDefault;
}
// To change them (setup only: a cell that lanes read is not changed).
inline JoystickOptions& joystick_options(CellOptions& cell) { return cell.registered.edit<JoystickOptions>(); }

}  // namespace hmco
