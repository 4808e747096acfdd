#include "analysis/summary/summarize.hpp"

#include "studies/config/toml_limits.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace hmco::summary {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

using hmco::results::CellCoordinate;
using hmco::results::FormatError;
using hmco::results::ResultFile;

// ---- config lookup: a cell's value of a config key (sweep axis first, then the stored config) ----

// The node at a dotted key path; "agents.<name>.rest" addresses the [[agents]] entry of that name.
const toml::node* config_node(const toml::table& root, const std::string& key) {
  if (key.rfind("agents.", 0) == 0) {
    const std::size_t dot = key.find('.', 7);
    if (dot == std::string::npos) return nullptr;
    const std::string name = key.substr(7, dot - 7), rest = key.substr(dot + 1);
    const toml::array* agents = root["agents"].as_array();
    if (!agents) return nullptr;
    for (const toml::node& a : *agents) {
      const toml::table* t = a.as_table();
      if (t && (*t)["name"].value<std::string>() == name) return t->at_path(rest).node();
    }
    return nullptr;
  }
  return root.at_path(key).node();
}

class CellConfig {
 public:
  CellConfig(const ResultFile& file, const toml::table& root) : file_(file), root_(root) {}

  std::optional<double> number(std::int32_t cell, const std::string& key) const {
    if (const CellCoordinate* axis = axis_of(key)) {
      if (axis->numeric) return axis->numbers[static_cast<std::size_t>(cell)];
      return std::nullopt;
    }
    const toml::node* n = config_node(root_, key);
    if (!n) return std::nullopt;
    return n->value<double>();
  }
  double number_or(std::int32_t cell, const std::string& key, double fallback) const {
    return number(cell, key).value_or(fallback);
  }
  std::optional<std::string> text(std::int32_t cell, const std::string& key) const {
    if (const CellCoordinate* axis = axis_of(key)) {
      if (!axis->numeric) return axis->labels[static_cast<std::size_t>(cell)];
      return std::nullopt;
    }
    const toml::node* n = config_node(root_, key);
    if (!n) return std::nullopt;
    return n->value<std::string>();
  }

 private:
  const CellCoordinate* axis_of(const std::string& key) const {
    for (const CellCoordinate& a : file_.axes)
      if (a.config_key == key) return &a;
    return nullptr;
  }
  const ResultFile& file_;
  const toml::table& root_;
};

// ---- per-run quantities ----

struct ParamInfo {
  std::string agent, gain;          // "machine", "kd" (split at the first '.')
  bool angle = false;
};

// Settle update u* of one run (header comment); rows 0..n_updates.
std::int64_t settle_update(const ResultFile& f, std::int64_t run, const std::vector<double>& tol) {
  const std::int64_t last = f.n_updates[static_cast<std::size_t>(run)];
  for (std::int64_t u = last; u >= 0; --u) {
    for (std::int64_t h = 0; h < f.params; ++h) {
      const double final_h = f.theta_final[static_cast<std::size_t>(run * f.params + h)];
      const double dev = std::fabs(f.theta_at(run, u, h) - final_h);
      if (!(dev <= tol[static_cast<std::size_t>(h)])) return u + 1;  // NaN counts as "outside"
    }
  }
  return 0;
}

std::int64_t settle_episodes(const ResultFile& f, std::int64_t run, std::int64_t settle) {
  std::int64_t sum = 0;
  for (std::int64_t u = 1; u <= settle; ++u) sum += std::max(0, f.n_loop_episodes[f.trace_index(run, u)]);
  return sum;
}

// Winding number and wrapped error of d = θ − β [deg]: k = ⌈(d − 180)/360⌉ (round(d/360), half
// turns toward −∞), wrap = d − 360 k ∈ (−180, 180]. d − 180 is exact near the boundary (Sterbenz), so
// d = 180 gives k = 0 and the next double above it k = 1; hmco.stats.wind_deg is the same expression.
constexpr double kMaxWindableDeg = 1e15;  // |d| the winding number is computed for (fits int64 exactly)
std::pair<std::int64_t, double> wind(double d_deg) {
  const double k = std::ceil((d_deg - 180.0) / 360.0);
  return {static_cast<std::int64_t>(k), d_deg - 360.0 * k};
}

}  // namespace

