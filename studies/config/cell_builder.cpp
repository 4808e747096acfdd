#include "studies/config/cell_builder.hpp"

#include <algorithm>
#include <numbers>

#include "engine/study_builders.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/toml_text.hpp"
#include "studies/config/value_check.hpp"

namespace hmco::config {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// Readers for a validated, defaults-filled tree: the keys exist and have the right type.
const toml::node& at(const toml::table& t, const std::string& path) {
  const toml::node* n = node_at(t, path);
  if (!n) throw ConfigError(path, path + " is missing (internal: defaults not filled)");
  return *n;
}
double num(const toml::table& t, const std::string& path) { return number_of(at(t, path)); }
std::int64_t integer(const toml::table& t, const std::string& path) { return at(t, path).as_integer()->get(); }
bool boolean(const toml::table& t, const std::string& path) { return at(t, path).as_boolean()->get(); }
std::string text(const toml::table& t, const std::string& path) { return at(t, path).as_string()->get(); }

std::string num_text(const toml::table& t, const std::string& path) { return toml_value_text(at(t, path)); }

StartMode start_mode(const std::string& s) {
  return s == "fixed" ? StartMode::kFixed : s == "random" ? StartMode::kRandom : StartMode::kContinue;
}

void joystick_scenario(const toml::table& t, JoystickOptions* j) {
  j->screen = num(t, "scenario.screen");
  j->twist_rad = num(t, "scenario.twist_deg") * kDegToRad;
  const std::string field = text(t, "scenario.twist_field");
  j->twist_field = field == "uniform" ? TwistField::kUniform
                   : field == "linear_x" ? TwistField::kLinearX : TwistField::kVortex;
  j->twist_end_rad = num(t, "scenario.twist_deg_end") * kDegToRad;
  j->start = start_mode(text(t, "scenario.start"));
  const toml::array& pos = *at(t, "scenario.start_pos").as_array();
  j->start_x = number_of(*pos.get(0));
  j->start_y = number_of(*pos.get(1));
  j->reach_radius = num(t, "scenario.reach_radius");
  j->human_noise_rad = num(t, "scenario.human_noise_deg") * kDegToRad;
  if (j->start_x > j->screen || j->start_y > j->screen) {
    throw ConfigError("scenario.start_pos", "scenario.start_pos = " + num_text(t, "scenario.start_pos") +
                                                " lies outside the screen: allowed [x, y] each in [0, scenario.screen = " +
                                                num_text(t, "scenario.screen") + "]");
  }
  if (j->reach_radius > j->screen) {
    throw ConfigError("scenario.reach_radius", "scenario.reach_radius = " + num_text(t, "scenario.reach_radius") +
                                                   " exceeds the screen: allowed (0, scenario.screen = " +
                                                   num_text(t, "scenario.screen") + "]");
  }
}

void seesaw_scenario(const toml::table& t, SeesawOptions* s) {
  s->inertia = num(t, "scenario.inertia");
  s->human_kp = num(t, "scenario.human_kp");
  s->human_kd = num(t, "scenario.human_kd");
  s->human_noise = num(t, "scenario.human_noise");
  s->start = start_mode(text(t, "scenario.start"));
  s->angle0_max = num(t, "scenario.angle0_max");
  s->angle0 = num(t, "scenario.angle0");
  s->fall_angle = num(t, "scenario.fall_angle");
}

void learning_options(const toml::table& t, LearningOptions* l) {
  l->horizon = static_cast<int>(integer(t, "scenario.horizon"));
  l->dt = num(t, "scenario.dt");
  l->gamma = num(t, "learning.gamma");
  l->return_kind = text(t, "learning.return") == "thesis" ? ReturnKind::kThesis : ReturnKind::kDiscounted;
  l->alpha0 = num(t, "learning.alpha0");
  const std::string schedule = text(t, "learning.alpha_schedule");
  l->alpha_schedule = schedule == "harmonic" ? AlphaSchedule::kHarmonic
                      : schedule == "constant" ? AlphaSchedule::kConstant : AlphaSchedule::kPower;
  l->alpha_power = num(t, "learning.alpha_power");
  const std::string update = text(t, "learning.update");
  l->update = update == "sga" ? UpdateRule::kSga : update == "lm" ? UpdateRule::kLm : UpdateRule::kNatural;
  l->lm_lambda0 = num(t, "learning.lm_lambda0");
  l->lm_lambda_decay = num(t, "learning.lm_lambda_decay");
  l->n_min = static_cast<int>(integer(t, "learning.n_min"));
  l->n_max = static_cast<int>(integer(t, "learning.n_max"));
  l->grad_rel_tol = num(t, "learning.grad_rel_tol");
  l->grad_abs_tol = num(t, "learning.grad_abs_tol");
  l->update_on_nmax = boolean(t, "learning.update_on_nmax");
  l->max_updates = static_cast<int>(integer(t, "learning.max_updates"));
  l->max_episodes = integer(t, "learning.max_episodes");
  l->theta_tol = num(t, "learning.theta_tol");
  l->patience = static_cast<int>(integer(t, "learning.patience"));
  l->theta_abs_max = num(t, "learning.theta_abs_max");
  l->sync = boolean(t, "learning.sync");
  if (l->n_min > l->n_max) {
    throw ConfigError("learning.n_min", "learning.n_min = " + std::to_string(l->n_min) +
                                            " exceeds learning.n_max = " + std::to_string(l->n_max) +
                                            ": allowed n_min in [2, n_max]");
  }
}

// One learned parameter: its initial value and box, in engine units (`scale` converts). Names and
// units come from hmco::describe_parameters once the agent is built.
void add_param(AgentOptions* a, const toml::table& t, const std::string& prefix, const std::string& config_name,
               double scale) {
  const std::string init_key = prefix + ".init." + config_name, bounds_key = prefix + ".bounds." + config_name;
  const double init = num(t, init_key);
  double lo = -kInf, hi = kInf;
  if (const toml::node* b = node_at(t, bounds_key)) {
    lo = number_of(*b->as_array()->get(0));
    hi = number_of(*b->as_array()->get(1));
    if (init < lo || init > hi) {
      throw ConfigError(init_key, init_key + " = " + num_text(t, init_key) + " lies outside " + bounds_key + " = " +
                                      toml_value_text(*b) + ": allowed init within the bounds");
    }
  }
  a->init.push_back(init * scale);
  a->lower.push_back(lo * scale);
  a->upper.push_back(hi * scale);
}

void joystick_agent(const toml::table& t, const std::string& prefix, AgentOptions* a) {
  a->policy = text(t, prefix + ".policy") == "rbf" ? PolicyFamily::kRbf : PolicyFamily::kRotation;
  a->rbf_grid = static_cast<int>(integer(t, prefix + ".rbf_grid"));
  const int params = a->policy == PolicyFamily::kRotation ? 1 : a->rbf_grid * a->rbf_grid;
  for (int h = 0; h < params; ++h) add_param(a, t, prefix, "theta_deg", kDegToRad);
}

void seesaw_agent(const toml::table& t, const std::string& prefix, AgentOptions* a) {
  a->policy = PolicyFamily::kGains;
  a->exploration = text(t, prefix + ".exploration") == "gain" ? Exploration::kGain : Exploration::kAction;
  bool learns[2] = {false, false};
  for (const toml::node& g : *at(t, prefix + ".learns").as_array())
    learns[g.as_string()->get() == "kp" ? 0 : 1] = true;
  const char* gains[2] = {"kp", "kd"};
  for (int i = 0; i < 2; ++i) {
    if (learns[i]) {
      a->learns.push_back(i);
      add_param(a, t, prefix, gains[i], 1.0);
      continue;
    }
    const std::string bounds_key = prefix + ".bounds." + gains[i];
    if (node_at(t, bounds_key)) {
      throw ConfigError(bounds_key, bounds_key + " is set but " + prefix + ".learns = " +
                                        toml_value_text(at(t, prefix + ".learns")) + " does not learn " + gains[i] +
                                        ": bounds are allowed only for learned gains");
    }
    (i == 0 ? a->fixed_kp : a->fixed_kd) = num(t, prefix + ".init." + gains[i]);
  }
}

}  // namespace

