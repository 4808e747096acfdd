#pragma once
// Shared helpers of the study-config tests: load from text, and a field-by-field dump of a cell so
// two cells compare with one EXPECT_EQ and a readable diff.
#include <sstream>
#include <string>
#include <vector>

#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"
#include "studies/config/study_loader.hpp"

namespace hmco::config::testing {

inline Study load(const std::string& text, const std::vector<std::string>& sets = {}) {
  return load_study_text(text, sets, "test.toml");
}

inline const char* kJoystickMinimal = "[scenario]\nkind = \"joystick\"\n";
inline const char* kSeesawMinimal = "[scenario]\nkind = \"seesaw\"\n";

inline std::string dump(const std::vector<double>& v) {
  std::ostringstream os;
  os.precision(17);
  for (double x : v) os << x << ",";
  return os.str();
}

inline std::string dump(const CellOptions& c) {
  std::ostringstream os;
  os.precision(17);
  const JoystickOptions& j = joystick_options(c);
  const SeesawOptions& s = seesaw_options(c);
  const LearningOptions& l = c.learning;
  os << int(c.scenario) << "|" << j.screen << "," << j.twist_rad << "," << int(j.twist_field) << ","
     << j.twist_end_rad << "," << int(j.start) << "," << j.start_x << "," << j.start_y << "," << j.reach_radius
     << "," << j.human_noise_rad << "|" << s.inertia << "," << s.human_kp << "," << s.human_kd << ","
     << s.human_noise << "," << int(s.start) << "," << s.angle0_max << "," << s.angle0 << "," << s.fall_angle
     << "|" << l.horizon << "," << l.dt << "," << l.gamma << "," << int(l.return_kind) << "," << l.alpha0 << ","
     << int(l.alpha_schedule) << "," << l.alpha_power << "," << int(l.update) << "," << l.lm_lambda0 << ","
     << l.lm_lambda_decay << "," << l.n_min << "," << l.n_max << "," << l.grad_rel_tol << "," << l.grad_abs_tol
     << "," << l.update_on_nmax << "," << l.max_updates << "," << l.max_episodes << "," << l.theta_tol << ","
     << l.patience << "," << l.theta_abs_max << "," << l.sync << "|" << c.record_episodes;
  for (const AgentOptions& a : c.agents) {
    os << "|" << a.name << "," << int(a.policy) << "," << a.rbf_grid << "," << int(a.exploration) << ",";
    for (int g : a.learns) os << g << ";";
    os << a.fixed_kp << "," << a.fixed_kd << "," << a.sigma << "," << a.sigma_min << "," << a.sigma_decay << ","
       << dump(a.init) << dump(a.lower) << dump(a.upper);
    for (const std::string& n : a.param_names) os << n << ";";
    for (const std::string& u : a.param_units) os << u << ";";
  }
  return os.str();
}

}  // namespace hmco::config::testing