void validate(const SummaryOptions& o) {
  auto need = [](bool ok, const char* field, double value, const char* bound) {
    if (!ok) throw std::invalid_argument(std::string("SummaryOptions.") + field + " = " + std::to_string(value) +
                                         ": must be " + bound);
  };
  need(o.confidence > 0 && o.confidence < 1, "confidence", o.confidence, "in (0, 1)");
  need(o.angle_tolerance_deg > 0, "angle_tolerance_deg", o.angle_tolerance_deg, "> 0");
  need(o.gain_tolerance_rel > 0, "gain_tolerance_rel", o.gain_tolerance_rel, "> 0");
  need(o.settle_angle_tol_deg > 0, "settle_angle_tol_deg", o.settle_angle_tol_deg, "> 0");
  need(o.settle_gain_rel >= 0, "settle_gain_rel", o.settle_gain_rel, ">= 0");
  need(o.settle_gain_abs >= 0, "settle_gain_abs", o.settle_gain_abs, ">= 0");
}

const char* optimum_name(Optimum o) {
  switch (o) {
    case Optimum::kNone: return "none";
    case Optimum::kTwist: return "twist";
    case Optimum::kCriticalDamping: return "critical_damping";
    case Optimum::kCriticalManifold: return "critical_manifold";
  }
  return "?";
}

