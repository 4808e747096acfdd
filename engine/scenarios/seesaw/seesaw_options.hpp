#pragma once
// The seesaw's [scenario] options (engine/MODEL.md §6.2, thesis §5.2). A cell keeps them in its
// boxes (CellOptions::registered, engine/any_options.hpp); seesaw_options reads them back, the
// defaults below for a cell that states none. Described field by field in seesaw_registration.cpp.
#include <span>

#include "engine/options.hpp"

namespace hmco {

// The start modes of a seesaw (nothing carries over between its episodes), the default first.
inline constexpr StartMode kSeesawStartModes[] = {StartMode::kRandom, StartMode::kFixed};

// A seesaw controller gain. Its value is the index AgentOptions::learns holds (0 = kp, 1 = kd), and
// its name is the parameter's name (`agents.*.learns`, `init.kp`, the result file's param_name).
enum class Gain { kKp = 0, kKd = 1 };
inline constexpr EnumName<Gain> kGainNames[] = {{Gain::kKp, "kp"}, {Gain::kKd, "kd"}};
constexpr std::span<const EnumName<Gain>> enum_names(Gain) { return kGainNames; }

// Seesaw, direct shared control (engine/MODEL.md §6.2, thesis §5.2).
struct SeesawOptions {
  double inertia = 1.0;             // J [kg m²]; thesis §5.2.2
  double human_kp = 10.0;           // fixed human stiffness k_ph; thesis §5.2.2
  double human_kd = 0.0;            // fixed human damping k_dh; thesis §5.2.2
  double human_noise = 0.0;         // human torque noise U(−a, a) [N m]; chosen here
  StartMode start = StartMode::kRandom;
  double angle0_max = 0.5;          // random start φ ~ U(−a, a) [rad]; chosen here
  double angle0 = 0.5;              // fixed start φ [rad]
  double fall_angle = 0.0;          // episode ends when |φ| > this [rad]; 0 = never

  bool operator==(const SeesawOptions&) const = default;  // field by field (tests)
};

// The cell's seesaw options (the defaults when it keeps none).
inline const SeesawOptions& seesaw_options(const CellOptions& cell) {
  static const SeesawOptions kDefault{};
  const SeesawOptions* o = cell.registered.get<SeesawOptions>();
  return o ? *o : kDefault;
}
// To change them (setup only: a cell that lanes read is not changed).
inline SeesawOptions& seesaw_options(CellOptions& cell) { return cell.registered.edit<SeesawOptions>(); }

}  // namespace hmco