CellOptions build_cell(const toml::table& t, ScenarioKind kind) {
  CellOptions cell;
  cell.scenario = kind;
  if (kind == ScenarioKind::kJoystick) joystick_scenario(t, &cell.joystick);
  else seesaw_scenario(t, &cell.seesaw);
  learning_options(t, &cell.learning);
  cell.record_episodes = boolean(t, "record.episodes");

  for (const toml::node& node : *t["agents"].as_array()) {
    AgentOptions a;
    a.name = *(*node.as_table())["name"].value<std::string>();
    const std::string prefix = "agents." + a.name;
    a.sigma = num(t, prefix + ".sigma");
    a.sigma_min = num(t, prefix + ".sigma_min");
    a.sigma_decay = num(t, prefix + ".sigma_decay");
    if (a.sigma_min > a.sigma) {
      throw ConfigError(prefix + ".sigma_min", prefix + ".sigma_min = " + num_text(t, prefix + ".sigma_min") +
                                                   " exceeds " + prefix + ".sigma = " + num_text(t, prefix + ".sigma") +
                                                   ": allowed (0, sigma]");
    }
    if (kind == ScenarioKind::kJoystick) joystick_agent(t, prefix, &a);
    else seesaw_agent(t, prefix, &a);
    describe_parameters(&a);
    cell.agents.push_back(std::move(a));
  }

  const int params = total_params(cell);
  if (params > kMaxParams) {
    throw ConfigError("agents", "agents: " + std::to_string(params) + " learned parameters in total: allowed at most " +
                                    std::to_string(kMaxParams));
  }
  if (cell.learning.update == UpdateRule::kNatural && params > kMaxNaturalParams) {
    throw ConfigError("learning.update", "learning.update = \"natural\" needs at most " +
                                             std::to_string(kMaxNaturalParams) + " parameters in total, this study has " +
                                             std::to_string(params) + ": allowed \"sga\", \"lm\" here");
  }
  return cell;
}

}  // namespace hmco::config
