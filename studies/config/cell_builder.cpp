#include "studies/config/cell_builder.hpp"

#include <algorithm>

#include "engine/study_builders.hpp"
#include "studies/config/config_error.hpp"
#include "studies/config/config_tree.hpp"
#include "studies/config/toml_text.hpp"
#include "studies/config/value_check.hpp"

namespace hmco::config {

namespace {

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

// An enum key by its name table (engine/options.hpp). The tree is validated, so an unknown name is
// an internal error, never a silent fall-through to some value.
template <NamedEnum E>
E enum_value(const toml::table& t, const std::string& path) {
  const std::string name = text(t, path);
  E value{};
  if (!parse(name, &value))
    throw ConfigError(path, path + " = \"" + shown(name) + "\" is not an allowed value (internal: not validated)");
  return value;
}

void joystick_scenario(const toml::table& t, JoystickOptions* j) {
  j->screen = num(t, "scenario.screen");
  j->twist_rad = num(t, "scenario.twist_deg") * kDegToRad;
  j->twist_field = enum_value<TwistField>(t, "scenario.twist_field");
  j->twist_end_rad = num(t, "scenario.twist_deg_end") * kDegToRad;
  j->start = enum_value<StartMode>(t, "scenario.start");
  const toml::array& pos = *at(t, "scenario.start_pos").as_array();
  j->start_x = number_of(*pos.get(0));
  j->start_y = number_of(*pos.get(1));
  j->reach_radius = num(t, "scenario.reach_radius");
  j->human_noise_rad = num(t, "scenario.human_noise_deg") * kDegToRad;
}

void seesaw_scenario(const toml::table& t, SeesawOptions* s) {
  s->inertia = num(t, "scenario.inertia");
  s->human_kp = num(t, "scenario.human_kp");
  s->human_kd = num(t, "scenario.human_kd");
  s->human_noise = num(t, "scenario.human_noise");
  s->start = enum_value<StartMode>(t, "scenario.start");
  s->angle0_max = num(t, "scenario.angle0_max");
  s->angle0 = num(t, "scenario.angle0");
  s->fall_angle = num(t, "scenario.fall_angle");
}

void learning_options(const toml::table& t, LearningOptions* l) {
  l->horizon = static_cast<int>(integer(t, "scenario.horizon"));
  l->dt = num(t, "scenario.dt");
  l->gamma = num(t, "learning.gamma");
  l->return_kind = enum_value<ReturnKind>(t, "learning.return");
  l->alpha0 = num(t, "learning.alpha0");
  l->alpha_schedule = enum_value<AlphaSchedule>(t, "learning.alpha_schedule");
  l->alpha_power = num(t, "learning.alpha_power");
  l->update = enum_value<UpdateRule>(t, "learning.update");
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
}

// One learned parameter: its initial value and box, in engine units (`scale` converts). Names and
// units come from hmco::describe_parameters once the agent is built; hmco::is_valid checks that
// init lies within the box.
void add_param(AgentOptions* a, const toml::table& t, const std::string& prefix, const std::string& config_name,
               double scale) {
  const std::string init_key = prefix + ".init." + config_name, bounds_key = prefix + ".bounds." + config_name;
  const double init = num(t, init_key);
  double lo = -kInf, hi = kInf;
  if (const toml::node* b = node_at(t, bounds_key)) {
    lo = number_of(*b->as_array()->get(0));
    hi = number_of(*b->as_array()->get(1));
  }
  a->init.push_back(init * scale);
  a->lower.push_back(lo * scale);
  a->upper.push_back(hi * scale);
}

void joystick_agent(const toml::table& t, const std::string& prefix, AgentOptions* a) {
  a->policy = enum_value<PolicyFamily>(t, prefix + ".policy");
  a->rbf_grid = static_cast<int>(integer(t, prefix + ".rbf_grid"));
  const int params = a->policy == PolicyFamily::kRotation ? 1 : a->rbf_grid * a->rbf_grid;
  for (int h = 0; h < params; ++h) add_param(a, t, prefix, "theta_deg", kDegToRad);
}

void seesaw_agent(const toml::table& t, const std::string& prefix, AgentOptions* a) {
  a->policy = PolicyFamily::kGains;
  a->exploration = enum_value<Exploration>(t, prefix + ".exploration");
  const std::string learns_key = prefix + ".learns";
  std::vector<Gain> learned;
  for (const toml::node& g : *at(t, learns_key).as_array()) {
    Gain gain{};
    if (!parse(g.as_string()->get(), &gain))
      throw ConfigError(learns_key, learns_key + " = " + toml_value_text(at(t, learns_key)) +
                                        " names an unknown gain (internal: not validated)");
    learned.push_back(gain);
  }
  // Gains in table order (kp, kd): AgentOptions::learns is ascending whatever the file's order.
  for (const EnumName<Gain>& gain : kGainNames) {
    const std::string name(gain.name);
    if (std::find(learned.begin(), learned.end(), gain.value) != learned.end()) {
      a->learns.push_back(static_cast<int>(gain.value));
      add_param(a, t, prefix, name, 1.0);
      continue;
    }
    const std::string bounds_key = prefix + ".bounds." + name;
    if (node_at(t, bounds_key)) {  // TOML-specific: the engine has no box for a gain it does not learn
      throw ConfigError(bounds_key, bounds_key + " is set but " + learns_key + " = " +
                                        toml_value_text(at(t, learns_key)) + " does not learn " + name +
                                        ": bounds are allowed only for learned gains");
    }
    (gain.value == Gain::kKp ? a->fixed_kp : a->fixed_kd) = num(t, prefix + ".init." + name);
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
    if (kind == ScenarioKind::kJoystick) joystick_agent(t, prefix, &a);
    else seesaw_agent(t, prefix, &a);
    describe_parameters(&a);
    cell.agents.push_back(std::move(a));
  }

  // The cross-field rules (n_min ≤ n_max, sigma_min ≤ sigma, start and reach inside the screen,
  // init within its box, the parameter limits) are the engine's: the same check run_study applies.
  if (std::optional<OptionViolation> v = find_violation(cell)) throw ConfigError(v->key, v->message);
  return cell;
}

}  // namespace hmco::config