std::vector<CellSummary> summarize(const ResultFile& f, const SummaryOptions& o) {
  validate(o);
  if (f.theta.size() != static_cast<std::size_t>(f.runs * f.updates * f.params) ||
      f.n_loop_episodes.size() != static_cast<std::size_t>(f.runs * f.updates))
    throw std::invalid_argument("summarize: " + f.path + " was read without traces");

  // toml++ recurses per key part: bound the stored text before it gets there.
  const config::TomlScan limits = config::scan_toml(f.config_toml);
  if (!limits.error.empty())
    throw FormatError(config::toml_limit_message(limits, f.path + ": root attribute 'config_toml'"));
  toml::table root;
  try {
    root = toml::parse(std::string_view(f.config_toml), std::string_view(f.path + ":config_toml"));
  } catch (const toml::parse_error& e) {
    throw FormatError(f.path + ": root attribute 'config_toml' is not valid TOML: " + std::string(e.description()));
  }
  const CellConfig config(f, root);
  const std::string kind = root.at_path("scenario.kind").value_or(std::string());
  const bool joystick = kind == "joystick", seesaw = kind == "seesaw";

  std::vector<ParamInfo> info(static_cast<std::size_t>(f.params));
  for (std::int64_t h = 0; h < f.params; ++h) {
    const std::string& name = f.param_names[static_cast<std::size_t>(h)];
    const std::size_t dot = name.find('.');
    ParamInfo& p = info[static_cast<std::size_t>(h)];
    p.agent = name.substr(0, dot);
    p.gain = dot == std::string::npos ? name : name.substr(dot + 1);
    p.angle = joystick && f.param_units[static_cast<std::size_t>(h)] == "rad";
  }
  bool learns_kp = false, learns_kd = false;
  for (const ParamInfo& p : info) {
    learns_kp = learns_kp || (seesaw && p.gain == "kp");
    learns_kd = learns_kd || (seesaw && p.gain == "kd");
  }
  bool any_angle = false;
  for (const ParamInfo& p : info) any_angle = any_angle || p.angle;

  // Runs of each cell (cell-major: run = cell·replicates + replicate; pending runs have no `cell`).
  std::vector<std::vector<std::int64_t>> runs_of(static_cast<std::size_t>(f.cells));
  for (std::int64_t r = 0; r < f.runs; ++r) {
    std::int64_t c = f.cell[static_cast<std::size_t>(r)];
    if (f.status[static_cast<std::size_t>(r)] == Status::kPending || c < 0 || c >= f.cells)
      c = f.replicates > 0 ? r / f.replicates : -1;
    if (c >= 0 && c < f.cells) runs_of[static_cast<std::size_t>(c)].push_back(r);
  }

  std::vector<CellSummary> out;
  for (std::int32_t c = 0; c < f.cells; ++c) {
    CellSummary s;
    s.cell = c;
    for (const CellCoordinate& a : f.axes) {
      s.axis_names.push_back(a.variable);
      s.axis_numeric.push_back(a.numeric);
      if (a.numeric) {
        const double v = a.numbers[static_cast<std::size_t>(c)];
        char buf[32];
        std::snprintf(buf, sizeof buf, "%g", v);
        s.axis_values.emplace_back(buf);
        s.axis_numbers.push_back(v);
      } else {
        s.axis_values.push_back(a.labels[static_cast<std::size_t>(c)]);
        s.axis_numbers.push_back(kNaN);
      }
    }
    s.settle_angle_tol_deg = o.settle_angle_tol_deg;
    s.settle_gain_rel = o.settle_gain_rel;
    s.settle_gain_abs = o.settle_gain_abs;

    // Status counts; the kept runs (finished, not diverged) that enter the statistics.
    std::vector<std::int64_t> used;
    for (std::int64_t r : runs_of[static_cast<std::size_t>(c)]) {
      ++s.runs;
      switch (f.status[static_cast<std::size_t>(r)]) {
        case Status::kConverged: ++s.converged; used.push_back(r); break;
        case Status::kMaxUpdates: ++s.max_updates; used.push_back(r); break;
        case Status::kBudget: ++s.budget; used.push_back(r); break;
        case Status::kDiverged: ++s.diverged; break;
        case Status::kPending: ++s.pending; break;
      }
    }
    auto final_at = [&](std::int64_t r, std::int64_t h) {
      return f.theta_final[static_cast<std::size_t>(r * f.params + h)];
    };

    // θ_final per parameter, display units.
    for (std::int64_t h = 0; h < f.params; ++h) {
      ParamSummary p;
      p.name = f.param_names[static_cast<std::size_t>(h)];
      p.angle = info[static_cast<std::size_t>(h)].angle;
      p.units = p.angle ? "deg" : f.param_units[static_cast<std::size_t>(h)];
      std::vector<double> v;
      for (std::int64_t r : used) {
        const double x = final_at(r, h) * (p.angle ? kDegPerRad : 1.0);
        if (std::isfinite(x)) v.push_back(x);
      }
      p.theta_final = locate(std::move(v), o.confidence);
      s.params.push_back(std::move(p));
    }

    // Error against the analytic optimum.
    std::vector<double> errors;
    std::int64_t hits = 0, judged = 0;
    s.optimum_value = kNaN;
    s.tolerance = kNaN;
    if (any_angle && config.text(c, "scenario.twist_field").value_or("uniform") == "uniform") {
      if (const std::optional<double> beta = config.number(c, "scenario.twist_deg")) {
        s.optimum = Optimum::kTwist;
        s.optimum_value = *beta;
        s.tolerance = o.angle_tolerance_deg;
        for (std::int64_t r : used) {
          double worst = -1, worst_wrap = kNaN;
          std::int64_t worst_k = 0;
          bool finite = true;
          for (std::int64_t h = 0; h < f.params; ++h) {
            if (!info[static_cast<std::size_t>(h)].angle) continue;
            const double d = final_at(r, h) * kDegPerRad - *beta;
            // β comes from the file (a sweep axis or config_toml): beyond ±1e15° a winding number is
            // meaningless (and would not fit an integer), so such a run is not judged.
            if (!std::isfinite(d) || std::fabs(d) > kMaxWindableDeg) {
              finite = false;
              continue;
            }
            const auto [k, w] = wind(d);
            if (std::fabs(w) > worst) worst = std::fabs(w), worst_wrap = w, worst_k = k;
          }
          if (!finite) continue;  // θ_final is finite (the reader checks it); β may not be
          errors.push_back(worst_wrap);
          ++judged;
          if (worst <= o.angle_tolerance_deg) ++hits;
          if (worst_k == 0) ++s.winding_zero;
          else if (worst_k == 1) ++s.winding_plus_one;
          else if (worst_k == -1) ++s.winding_minus_one;
          else ++s.winding_other;
        }
      }
    } else if (seesaw && learns_kd) {
      s.optimum = learns_kp ? Optimum::kCriticalManifold : Optimum::kCriticalDamping;
      s.tolerance = o.gain_tolerance_rel;
      const double inertia = config.number_or(c, "scenario.inertia", 1.0);
      const double human_kp = config.number_or(c, "scenario.human_kp", 0.0);
      const double human_kd = config.number_or(c, "scenario.human_kd", 0.0);
      std::vector<std::string> agents;
      for (const std::string& a : f.agent_names) agents.push_back(a);
      for (std::int64_t r : used) {
        double kp = human_kp, kd_other = human_kd, kd_learned = 0;
        for (const std::string& agent : agents) {
          for (const char* gain : {"kp", "kd"}) {
            std::optional<double> learned;
            for (std::int64_t h = 0; h < f.params; ++h)
              if (info[static_cast<std::size_t>(h)].agent == agent && info[static_cast<std::size_t>(h)].gain == gain)
                learned = final_at(r, h);
            const double fixed = config.number_or(c, "agents." + agent + ".init." + gain, 0.0);
            if (std::string(gain) == "kp") kp += learned.value_or(fixed);
            else if (learned) kd_learned += *learned;
            else kd_other += fixed;
          }
        }
        const double target = 2.0 * std::sqrt(std::max(0.0, kp) * inertia) - kd_other;
        const double e = kd_learned - target;
        if (!std::isfinite(e)) continue;  // not possible for a finished run (finite θ_final)
        errors.push_back(e);
        ++judged;
        if (std::fabs(e) <= o.gain_tolerance_rel * std::fabs(target)) ++hits;
      }
      if (s.optimum == Optimum::kCriticalDamping) {
        // K_p is fixed: k_d* from the config, in the per-run sums' order (so it equals their target).
        double kp = human_kp, kd_other = human_kd;
        for (const std::string& agent : agents) {
          kp += config.number_or(c, "agents." + agent + ".init.kp", 0.0);
          bool learns = false;
          for (const ParamInfo& p : info) learns = learns || (p.agent == agent && p.gain == "kd");
          if (!learns) kd_other += config.number_or(c, "agents." + agent + ".init.kd", 0.0);
        }
        s.optimum_value = 2.0 * std::sqrt(std::max(0.0, kp) * inertia) - kd_other;
      }
    }
    s.error = locate(std::move(errors), o.confidence);
    s.within = wilson(hits, judged, o.confidence);

    // Settle updates / episodes.
    std::vector<double> settle_u, settle_e;
    for (std::int64_t r : used) {
      std::vector<double> tol(static_cast<std::size_t>(f.params));
      for (std::int64_t h = 0; h < f.params; ++h)
        tol[static_cast<std::size_t>(h)] = info[static_cast<std::size_t>(h)].angle
                                               ? o.settle_angle_tol_deg / kDegPerRad
                                               : o.settle_gain_rel * std::fabs(final_at(r, h)) + o.settle_gain_abs;
      const std::int64_t u = settle_update(f, r, tol);
      settle_u.push_back(static_cast<double>(u));
      settle_e.push_back(static_cast<double>(settle_episodes(f, r, u)));
    }
    s.settle_updates = locate(std::move(settle_u), o.confidence);
    s.settle_episodes = locate(std::move(settle_e), o.confidence);
    out.push_back(std::move(s));
  }
  return out;
}

