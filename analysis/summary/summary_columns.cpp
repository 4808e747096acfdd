#include "analysis/summary/summary_columns.hpp"

#include <cmath>
#include <cstdint>

#include "analysis/summary/summary_text.hpp"

namespace hmco::summary {

namespace {

using Value = std::function<std::string(const CellSummary&)>;

class ColumnList {
 public:
  void both(std::string csv, std::string table, Value csv_value, Value table_value, bool left = false) {
    columns_.push_back({std::move(csv), std::move(table), left, std::move(csv_value), std::move(table_value)});
  }
  void csv(std::string name, Value value) { columns_.push_back({std::move(name), "", false, std::move(value), {}}); }
  void table(std::string head, Value value) { columns_.push_back({"", std::move(head), false, {}, std::move(value)}); }
  std::vector<SummaryColumn> take() { return std::move(columns_); }

 private:
  std::vector<SummaryColumn> columns_;
};

Value count(std::int64_t CellSummary::*field) {
  return [field](const CellSummary& s) { return std::to_string(s.*field); };
}
Value csv_of(double CellSummary::*field) {
  return [field](const CellSummary& s) { return csv_number(s.*field); };
}

void status_columns(ColumnList* cols) {
  const struct {
    const char *csv, *table;
    std::int64_t CellSummary::*field;
  } statuses[] = {{"runs", "runs", &CellSummary::runs},          {"converged", "conv", &CellSummary::converged},
                  {"max_updates", "maxu", &CellSummary::max_updates}, {"budget", "budget", &CellSummary::budget},
                  {"diverged", "div", &CellSummary::diverged},   {"pending", "pend", &CellSummary::pending}};
  for (const auto& st : statuses) cols->both(st.csv, st.table, count(st.field), count(st.field));
}

// θ_final of parameter j: mean, median, IQR and the CI in the table; every field in the CSV.
void param_columns(const ParamSummary& p, std::size_t j, int pct, ColumnList* cols) {
  auto loc = [j](double Location::*field) {
    return [j, field](const CellSummary& s) { return csv_number(s.params[j].theta_final.*field); };
  };
  auto shown = [j](double Location::*field) {
    return [j, field](const CellSummary& s) {
      return value_text(s.params[j].theta_final.*field, s.params[j].angle);
    };
  };
  const std::string units = p.units.empty() ? "" : " [" + p.units + "]";
  cols->csv(p.name + "_units", [j](const CellSummary& s) { return s.params[j].units; });
  cols->csv(p.name + "_n", [j](const CellSummary& s) { return std::to_string(s.params[j].theta_final.n); });
  cols->both(p.name + "_mean", p.name + " mean" + units, loc(&Location::mean), shown(&Location::mean));
  cols->both(p.name + "_median", "median", loc(&Location::median), shown(&Location::median));
  cols->csv(p.name + "_q1", loc(&Location::q1));
  cols->csv(p.name + "_q3", loc(&Location::q3));
  cols->both(p.name + "_iqr", "IQR", loc(&Location::iqr), shown(&Location::iqr));
  cols->csv(p.name + "_ci_low", loc(&Location::ci_low));
  cols->csv(p.name + "_ci_high", loc(&Location::ci_high));
  cols->table(std::to_string(pct) + "% CI", [j](const CellSummary& s) {
    const ParamSummary& q = s.params[j];
    return interval_text(q.theta_final.ci_low, q.theta_final.ci_high, q.angle);
  });
}

// The optimum, the error against it, the winding numbers (twist) and the share within the band.
void optimum_columns(Optimum opt, const SummaryOptions& o, ColumnList* cols) {
  const bool twist = opt == Optimum::kTwist;
  const bool gains = opt == Optimum::kCriticalDamping || opt == Optimum::kCriticalManifold;
  cols->csv("optimum", [](const CellSummary& s) { return std::string(optimum_name(s.optimum)); });
  const Value optimum_value = csv_of(&CellSummary::optimum_value);
  if (twist)
    cols->both("optimum_value", "β [deg]", optimum_value,
               [](const CellSummary& s) { return value_text(s.optimum_value, true); });
  else if (opt == Optimum::kCriticalDamping)
    cols->both("optimum_value", "kd*", optimum_value, [](const CellSummary& s) { return number_text(s.optimum_value); });
  else
    cols->csv("optimum_value", optimum_value);
  cols->csv("error_mean", [](const CellSummary& s) { return csv_number(s.error.mean); });
  const Value error_median = [](const CellSummary& s) { return csv_number(s.error.median); };
  if (twist)
    cols->both("error_median", "err [deg]", error_median,
               [](const CellSummary& s) { return value_text(s.error.median, true); });
  else if (gains)
    cols->both("error_median", "err", error_median, [](const CellSummary& s) { return number_text(s.error.median); });
  else
    cols->csv("error_median", error_median);
  cols->csv("error_q1", [](const CellSummary& s) { return csv_number(s.error.q1); });
  cols->csv("error_q3", [](const CellSummary& s) { return csv_number(s.error.q3); });

  const struct {
    const char *csv, *table;
    std::int64_t CellSummary::*field;
  } windings[] = {{"winding_0", "k=0", &CellSummary::winding_zero},
                  {"winding_plus_1", "k=+1", &CellSummary::winding_plus_one},
                  {"winding_minus_1", "k=-1", &CellSummary::winding_minus_one},
                  {"winding_other", "k other", &CellSummary::winding_other}};
  for (const auto& w : windings) {
    const auto field = w.field;
    // A count is "n/a" for a cell whose runs were not judged against a twist.
    const Value csv_value = [field](const CellSummary& s) {
      return s.optimum == Optimum::kTwist && s.within.n > 0 ? std::to_string(s.*field) : "n/a";
    };
    if (twist)
      cols->both(w.csv, w.table, csv_value,
                 [field](const CellSummary& s) { return s.within.n > 0 ? std::to_string(s.*field) : "n/a"; });
    else
      cols->csv(w.csv, csv_value);
  }
  cols->csv("tolerance", csv_of(&CellSummary::tolerance));
  cols->csv("within_hits", [](const CellSummary& s) { return std::to_string(s.within.hits); });
  cols->csv("within_n", [](const CellSummary& s) { return std::to_string(s.within.n); });
  cols->csv("within_share", [](const CellSummary& s) { return csv_number(s.within.p); });
  cols->csv("within_low", [](const CellSummary& s) { return csv_number(s.within.low); });
  cols->csv("within_high", [](const CellSummary& s) { return csv_number(s.within.high); });
  const Value within = [](const CellSummary& s) { return share_text(s.within); };
  if (twist) cols->table("within " + number_text(o.angle_tolerance_deg) + "°", within);
  else if (gains) cols->table("within " + number_text(100 * o.gain_tolerance_rel) + "%", within);
}

// A scenario without statistics of its own (summarize.hpp): final return and steps per run.
void generic_columns(ColumnList* cols) {
  for (const auto& [name, head, field] : {std::tuple{"return_final", "return", &CellSummary::return_final},
                                          std::tuple{"steps", "steps", &CellSummary::steps}}) {
    const std::string n = name;
    const auto f = field;
    cols->csv(n + "_mean", [f](const CellSummary& s) { return csv_number((s.*f).mean); });
    cols->csv(n + "_median", [f](const CellSummary& s) { return csv_number((s.*f).median); });
    cols->csv(n + "_q1", [f](const CellSummary& s) { return csv_number((s.*f).q1); });
    cols->csv(n + "_q3", [f](const CellSummary& s) { return csv_number((s.*f).q3); });
    cols->table(head, [f](const CellSummary& s) { return median_iqr_text(s.*f); });
  }
}

void settle_columns(ColumnList* cols) {
  for (const auto& [name, head, field] : {std::tuple{"settle_updates", "settle upd", &CellSummary::settle_updates},
                                          std::tuple{"settle_episodes", "settle ep", &CellSummary::settle_episodes}}) {
    const std::string n = name;
    const auto f = field;
    cols->csv(n + "_median", [f](const CellSummary& s) { return csv_number((s.*f).median); });
    cols->csv(n + "_q1", [f](const CellSummary& s) { return csv_number((s.*f).q1); });
    cols->csv(n + "_q3", [f](const CellSummary& s) { return csv_number((s.*f).q3); });
    cols->table(head, [f](const CellSummary& s) { return median_iqr_text(s.*f); });
  }
  cols->csv("settle_angle_tol_deg", csv_of(&CellSummary::settle_angle_tol_deg));
  cols->csv("settle_gain_rel", csv_of(&CellSummary::settle_gain_rel));
  cols->csv("settle_gain_abs", csv_of(&CellSummary::settle_gain_abs));
}

}  // namespace

std::vector<SummaryColumn> summary_columns(const CellSummary& first, const SummaryOptions& o) {
  ColumnList cols;
  const Value cell = [](const CellSummary& s) { return std::to_string(s.cell); };
  cols.both("cell", "cell", cell, cell);
  for (std::size_t i = 0; i < first.axis_names.size(); ++i)
    cols.both(
        first.axis_names[i], first.axis_names[i],
        [i](const CellSummary& s) {
          return i < s.axis_numeric.size() && s.axis_numeric[i] ? csv_number(s.axis_numbers[i]) : s.axis_values[i];
        },
        [i](const CellSummary& s) { return s.axis_values[i]; }, /*left=*/true);
  status_columns(&cols);
  const int pct = static_cast<int>(std::lround(100 * o.confidence));
  for (std::size_t j = 0; j < first.params.size(); ++j) param_columns(first.params[j], j, pct, &cols);
  optimum_columns(first.optimum, o, &cols);
  if (first.generic) generic_columns(&cols);
  settle_columns(&cols);
  return cols.take();
}

}  // namespace hmco::summary
