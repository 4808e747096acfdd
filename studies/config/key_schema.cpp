#include "studies/config/key_schema.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <sstream>
#include <stdexcept>

#include "engine/scenarios/registry.hpp"

namespace hmco::config {

using VT = ValueType;
using SC = Scope;

namespace {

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
    spec.range_doc = intern(
        replaced(replaced(std::string(spec.range_doc), "{lo}", bound_text(spec.lo)), "{hi}", bound_text(spec.hi)));
  return spec;
}

// scenario.kind's meaning: every registered scenario and where its model is written down.
std::string_view kind_doc() {
  std::string out = "scenario: ";
  const std::span<const ScenarioRegistration> all = scenarios();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) out += i + 1 == all.size() ? " or " : ", ";
    out += std::string(all[i].name) + " (" + std::string(all[i].reference) + ")";
  }
  return intern(std::move(out));
}

// Where a scenario's row goes: after the shared rows of its group (`hmco keys` order).
std::string_view insert_after(std::string_view path) {
  if (path.rfind("scenario.", 0) == 0) return "scenario.dt";
  if (path.rfind("agents.*.init.", 0) == 0 || path.rfind("agents.*.bounds.", 0) == 0) return "agents.*.sigma_decay";
  if (path.rfind("agents.*.", 0) == 0) return "agents.*.name";
  if (path.rfind("human.", 0) == 0) return "learning.sync";  // [human] (engine/MODEL.md §6.4) after [learning]
  throw std::logic_error("key schema: a scenario's key " + std::string(path) +
                         " must be in [scenario], [[agents]] or [human]");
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
static const std::vector<KeySpec>& shared_keys() {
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
      {.path = "study.streams", .type = VT::kEnum, .choices = choices_of<Streams>(), .def = "\"independent\"",
       .sweepable = false,
       .doc = "random stream per run, or per replicate shared by all cells (common random numbers, engine/MODEL.md §2a)"},

      // [scenario]
      {.path = "scenario.kind", .type = VT::kEnum, .choices = choices_of<ScenarioKind>(), .def_doc = "required",
       .sweepable = false, .doc = kind_doc()},
      ranged({.path = "scenario.horizon", .type = VT::kInt, .def = "50",
       .doc = "K, steps per episode; chosen here, not in the thesis"}),
      ranged({.path = "scenario.dt", .def = "0.016666666666666666",
       .doc = "time step Δt [s]; thesis §5.1.2 (1/60)"}),

      // [[agents]] — layout keys (name and the scenarios' policy keys) are fixed for all cells.
      {.path = "agents.*.name", .type = VT::kName, .def_doc = "machine (machine2, … for later agents)",
       .sweepable = false, .doc = "agent name; addresses the agent in --set and [sweep]"},
      ranged({.path = "agents.*.sigma", .def = "0.1",
       .doc = "exploration variance Σ (not std); thesis §5.1.2 (0.1), §5.2.2 (1 to 5)"}),
      ranged({.path = "agents.*.sigma_min", .def_doc = "min(1e-3, sigma)",
       .range_doc = "({lo}, sigma]", .doc = "floor of the decayed Σ; chosen here"}),
      ranged({.path = "agents.*.sigma_decay", .def = "1.0",
       .doc = "Σ ← max(Σ_min, Σ·decay) after each update; 1 = constant"}),

      // [learning] — Algorithm 3 and the update rule (engine/MODEL.md §3–§5).
      ranged({.path = "learning.gamma", .def = "0.85",
       .doc = "discount γ; thesis §5.1.2 (0.85), §5.2.2 (0.95)"}),
      {.path = "learning.return", .type = VT::kEnum, .choices = choices_of<ReturnKind>(), .def = "\"discounted\"",
       .doc = "return G: discounted from step 0, or the thesis' line-8 recursion (engine/MODEL.md §2)"},
      ranged({.path = "learning.alpha0", .def = "0.9",
       .doc = "step size α_0; thesis §5.1.2"}),
      {.path = "learning.alpha_schedule", .type = VT::kEnum, .choices = choices_of<AlphaSchedule>(),
       .def = "\"harmonic\"", .doc = "α_t = α_0/t (thesis), α_0, or α_0/t^κ"},
      ranged({.path = "learning.alpha_power", .def = "0.6",
       .doc = "κ of the power schedule; chosen here"}),
      {.path = "learning.update", .type = VT::kEnum, .choices = choices_of<UpdateRule>(), .def = "\"lm\"",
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

// The shared rows with every registration's rows placed after their group, and the registrations'
// defaults of shared keys on those rows.
const std::vector<KeySpec>& key_schema() {
  static const std::vector<KeySpec> schema = [] {
    std::vector<KeySpec> out;
    for (const KeySpec& shared : shared_keys()) {
      out.push_back(shared);
      for (const ScenarioRegistration& r : scenarios())
        for (const KeySpec& own : r.keys)
          if (insert_after(own.path) == shared.path) out.push_back(find_option_range(own.path) ? ranged(own) : own);
    }
    const std::span<const ScenarioRegistration> all = scenarios();
    for (std::size_t i = 0; i < all.size(); ++i) {
      const ScenarioRegistration& r = all[i];
      const auto kind = static_cast<ScenarioKind>(i);  // the registry's order is the kinds' order
      for (const KeyDefault& d : r.defaults) {
        const auto row = std::find_if(out.begin(), out.end(),
                                      [&](const KeySpec& k) { return k.path == d.path && k.scope == Scope::kAll; });
        if (row == out.end())
          throw std::logic_error("key schema: " + std::string(r.name) + " sets the default of " +
                                 std::string(d.path) + ", which is no shared key");
        row->kind_defaults.push_back({kind, d.literal});
        if (kind == ScenarioKind::kSeesaw) row->def_seesaw = d.literal;  // its earlier name, see KeySpec
      }
    }
    return out;
  }();
  return schema;
}

bool in_scope(const KeySpec& spec, ScenarioKind kind) {
  return spec.scope == Scope::kAll || spec.scope == scope_of(kind);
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
  for (const KindDefault& d : spec.kind_defaults)
    if (d.kind == kind) return d.literal;
  return spec.def;
}

std::string owner_kinds_text(std::string_view path) {
  std::vector<std::string_view> owners;
  for (const KeySpec& s : key_schema()) {
    if (s.scope == Scope::kAll || (s.path != path && !below(s.path, path))) continue;
    const std::string_view name = kind_name(static_cast<ScenarioKind>(s.scope));
    if (std::find(owners.begin(), owners.end(), name) == owners.end()) owners.push_back(name);
  }
  std::string out;
  for (std::string_view name : owners) {
    if (!out.empty()) out += " or ";
    out += name;
  }
  return out;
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

std::vector<KeyRow> key_rows() {
  std::vector<KeyRow> rows;
  for (const KeySpec& s : key_schema()) {
    KeyRow row;
    row.key = std::string(s.path);
    if (row.key.rfind("agents.*.", 0) == 0) row.key = "agents.<name>." + row.key.substr(9);
    row.type = type_name(s.type);
    if (!s.def_doc.empty()) {
      row.default_value = std::string(s.def_doc);
    } else if (!s.kind_defaults.empty()) {  // "joystick 50, seesaw 120": each kind's default
      const std::span<const ScenarioRegistration> all = scenarios();
      for (std::size_t i = 0; i < all.size(); ++i) {
        if (!row.default_value.empty()) row.default_value += ", ";
        row.default_value += all[i].name;
        row.default_value += ' ';
        row.default_value += default_literal(s, static_cast<ScenarioKind>(i));
      }
    } else {
      row.default_value = std::string(s.def);
    }
    row.allowed = allowed_text(s);
    const std::string scope =
        s.scope == Scope::kAll ? "" : "(" + std::string(kind_name(static_cast<ScenarioKind>(s.scope))) + ") ";
    row.meaning = scope + std::string(s.doc) + (s.sweepable ? "" : " — not sweepable");
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string describe_keys() {
  std::ostringstream md;
  md << "| key | type | default | allowed | meaning |\n|---|---|---|---|---|\n";
  for (const KeyRow& r : key_rows())
    md << "| `" << r.key << "` | " << r.type << " | `" << r.default_value << "` | " << table_cell(r.allowed) << " | "
       << table_cell(r.meaning) << " |\n";
  return md.str();
}

}  // namespace hmco::config