// ---- formatting ----

namespace {

std::string number_text(double v, int significant = 4) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}
// Degrees and other display values: fixed decimals read better in a column than %g.
std::string fixed_text(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  if (buf[0] == '-' && std::strtod(buf, nullptr) == 0) return buf + 1;  // no "-0.00"
  return buf;
}
std::string value_text(double v, bool angle) { return angle ? fixed_text(v, 2) : number_text(v); }
std::string interval_text(double lo, double hi, bool angle) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return "n/a";
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + a + ", " + b + "]".
  std::string out = "[";
  out += value_text(lo, angle);
  out += ", ";
  out += value_text(hi, angle);
  out += ']';
  return out;
}
std::string share_text(const Share& s) {
  if (s.n == 0) return "n/a";
  return fixed_text(100 * s.p, 1) + "% [" + fixed_text(100 * s.low, 1) + ", " + fixed_text(100 * s.high, 1) + "]";
}
std::string median_iqr_text(const Location& l) {
  if (l.n == 0) return "n/a";
  return number_text(l.median) + " (" + number_text(l.iqr) + ")";
}

// Aligned columns: text columns left, the rest right.
std::string align(const std::vector<std::vector<std::string>>& rows, const std::vector<bool>& left) {
  std::vector<std::size_t> width(rows.front().size(), 0);
  // Width in code points so "°" and "θ" count once.
  auto length = [](const std::string& s) {
    std::size_t n = 0;
    for (unsigned char ch : s) n += (ch & 0xC0) != 0x80;
    return n;
  };
  for (const auto& row : rows)
    for (std::size_t i = 0; i < row.size(); ++i) width[i] = std::max(width[i], length(row[i]));
  std::ostringstream os;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::string line;
    for (std::size_t i = 0; i < rows[r].size(); ++i) {
      const std::string pad(width[i] - length(rows[r][i]), ' ');
      if (i) line += "  ";
      line += left[i] ? rows[r][i] + pad : pad + rows[r][i];
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    os << line << '\n';
    if (r == 0) {
      std::size_t total = 0;
      for (std::size_t i = 0; i < width.size(); ++i) total += width[i] + (i ? 2 : 0);
      os << std::string(total, '-') << '\n';
    }
  }
  return os.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}
