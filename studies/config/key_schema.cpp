#include "studies/config/key_schema.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace hmco::config {

using VT = ValueType;
using SC = Scope;

// Ranges and defaults follow the user contract (DESIGN.md, SPEC.md §8); "chosen here" marks values
// the thesis does not give. Keep rows grouped by section: describe_keys prints them in this order.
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
       .range_doc = "[0, 2^63-1]", .sweepable = false, .doc = "study seed of the Philox streams (SPEC §2a)"},
      {.path = "study.streams", .type = VT::kEnum, .choices = "independent|paired", .def = "\"independent\"",
       .sweepable = false,
       .doc = "random stream per run, or per replicate shared by all cells (common random numbers, SPEC §2a)"},

      // [scenario]
      {.path = "scenario.kind", .type = VT::kEnum, .choices = "joystick|seesaw", .def_doc = "required",
       .sweepable = false, .doc = "scenario: joystick (SPEC §6.1) or seesaw (SPEC §6.2)"},
      {.path = "scenario.horizon", .type = VT::kInt, .lo = 1, .hi = 1e6, .def = "50", .def_seesaw = "120",
       .doc = "K, steps per episode; chosen here, not in the thesis"},
      {.path = "scenario.dt", .lo = 0, .hi = 1, .lo_open = true, .def = "0.016666666666666666",
       .doc = "time step Δt [s]; thesis §5.1.2 (1/60)"},
      // joystick
      {.path = "scenario.screen", .scope = SC::kJoystick, .lo = 0, .hi = 1e9, .lo_open = true, .def = "70.0",
       .doc = "side L of the square screen; thesis §5.1.2"},
      {.path = "scenario.twist_deg", .scope = SC::kJoystick, .lo = -3600, .hi = 3600, .def = "0.0",
       .doc = "joystick twist β [deg] (at x = 0 for linear_x)"},
      {.path = "scenario.twist_field", .type = VT::kEnum, .scope = SC::kJoystick,
       .choices = "uniform|linear_x|vortex", .def = "\"uniform\"", .doc = "how β varies over the screen (SPEC §6.1)"},
      {.path = "scenario.twist_deg_end", .scope = SC::kJoystick, .lo = -3600, .hi = 3600,
       .def_doc = "twist_deg", .doc = "β at x = L (linear_x) or at the corners (vortex) [deg]"},
      {.path = "scenario.start", .type = VT::kEnum, .scope = SC::kJoystick, .choices = "fixed|random|continue",
       .def = "\"fixed\"", .doc = "episode start: fixed cursor, random cursor and target, or carry over"},
      {.path = "scenario.start_pos", .type = VT::kNumberPair, .scope = SC::kJoystick, .lo = 0, .hi = 1e9,
       .def_doc = "centre [screen/2, screen/2]", .range_doc = "[x, y] each in [0, screen]",
       .doc = "fixed start cursor position"},
      {.path = "scenario.reach_radius", .scope = SC::kJoystick, .lo = 0, .hi = 1e9, .lo_open = true, .def = "1.0",
       .range_doc = "(0, screen]", .doc = "target reached within this distance; chosen here"},
      {.path = "scenario.human_noise_deg", .scope = SC::kJoystick, .lo = 0, .hi = 180, .hi_open = true,
       .def = "0.0", .doc = "human direction noise η_max [deg], η ~ U(−η_max, η_max); thesis §6.3"},
      // seesaw
      {.path = "scenario.inertia", .scope = SC::kSeesaw, .lo = 0, .hi = 1e6, .lo_open = true, .def = "1.0",
       .doc = "J [kg m²]; thesis §5.2.2"},
      {.path = "scenario.human_kp", .scope = SC::kSeesaw, .lo = 0, .hi = 1e6, .def = "10.0",
       .doc = "fixed human stiffness k_ph [N m/rad]; thesis §5.2.2"},
      {.path = "scenario.human_kd", .scope = SC::kSeesaw, .lo = 0, .hi = 1e6, .def = "0.0",
       .doc = "fixed human damping k_dh [N m s/rad]; thesis §5.2.2"},
      {.path = "scenario.human_noise", .scope = SC::kSeesaw, .lo = 0, .hi = 1e6, .def = "0.0",
       .doc = "human torque noise U(−a, a) [N m]; chosen here"},
      {.path = "scenario.start", .type = VT::kEnum, .scope = SC::kSeesaw, .choices = "random|fixed",
       .def = "\"random\"", .doc = "episode start: φ ~ U(−angle0_max, angle0_max) or φ = angle0"},
      {.path = "scenario.angle0_max", .scope = SC::kSeesaw, .lo = 0, .hi = 3.14159, .def = "0.5",
       .doc = "random start bound [rad]; chosen here"},
      {.path = "scenario.angle0", .scope = SC::kSeesaw, .lo = -3.14159, .hi = 3.14159, .def = "0.5",
       .doc = "fixed start angle [rad]"},
      {.path = "scenario.fall_angle", .scope = SC::kSeesaw, .lo = 0, .hi = 1e6, .def = "0.0",
       .doc = "episode ends when |φ| exceeds this [rad]; 0 = never"},

      // [[agents]] — layout keys (name, policy, rbf_grid, learns) are fixed for all cells.
      {.path = "agents.*.name", .type = VT::kName, .def_doc = "machine (machine2, … for later agents)",
       .sweepable = false, .doc = "agent name; addresses the agent in --set and [sweep]"},
      {.path = "agents.*.policy", .type = VT::kEnum, .scope = SC::kJoystick, .choices = "rotation|rbf",
       .def = "\"rotation\"", .sweepable = false, .doc = "policy family: one angle θ, or an n×n RBF grid of angles"},
      {.path = "agents.*.rbf_grid", .type = VT::kInt, .scope = SC::kJoystick, .lo = 1, .hi = 32, .def = "1",
       .sweepable = false, .doc = "n of the RBF grid (H = n²); only with policy = \"rbf\""},
      {.path = "agents.*.learns", .type = VT::kGainList, .scope = SC::kSeesaw, .choices = "kp|kd",
       .def = "[\"kd\"]", .sweepable = false, .doc = "gains this agent learns; the others stay at init"},
      {.path = "agents.*.exploration", .type = VT::kEnum, .scope = SC::kSeesaw, .choices = "action|gain",
       .def = "\"action\"", .doc = "Gaussian noise on the torque (Eq. 5.11) or on the gains"},
      {.path = "agents.*.sigma", .lo = 0, .hi = 1e6, .lo_open = true, .def = "0.1", .def_seesaw = "1.0",
       .doc = "exploration variance Σ (not std); thesis §5.1.2 (0.1), §5.2.2 (1 to 5)"},
      {.path = "agents.*.sigma_min", .lo = 0, .hi = 1e6, .lo_open = true, .def_doc = "min(1e-3, sigma)",
       .range_doc = "(0, sigma]", .doc = "floor of the decayed Σ; chosen here"},
      {.path = "agents.*.sigma_decay", .lo = 0, .hi = 1, .lo_open = true, .def = "1.0",
       .doc = "Σ ← max(Σ_min, Σ·decay) after each update; 1 = constant"},
      {.path = "agents.*.init.theta_deg", .scope = SC::kJoystick, .lo = -3600, .hi = 3600, .def = "0.0",
       .doc = "initial θ [deg], every parameter; chosen here (0°)"},
      {.path = "agents.*.bounds.theta_deg", .type = VT::kNumberPair, .scope = SC::kJoystick, .ordered = true,
       .def_doc = "none", .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)", .doc = "box on every θ [deg]"},
      {.path = "agents.*.init.kp", .scope = SC::kSeesaw, .lo = -1e6, .hi = 1e6, .def = "0.0",
       .doc = "initial (learned) or fixed k_p [N m/rad]"},
      {.path = "agents.*.init.kd", .scope = SC::kSeesaw, .lo = -1e6, .hi = 1e6, .def = "1.0",
       .doc = "initial (learned) or fixed k_d [N m s/rad]; chosen here (k_dm = 1)"},
      {.path = "agents.*.bounds.kp", .type = VT::kNumberPair, .scope = SC::kSeesaw, .ordered = true,
       .def_doc = "none", .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)", .doc = "box on a learned k_p"},
      {.path = "agents.*.bounds.kd", .type = VT::kNumberPair, .scope = SC::kSeesaw, .ordered = true,
       .def_doc = "none", .range_doc = "[lo, hi], lo ≤ hi (±inf allowed)",
       .doc = "box on a learned k_d (thesis: [1, 250])"},

      // [learning] — Algorithm 3 and the update rule (SPEC §3–§5).
      {.path = "learning.gamma", .lo = 0, .hi = 1, .hi_open = true, .def = "0.85", .def_seesaw = "0.95",
       .doc = "discount γ; thesis §5.1.2 (0.85), §5.2.2 (0.95)"},
      {.path = "learning.return", .type = VT::kEnum, .choices = "discounted|thesis", .def = "\"discounted\"",
       .doc = "return G: discounted from step 0, or the thesis' line-8 recursion (SPEC §2)"},
      {.path = "learning.alpha0", .lo = 0, .hi = 1e12, .lo_open = true, .def = "0.9",
       .doc = "step size α_0; thesis §5.1.2"},
      {.path = "learning.alpha_schedule", .type = VT::kEnum, .choices = "harmonic|constant|power",
       .def = "\"harmonic\"", .doc = "α_t = α_0/t (thesis), α_0, or α_0/t^κ"},
      {.path = "learning.alpha_power", .lo = 0, .hi = 10, .lo_open = true, .def = "0.6",
       .doc = "κ of the power schedule; chosen here"},
      {.path = "learning.update", .type = VT::kEnum, .choices = "sga|lm|natural", .def = "\"lm\"",
       .doc = "update rule: Eq. 3.18, Eq. 4.9 (thesis), damped natural gradient (SPEC §4)"},
      {.path = "learning.lm_lambda0", .lo = 0, .hi = 1e12, .def = "0.1", .doc = "λ_1 of the LM rule; chosen here"},
      {.path = "learning.lm_lambda_decay", .lo = 0, .hi = 1, .lo_open = true, .def = "0.9",
       .doc = "λ_t = λ_1·decay^(t−1); chosen here"},
      {.path = "learning.n_min", .type = VT::kInt, .lo = 2, .hi = 1e7, .def = "10", .range_doc = "[2, n_max]",
       .doc = "episodes before the gradient may count as converged; chosen here"},
      {.path = "learning.n_max", .type = VT::kInt, .lo = 2, .hi = 1e7, .def = "100", .range_doc = "[n_min, 1e7]",
       .doc = "episodes per co-adaptation loop at most; chosen here"},
      {.path = "learning.grad_rel_tol", .lo = 0, .hi = 1e6, .def = "0.1",
       .doc = "gradient converged when se_h ≤ rel·|g_h| + abs; chosen here"},
      {.path = "learning.grad_abs_tol", .lo = 0, .hi = 1e12, .def = "0.0", .doc = "see grad_rel_tol"},
      {.path = "learning.update_on_nmax", .type = VT::kBool, .def = "true",
       .doc = "update with the n_max estimate (false = thesis-literal skip, SPEC §7)"},
      {.path = "learning.max_updates", .type = VT::kInt, .lo = 1, .hi = 100000, .def = "100",
       .doc = "M, updates per run at most; chosen here"},
      {.path = "learning.max_episodes", .type = VT::kInt, .lo = 1, .hi = 1e12, .def = "1000000",
       .doc = "episode budget per run; chosen here"},
      {.path = "learning.theta_tol", .lo = 0, .hi = 1e12, .lo_open = true, .def = "0.001",
       .doc = "θ converged when max|Δθ| ≤ tol [engine units] …; chosen here"},
      {.path = "learning.patience", .type = VT::kInt, .lo = 1, .hi = 1e6, .def = "3",
       .doc = "… for this many consecutive updates; chosen here"},
      {.path = "learning.theta_abs_max", .lo = 0, .hi = 1e300, .lo_open = true, .def = "1000000.0",
       .doc = "|θ_h| above this = diverged; chosen here"},
      {.path = "learning.sync", .type = VT::kBool, .def = "false",
       .doc = "several agents update together when all loops ended (SPEC §6.3)"},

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

// Bounds as people write them: 100000 not 1e+05, 1e12 not 1000000000000.
std::string bound_text(double v) {
  if (std::isinf(v)) return v < 0 ? "-inf" : "inf";
  if (v == std::floor(v) && std::fabs(v) < 1e6) return std::to_string(static_cast<long long>(v));
  const double e = std::log10(std::fabs(v));
  if (e == std::floor(e) && e >= 6) return std::string(v < 0 ? "-" : "") + "1e" + std::to_string(static_cast<int>(e));
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string interval_text(double lo, double hi, bool lo_open, bool hi_open) {
  // An infinite end is never included, whatever the flag says.
  return std::string(lo_open || std::isinf(lo) ? "(" : "[") + bound_text(lo) + ", " + bound_text(hi) +
         (hi_open || std::isinf(hi) ? ")" : "]");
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

const char* kind_name(ScenarioKind kind) { return kind == ScenarioKind::kJoystick ? "joystick" : "seesaw"; }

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
