#include "studies/config/key_schema.hpp"

#include <cmath>
#include <deque>
#include <span>
#include <sstream>
#include <stdexcept>

namespace hmco::config {

using VT = ValueType;
using SC = Scope;

namespace {

// Text the schema's string_views point into. Filled only while key_schema() builds its table, which
// happens once, under the initialisation guard of its static.
std::string_view interned(std::string text) {
  static std::deque<std::string> pool;  // a deque never moves its elements
  return pool.emplace_back(std::move(text));
}

// "a|b|c": the allowed choices of an enum key, from the enum's name table (engine/options.hpp).
template <NamedEnum E>
std::string_view choices() {
  std::string out;
  for (const EnumName<E>& n : enum_names(E{})) {
    if (!out.empty()) out += '|';
    out += n.name;
  }
  return interned(std::move(out));
}

// The same for the values a key allows of a larger enum (seesaw start modes, joystick policies).
template <NamedEnum E>
std::string_view choices(std::span<const E> allowed) {
  std::string out;
  for (E e : allowed) {
    if (!out.empty()) out += '|';
    out += to_string(e);
  }
  return interned(std::move(out));
}

// The engine's range of a key (hmco::option_ranges, engine/options.cpp).
const Interval& engine_range(std::string_view path) {
  const OptionRange* r = find_option_range(path);
  if (!r) throw std::logic_error("key schema: " + std::string(path) + " has no range in hmco::option_ranges");
  return r->range;
}

std::string replaced(std::string text, std::string_view from, const std::string& to) {
  if (const auto at = text.find(from); at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A numeric row whose range is the engine's: written in engine/options.cpp only, so the config and
// hmco::is_valid cannot disagree. A range_doc may name the bounds as {lo} and {hi}.
KeySpec ranged(KeySpec spec) {
  const OptionRange* r = find_option_range(spec.path);
  const bool integer = spec.type == VT::kInt;
  if (!r || r->integer != integer || spec.lo != -kInf || spec.hi != kInf || spec.lo_open || spec.hi_open)
    throw std::logic_error("key schema: " + std::string(spec.path) + " must take its range from hmco::option_ranges");
  spec.lo = r->range.lo;
  spec.hi = r->range.hi;
  spec.lo_open = r->range.lo_open;
  spec.hi_open = r->range.hi_open;
  if (!spec.range_doc.empty())
    spec.range_doc = interned(
        replaced(replaced(std::string(spec.range_doc), "{lo}", bound_text(spec.lo)), "{hi}", bound_text(spec.hi)));
  return spec;
}

}  // namespace

// Defaults follow the user contract (DESIGN.md "Study config", engine/MODEL.md §8); "chosen here" marks values the thesis
// does not give. Numeric ranges of CellOptions fields are the engine's (ranged(...), from
// hmco::option_ranges); study-level ranges are written here. Enum choices come from the enums' name
// tables (engine/options.hpp). Keep rows grouped by section: describe_keys prints them in this order.
// GCC 12 warns about designated initializers that leave defaulted members out; leaving them out is
// the point of the defaults, so the warning is off for this table only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
const std::vector<KeySpec>& key_schema() {
  static const std::vector<KeySpec> schema = {
      // [study] — study-level, never swept.
      {.path = "study.name", .type = VT::kFileName, .def_doc = "file stem", .sweepable = false,
       .doc = "study name, stored in the result file; hmco run writes <name>.h5 unless -o is given (the default "
              "from the file stem has other characters replaced by _)"},
      {.path = "study.description", .type = VT::kText, .def_doc = "none", .sweepable = false,
       .doc = "free text, kept in the resolved config"},
      {.path = "study.replicates", .type = VT::kInt, .lo = 1, .hi = 1e7, .def = "1", .sweepable = false,
       .doc = "runs per cell (thesis: 100)"},
      {.path = "study.seed", .type = VT::kInt, .lo = 0, .hi = 9223372036854775807.0, .def = "1",
       .range_doc = "[0, 2^63-1]", .sweepable = false, .doc = "study seed of the Philox streams (engine/MODEL.md §2a)"},
      {.path = "study.streams", .type = VT::kEnum, .choices = choices<Streams>(), .def = "\"independent\"",
       .sweepable = false,
       .doc = "random stream per run, or per replicate shared by all cells (common random numbers, engine/MODEL.md §2a)"},

      // [scenario]
      {.path = "scenario.kind", .type = VT::kEnum, .choices = choices<ScenarioKind>(), .def_doc = "required",
       .sweepable = false, .doc = "scenario: joystick (engine/MODEL.md §6.1) or seesaw (engine/MODEL.md §6.2)"},
      ranged({.path = "scenario.horizon", .type = VT::kInt, .def = "50", .def_seesaw = "120",
       .doc = "K, steps per episode; chosen here, not in the thesis"}),
      ranged({.path = "scenario.dt", .def = "0.016666666666666666",
       .doc = "time step Δt [s]; thesis §5.1.2 (1/60)"}),
      // joystick
      ranged({.path = "scenario.screen", .scope = SC::kJoystick, .def = "70.0",
       .doc = "side L of the square screen; thesis §5.1.2"}),
      ranged({.path = "scenario.twist_deg", .scope = SC::kJoystick, .def = "0.0",
       .doc = "joystick twist β [deg] (at x = 0 for linear_x)"}),
      {.path = "scenario.twist_field", .type = VT::kEnum, .scope = SC::kJoystick,
       .choices = choices<TwistField>(), .def = "\"uniform\"", .doc = "how β varies over the screen (engine/MODEL.md §6.1)"},
      ranged({.path = "scenario.twist_deg_end", .scope = SC::kJoystick,
       .def_doc = "twist_deg", .doc = "β at x = L (linear_x) or at the corners (vortex) [deg]"}),
      {.path = "scenario.start", .type = VT::kEnum, .scope = SC::kJoystick, .choices = choices<StartMode>(),
       .def = "\"fixed\"", .doc = "episode start: fixed cursor, random cursor and target, or carry over"},
      {.path = "scenario.start_pos", .type = VT::kNumberPair, .scope = SC::kJoystick, .lo = 0,
       .hi = engine_range("scenario.screen").hi,  // per value; the rule [0, screen] is hmco::is_valid's
       .def_doc = "centre [screen/2, screen/2]", .range_doc = "[x, y] each in [0, screen]",
       .doc = "fixed start cursor position"},
      ranged({.path = "scenario.reach_radius", .scope = SC::kJoystick, .def = "1.0",
       .range_doc = "({lo}, screen]", .doc = "target reached within this distance; chosen here"}),
      ranged({.path = "scenario.human_noise_deg", .scope = SC::kJoystick,
       .def = "0.0", .doc = "human direction noise η_max [deg], η ~ U(−η_max, η_max); thesis §6.3"}),
      // seesaw
      ranged({.path = "scenario.inertia", .scope = SC::kSeesaw, .def = "1.0",
       .doc = "J [kg m²]; thesis §5.2.2"}),
      ranged({.path = "scenario.human_kp", .scope = SC::kSeesaw, .def = "10.0",
       .doc = "fixed human stiffness k_ph [N m/rad]; thesis §5.2.2"}),
      ranged({.path = "scenario.human_kd", .scope = SC::kSeesaw, .def = "0.0",
       .doc = "fixed human damping k_dh [N m s/rad]; thesis §5.2.2"}),
      ranged({.path = "scenario.human_noise", .scope = SC::kSeesaw, .def = "0.0",
       .doc = "human torque noise U(−a, a) [N m]; chosen here"}),
      {.path = "scenario.start", .type = VT::kEnum, .scope = SC::kSeesaw,
       .choices = choices(std::span<const StartMode>(kSeesawStartModes)),
       .def = "\"random\"", .doc = "episode start: φ ~ U(−angle0_max, angle0_max) or φ = angle0"},
      ranged({.path = "scenario.angle0_max", .scope = SC::kSeesaw, .def = "0.5",
       .doc = "random start bound [rad]; chosen here"}),
      ranged({.path = "scenario.angle0", .scope = SC::kSeesaw, .def = "0.5",
       .doc = "fixed start angle [rad]"}),
      ranged({.path = "scenario.fall_angle", .scope = SC::kSeesaw, .def = "0.0",
       .doc = "episode ends when |φ| exceeds this [rad]; 0 = never"}),

      // [[agents]] — layout keys (name, policy, rbf_grid, learns) are fixed for all cells.
      {.path = "agents.*.name", .type = VT::kName, .def_doc = "machine (machine2, … for later agents)",
       .sweepable = false, .doc = "agent name; addresses the agent in --set and [sweep]"},
      {.path = "agents.*.policy", .type = VT::kEnum, .scope = SC::kJoystick,
       .choices = choices(std::span<const PolicyFamily>(kJoystickPolicies)),
       .def = "\"rotation\"", .sweepable = false, .doc = "policy family: one angle θ, or an n×n RBF grid of angles"},
      ranged({.path = "agents.*.rbf_grid", .type = VT::kInt, .scope = SC::kJoystick, .def = "1",
       .sweepable = false, .doc = "n of the RBF grid (H = n²); only with policy = \"rbf\""}),
      {.path = "agents.*.learns", .type = VT::kGainList, .scope = SC::kSeesaw, .choices = choices<Gain>(),
       .def = "[\"kd\"]", .sweepable = false, .doc = "gains this agent learns; the others stay at init"},
      {.path = "agents.*.exploration", .type = VT::kEnum, .scope = SC::kSeesaw, .choices = choices<Exploration>(),
       .def = "\"action\"", .doc = "Gaussian noise on the torque (Eq. 5.11) or on the gains"},
      ranged({.path = "agents.*.sigma", .def = "0.1", .def_seesaw = "1.0",
       .doc = "exploration variance Σ (not std); thesis §5.1.2 (0.1), §5.2.2 (1 to 5)"}),
      ranged({.path = "agents.*.sigma_min", .def_doc = "min(1e-3, sigma)",
       .range_doc = "({lo}, sigma]", .doc = "floor of the decayed Σ; chosen here"}),
      ranged({.path = "agents.*.sigma_decay", .def = "1.0",
       .doc = "Σ ← max(Σ_min, Σ·decay) after each update; 1 = constant"}),
      ranged({.path = "agents.*.init.theta_deg", .scope = SC::kJoystick, .def = "0.0",
       .doc = "initial θ [deg], every parameter; chosen here (0°)"}),
      {.path = "agents.*.bounds.theta_deg", .type = VT::kNumberPair, .scope = SC::kJoystick, .ordered = true,
       .def_doc = "none", .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)", .doc = "box on every θ [deg]"},
      ranged({.path = "agents.*.init.kp", .scope = SC::kSeesaw, .def = "0.0",
       .doc = "initial (learned) or fixed k_p [N m/rad]"}),
      ranged({.path = "agents.*.init.kd", .scope = SC::kSeesaw, .def = "1.0",
       .doc = "initial (learned) or fixed k_d [N m s/rad]; chosen here (k_dm = 1)"}),
      {.path = "agents.*.bounds.kp", .type = VT::kNumberPair, .scope = SC::kSeesaw, .ordered = true,
       .def_doc = "none", .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)", .doc = "box on a learned k_p"},
      {.path = "agents.*.bounds.kd", .type = VT::kNumberPair, .scope = SC::kSeesaw, .ordered = true,
       .def_doc = "none", .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)",
       .doc = "box on a learned k_d (thesis: [1, 250])"},

      // [learning] — Algorithm 3 and the update rule (engine/MODEL.md §3–§5).
      ranged({.path = "learning.gamma", .def = "0.85", .def_seesaw = "0.95",
       .doc = "discount γ; thesis §5.1.2 (0.85), §5.2.2 (0.95)"}),
      {.path = "learning.return", .type = VT::kEnum, .choices = choices<ReturnKind>(), .def = "\"discounted\"",
       .doc = "return G: discounted from step 0, or the thesis' line-8 recursion (engine/MODEL.md §2)"},
      ranged({.path = "learning.alpha0", .def = "0.9",
       .doc = "step size α_0; thesis §5.1.2"}),
      {.path = "learning.alpha_schedule", .type = VT::kEnum, .choices = choices<AlphaSchedule>(),
       .def = "\"harmonic\"", .doc = "α_t = α_0/t (thesis), α_0, or α_0/t^κ"},
      ranged({.path = "learning.alpha_power", .def = "0.6",
       .doc = "κ of the power schedule; chosen here"}),
      {.path = "learning.update", .type = VT::kEnum, .choices = choices<UpdateRule>(), .def = "\"lm\"",
       .doc = "update rule: Eq. 3.18, Eq. 4.9 (thesis), damped natural gradient (engine/MODEL.md §4)"},
      ranged({.path = "learning.lm_lambda0", .def = "0.1", .doc = "λ_1 of the LM rule; chosen here"}),
      ranged({.path = "learning.lm_lambda_decay", .def = "0.9",
       .doc = "λ_t = λ_1·decay^(t−1); chosen here"}),
      ranged({.path = "learning.n_min", .type = VT::kInt, .def = "10", .range_doc = "[{lo}, n_max]",
       .doc = "episodes before the gradient may count as converged; chosen here"}),
      ranged({.path = "learning.n_max", .type = VT::kInt, .def = "100", .range_doc = "[n_min, {hi}]",
       .doc = "episodes per co-adaptation loop at most; chosen here"}),
      ranged({.path = "learning.grad_rel_tol", .def = "0.1",
       .doc = "gradient converged when se_h ≤ rel·|g_h| + abs; chosen here"}),
      ranged({.path = "learning.grad_abs_tol", .def = "0.0", .doc = "see grad_rel_tol"}),
      {.path = "learning.update_on_nmax", .type = VT::kBool, .def = "true",
       .doc = "update with the n_max estimate (false = thesis-literal skip, engine/MODEL.md §7)"},
      ranged({.path = "learning.max_updates", .type = VT::kInt, .def = "100",
       .doc = "M, updates per run at most; chosen here"}),
      ranged({.path = "learning.max_episodes", .type = VT::kInt, .def = "1000000",
       .doc = "episode budget per run; chosen here"}),
      ranged({.path = "learning.theta_tol", .def = "0.001",
       .doc = "θ converged when max|Δθ| ≤ tol [engine units] …; chosen here"}),
      ranged({.path = "learning.patience", .type = VT::kInt, .def = "3",
       .doc = "… for this many consecutive updates; chosen here"}),
      ranged({.path = "learning.theta_abs_max", .def = "1000000.0",
       .doc = "|θ_h| above this = diverged; chosen here"}),
      {.path = "learning.sync", .type = VT::kBool, .def = "false",
       .doc = "several agents update together when all loops ended (engine/MODEL.md §6.3)"},

      // [record] — what the result file keeps; per study.
      {.path = "record.episodes", .type = VT::kBool, .def = "false", .sweepable = false,
       .doc = "keep every episode's return (large)"},
  };
  return schema;
}
#pragma GCC diagnostic pop

bool in_scope(const KeySpec& spec, ScenarioKind kind) {
  if (spec.scope == Scope::kAll) return true;
  return (spec.scope == Scope::kJoystick) == (kind == ScenarioKind::kJoystick);
}

const KeySpec* find_key(std::string_view path, ScenarioKind kind) {
  for (const KeySpec& s : key_schema())
    if (s.path == path && in_scope(s, kind)) return &s;
  return nullptr;
}

const KeySpec* find_key_any(std::string_view path) {
  for (const KeySpec& s : key_schema())
    if (s.path == path) return &s;
  return nullptr;
}

static bool below(std::string_view path, std::string_view prefix) {
  return path.size() > prefix.size() && path.substr(0, prefix.size()) == prefix && path[prefix.size()] == '.';
}

bool is_table_prefix(std::string_view prefix, ScenarioKind kind) {
  for (const KeySpec& s : key_schema())
    if (below(s.path, prefix) && in_scope(s, kind)) return true;
  return false;
}

bool is_table_prefix_any(std::string_view prefix) {
  for (const KeySpec& s : key_schema())
    if (below(s.path, prefix)) return true;
  return false;
}

std::string_view default_literal(const KeySpec& spec, ScenarioKind kind) {
  if (kind == ScenarioKind::kSeesaw && !spec.def_seesaw.empty()) return spec.def_seesaw;
  return spec.def;
}

std::vector<std::string> choice_list(const KeySpec& spec) {
  std::vector<std::string> out;
  std::string_view rest = spec.choices;
  while (!rest.empty()) {
    const auto bar = rest.find('|');
    out.emplace_back(rest.substr(0, bar));
    if (bar == std::string_view::npos) break;
    rest.remove_prefix(bar + 1);
  }
  return out;
}

std::string bound_text(double v) { return hmco::bound_text(v); }

std::string interval_text(double lo, double hi, bool lo_open, bool hi_open) {
  return hmco::interval_text(Interval{lo, hi, lo_open, hi_open});
}

std::string allowed_text(const KeySpec& spec) {
  if (!spec.range_doc.empty()) return std::string(spec.range_doc);
  switch (spec.type) {
    case VT::kInt:
    case VT::kFloat:
      return interval_text(spec.lo, spec.hi, spec.lo_open, spec.hi_open);
    case VT::kBool: return "true, false";
    case VT::kEnum:
    case VT::kGainList: {
      std::string out;
      for (const std::string& c : choice_list(spec)) out += (out.empty() ? "\"" : ", \"") + c + "\"";
      return spec.type == VT::kGainList ? "non-empty list of unique " + out : out;
    }
    case VT::kName: return "[A-Za-z_][A-Za-z0-9_]*";
    case VT::kFileName:
      return "a plain file name: letters, digits, _ - . only, not starting with '.', 1 to " +
             std::to_string(kMaxStudyNameLength) + " characters";
    case VT::kText: return "any string";
    case VT::kNumberPair:
      return "[a, b] with a, b in [" + bound_text(spec.lo) + ", " + bound_text(spec.hi) + "]" +
             (spec.ordered ? ", a ≤ b" : "");
  }
  return "";
}

const char* type_name(ValueType t) {
  switch (t) {
    case VT::kInt: return "integer";
    case VT::kFloat: return "float";
    case VT::kBool: return "boolean";
    case VT::kEnum: return "string";
    case VT::kName: return "string";
    case VT::kFileName: return "string";
    case VT::kText: return "string";
    case VT::kNumberPair: return "array of 2 numbers";
    case VT::kGainList: return "array of strings";
  }
  return "?";
}

// Table names are string literals, so the view's data is null-terminated.
const char* kind_name(ScenarioKind kind) { return to_string(kind).data(); }

// A pipe inside a Markdown table cell ends the cell: escape it.
static std::string table_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string describe_keys() {
  std::ostringstream md;
  md << "| key | type | default | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const KeySpec& s : key_schema()) {
    std::string key(s.path);
    if (key.rfind("agents.*.", 0) == 0) key = "agents.<name>." + key.substr(9);
    std::string def;
    if (!s.def_doc.empty()) def = std::string(s.def_doc);
    else if (!s.def_seesaw.empty()) def = "joystick " + std::string(s.def) + ", seesaw " + std::string(s.def_seesaw);
    else def = std::string(s.def);
    const char* scope = s.scope == Scope::kJoystick ? "(joystick) " : s.scope == Scope::kSeesaw ? "(seesaw) " : "";
    md << "| `" << key << "` | " << type_name(s.type) << " | `" << def << "` | " << table_cell(allowed_text(s))
       << " | " << scope << table_cell(std::string(s.doc)) << (s.sweepable ? "" : " — not sweepable") << " |\n";
  }
  return md.str();
}

}  // namespace hmco::config
