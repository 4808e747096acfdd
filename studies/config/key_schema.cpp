#include "studies/config/key_schema.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "engine/scenarios/registry.hpp"
#include "engine/study.hpp"
#include "studies/config/toml_fields.hpp"
#include "studies/config/toml_text.hpp"

namespace hmco::config {

namespace {

std::string replaced(std::string text, std::string_view from, const std::string& to) {
  if (const auto at = text.find(from); at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

KeySpec row(const Field& f, const OptionsGroup* group, Scope scope) {
  KeySpec s;
  s.path = f.key;
  s.type = f.type;
  s.scope = scope;
  s.lo = f.range.lo;
  s.hi = f.range.hi;
  s.lo_open = f.range.lo_open;
  s.hi_open = f.range.hi_open;
  s.ordered = f.ordered;
  s.optional = f.optional;
  s.sweepable = f.sweepable;
  for (const EnumChoice& c : f.allowed) s.choices.emplace_back(c.name);
  s.range_doc = replaced(replaced(std::string(f.range_doc), "{lo}", bound_text(s.lo)), "{hi}", bound_text(s.hi));
  s.unit = f.unit;
  s.doc = f.meaning;
  s.field = &f;
  s.group = group;
  return s;
}

// The sections in the order `hmco keys` and the resolved config show them.
constexpr std::string_view kSectionOrder[] = {"study", "scenario", "agents", "learning", "human", "record"};

std::size_t section_index(std::string_view path) {
  const std::string_view section = path.substr(0, path.find('.'));
  for (std::size_t i = 0; i < std::size(kSectionOrder); ++i)
    if (kSectionOrder[i] == section) return i;
  throw std::logic_error("key schema: " + std::string(path) + " is in no section of a study file");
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

// The default cell and agent of each kind, built once (after the registry is complete).
struct Defaults {
  std::vector<CellOptions> cells;
  std::vector<AgentOptions> agents;
};

const Defaults& defaults() {
  static const Defaults d = [] {
    Defaults out;
    for (std::size_t i = 0; i < scenarios().size(); ++i) {
      out.cells.push_back(default_cell(static_cast<ScenarioKind>(i)));
      out.agents.push_back(default_agent(static_cast<ScenarioKind>(i)));
    }
    return out;
  }();
  return d;
}

// The struct that holds the spec's default for `kind`.
const void* default_struct(const KeySpec& s, ScenarioKind kind) {
  if (!s.group) {
    static const Study kStudy;
    return &kStudy;
  }
  const auto i = static_cast<std::size_t>(kind);
  return s.group->in(defaults().cells.at(i), defaults().agents.at(i));
}

std::string value_text(const KeySpec& s, const FieldValue& v) {
  const toml::table t = toml_value(*s.field, v);
  return toml_value_text(*t.get("v"));
}

}  // namespace

// The study's rows, the shared structs' rows and every registration's rows placed after their group.
const std::vector<KeySpec>& key_schema() {
  static const std::vector<KeySpec> schema = [] {
    std::vector<KeySpec> shared;
    for (const Field& f : study_fields().fields()) shared.push_back(row(f, nullptr, Scope::kAll));
    for (const OptionsGroup& g : shared_options())
      for (const Field& f : g.fields) shared.push_back(row(f, &g, Scope::kAll));
    std::stable_sort(shared.begin(), shared.end(), [](const KeySpec& a, const KeySpec& b) {
      return section_index(a.path) < section_index(b.path);
    });
    std::vector<KeySpec> out;
    const std::span<const ScenarioRegistration> all = scenarios();
    for (const KeySpec& s : shared) {
      out.push_back(s);
      for (std::size_t i = 0; i < all.size(); ++i)
        for (const OptionsGroup& g : all[i].options)
          for (const Field& f : g.fields)
            if (insert_after(f.key) == s.path) out.push_back(row(f, &g, scope_of(static_cast<ScenarioKind>(i))));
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

std::optional<FieldValue> default_value(const KeySpec& spec, ScenarioKind kind) {
  if (spec.optional || !spec.field->default_doc.empty()) return std::nullopt;
  return spec.field->get(default_struct(spec, kind));
}

std::string default_text(const KeySpec& spec) {
  const std::span<const ScenarioRegistration> all = scenarios();
  const ScenarioKind first = spec.scope == Scope::kAll ? ScenarioKind{} : static_cast<ScenarioKind>(spec.scope);
  if (!spec.field->default_doc.empty()) {
    return replaced(std::string(spec.field->default_doc), "{default}",
                    value_text(spec, spec.field->get(default_struct(spec, first))));
  }
  const std::optional<FieldValue> value = default_value(spec, first);
  if (!value) return "none";
  const std::string text = value_text(spec, *value);
  if (spec.scope != Scope::kAll || !spec.group) return text;
  std::string per_kind;  // "a 50, b 120": every kind's, when some kind's differs
  bool differs = false;
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::string kind_text = value_text(spec, *default_value(spec, static_cast<ScenarioKind>(i)));
    differs = differs || kind_text != text;
    per_kind += (i ? ", " : "") + std::string(all[i].name) + " " + kind_text;
  }
  return differs ? per_kind : text;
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

std::string bound_text(double v) { return hmco::bound_text(v); }

std::string interval_text(double lo, double hi, bool lo_open, bool hi_open) {
  return hmco::interval_text(Interval{lo, hi, lo_open, hi_open});
}

std::string allowed_text(const KeySpec& spec) {
  if (!spec.range_doc.empty()) return spec.range_doc;
  switch (spec.type) {
    case ValueType::kInt:
    case ValueType::kFloat:
      return interval_text(spec.lo, spec.hi, spec.lo_open, spec.hi_open);
    case ValueType::kBool: return "true, false";
    case ValueType::kEnum:
    case ValueType::kNameList: {
      std::string out;
      for (const std::string& c : spec.choices) out += (out.empty() ? "\"" : ", \"") + c + "\"";
      return spec.type == ValueType::kNameList ? "non-empty list of unique " + out : out;
    }
    case ValueType::kName: return "[A-Za-z_][A-Za-z0-9_]*, 1 to " + std::to_string(kMaxStudyNameLength) + " characters";
    case ValueType::kFileName:
      return "a plain file name: letters, digits, _ - . only, not starting with '.', 1 to " +
             std::to_string(kMaxStudyNameLength) + " characters";
    case ValueType::kText: return "any string";
    case ValueType::kNumberPair:
      return "[a, b] with a, b in [" + bound_text(spec.lo) + ", " + bound_text(spec.hi) + "]" +
             (spec.ordered ? ", a ≤ b" : "");
  }
  return "";
}

const char* type_name(ValueType t) {
  switch (t) {
    case ValueType::kInt: return "integer";
    case ValueType::kFloat: return "float";
    case ValueType::kBool: return "boolean";
    case ValueType::kEnum: return "string";
    case ValueType::kName: return "string";
    case ValueType::kFileName: return "string";
    case ValueType::kText: return "string";
    case ValueType::kNumberPair: return "array of 2 numbers";
    case ValueType::kNameList: return "array of strings";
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
    row.unit = std::string(s.unit);
    row.default_value = default_text(s);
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
  md << "| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n";
  for (const KeyRow& r : key_rows())
    md << "| `" << r.key << "` | " << r.type << " | " << table_cell(r.unit) << " | `" << r.default_value << "` | "
       << table_cell(r.allowed) << " | " << table_cell(r.meaning) << " |\n";
  return md.str();
}

}  // namespace hmco::config