// The shortest text that reads back as the same double (std::to_chars).
std::string csv_number(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::string format_table(const std::vector<CellSummary>& cells, const SummaryOptions& o, const std::string& title) {
  std::ostringstream os;
  if (!title.empty()) os << title << '\n';
  if (cells.empty()) {
    os << "(no cells)\n";
    return os.str();
  }
  const CellSummary& first = cells.front();
  const int pct = static_cast<int>(std::lround(100 * o.confidence));
  os << "θ_final, err, k, within and settle over finished, non-diverged runs: mean, median, IQR = Q3 − Q1 "
        "(linear quantiles), "
     << pct << "% CI = Student-t interval for the mean.\n";
  if (first.optimum == Optimum::kTwist)
    os << "err = median of wrap(θ_final − β) ∈ (−180°, 180°]; k = winding number round((θ − β)/360°), half turns "
          "down; within = |wrap| ≤ "
       << number_text(o.angle_tolerance_deg) << "° (Wilson " << pct << "% CI).\n";
  else if (first.optimum == Optimum::kCriticalDamping)
    os << "kd* = 2√((k_ph + Σ k_p) J) − k_dh (critical damping); err = median of k_d − kd*; within = |err| ≤ "
       << number_text(100 * o.gain_tolerance_rel) << "% of kd* (Wilson " << pct << "% CI).\n";
  else if (first.optimum == Optimum::kCriticalManifold)
    os << "err = median distance along k_d to the critical manifold K_d = 2√(K_p J); within = |err| ≤ "
       << number_text(100 * o.gain_tolerance_rel) << "% of that k_d* (Wilson " << pct << "% CI).\n";
  os << "settle = first update after which θ stays within " << number_text(o.settle_angle_tol_deg)
     << "° (angles) / " << number_text(100 * o.settle_gain_rel) << "%·|θ_final| + " << number_text(o.settle_gain_abs)
     << " (gains) of θ_final (engine/MODEL.md §5a); episodes = Σ loop episodes up to it; median (IQR).\n";

  std::vector<std::vector<std::string>> rows;
  std::vector<bool> left;
  std::vector<std::string> head = {"cell"};
  left.push_back(false);
  for (const std::string& a : first.axis_names) head.push_back(a), left.push_back(true);
  for (const char* h : {"runs", "conv", "maxu", "budget", "div", "pend"}) head.push_back(h), left.push_back(false);
  for (const ParamSummary& p : first.params) {
    const std::string u = p.units.empty() ? "" : " [" + p.units + "]";
    for (const std::string& h : {p.name + " mean" + u, std::string("median"), std::string("IQR"),
                                 std::to_string(pct) + "% CI"})
      head.push_back(h), left.push_back(false);
  }
  const Optimum opt = first.optimum;
  if (opt == Optimum::kTwist) {
    for (const std::string& h : {std::string("β [deg]"), std::string("err [deg]"), std::string("k=0"),
                                 std::string("k=+1"), std::string("k=-1"), std::string("k other"),
                                 "within " + number_text(o.angle_tolerance_deg) + "°"})
      head.push_back(h), left.push_back(false);
  } else if (opt == Optimum::kCriticalDamping || opt == Optimum::kCriticalManifold) {
    if (opt == Optimum::kCriticalDamping) head.push_back("kd*"), left.push_back(false);
    head.push_back("err"), left.push_back(false);
    head.push_back("within " + number_text(100 * o.gain_tolerance_rel) + "%"), left.push_back(false);
  }
  head.push_back("settle upd"), left.push_back(false);
  head.push_back("settle ep"), left.push_back(false);
  rows.push_back(head);

  for (const CellSummary& s : cells) {
    std::vector<std::string> row = {std::to_string(s.cell)};
    for (const std::string& v : s.axis_values) row.push_back(v);
    for (std::int64_t n : {s.runs, s.converged, s.max_updates, s.budget, s.diverged, s.pending})
      row.push_back(std::to_string(n));
    for (const ParamSummary& p : s.params) {
      const Location& l = p.theta_final;
      row.push_back(value_text(l.mean, p.angle));
      row.push_back(value_text(l.median, p.angle));
      row.push_back(value_text(l.iqr, p.angle));
      row.push_back(interval_text(l.ci_low, l.ci_high, p.angle));
    }
    const bool judged = s.within.n > 0;
    if (opt == Optimum::kTwist) {
      row.push_back(value_text(s.optimum_value, true));
      row.push_back(value_text(s.error.median, true));
      for (std::int64_t n : {s.winding_zero, s.winding_plus_one, s.winding_minus_one, s.winding_other})
        row.push_back(judged ? std::to_string(n) : "n/a");
      row.push_back(share_text(s.within));
    } else if (opt == Optimum::kCriticalDamping || opt == Optimum::kCriticalManifold) {
      if (opt == Optimum::kCriticalDamping) row.push_back(number_text(s.optimum_value));
      row.push_back(number_text(s.error.median));
      row.push_back(share_text(s.within));
    }
    row.push_back(median_iqr_text(s.settle_updates));
    row.push_back(median_iqr_text(s.settle_episodes));
    rows.push_back(std::move(row));
  }
  os << align(rows, left);
  return os.str();
}

std::string format_csv(const std::vector<CellSummary>& cells) {
  std::ostringstream os;
  if (cells.empty()) return "cell\n";
  const CellSummary& first = cells.front();
  std::vector<std::string> head = {"cell"};
  for (const std::string& a : first.axis_names) head.push_back(a);
  for (const char* h : {"runs", "converged", "max_updates", "budget", "diverged", "pending"}) head.emplace_back(h);
  for (const ParamSummary& p : first.params)
    for (const char* h : {"units", "n", "mean", "median", "q1", "q3", "iqr", "ci_low", "ci_high"})
      head.push_back(p.name + "_" + h);
  for (const char* h : {"optimum", "optimum_value", "error_mean", "error_median", "error_q1", "error_q3",
                        "winding_0", "winding_plus_1", "winding_minus_1", "winding_other", "tolerance",
                        "within_hits", "within_n", "within_share", "within_low", "within_high",
                        "settle_updates_median", "settle_updates_q1", "settle_updates_q3",
                        "settle_episodes_median", "settle_episodes_q1", "settle_episodes_q3",
                        "settle_angle_tol_deg", "settle_gain_rel", "settle_gain_abs"})
    head.emplace_back(h);
  for (std::size_t i = 0; i < head.size(); ++i) os << (i ? "," : "") << csv_field(head[i]);
  os << '\n';
  for (const CellSummary& s : cells) {
    std::vector<std::string> row = {std::to_string(s.cell)};
    for (std::size_t i = 0; i < s.axis_values.size(); ++i)
      row.push_back(i < s.axis_numeric.size() && s.axis_numeric[i] ? csv_number(s.axis_numbers[i]) : s.axis_values[i]);
    for (std::int64_t n : {s.runs, s.converged, s.max_updates, s.budget, s.diverged, s.pending})
      row.push_back(std::to_string(n));
    for (const ParamSummary& p : s.params) {
      const Location& l = p.theta_final;
      row.push_back(p.units);
      row.push_back(std::to_string(l.n));
      for (double v : {l.mean, l.median, l.q1, l.q3, l.iqr, l.ci_low, l.ci_high}) row.push_back(csv_number(v));
    }
    const bool twist = s.optimum == Optimum::kTwist && s.within.n > 0;
    row.emplace_back(optimum_name(s.optimum));
    for (double v : {s.optimum_value, s.error.mean, s.error.median, s.error.q1, s.error.q3})
      row.push_back(csv_number(v));
    for (std::int64_t n : {s.winding_zero, s.winding_plus_one, s.winding_minus_one, s.winding_other})
      row.push_back(twist ? std::to_string(n) : "n/a");
    row.push_back(csv_number(s.tolerance));
    row.push_back(std::to_string(s.within.hits));
    row.push_back(std::to_string(s.within.n));
    for (double v : {s.within.p, s.within.low, s.within.high}) row.push_back(csv_number(v));
    for (const Location* l : {&s.settle_updates, &s.settle_episodes})
      for (double v : {l->median, l->q1, l->q3}) row.push_back(csv_number(v));
    for (double v : {s.settle_angle_tol_deg, s.settle_gain_rel, s.settle_gain_abs}) row.push_back(csv_number(v));
    for (std::size_t i = 0; i < row.size(); ++i) os << (i ? "," : "") << csv_field(row[i]);
    os << '\n';
  }
  return os.str();
}

}  // namespace hmco::summary
