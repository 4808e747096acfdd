// format_table and format_csv (summarize.hpp): both iterate summary_columns(), the one column list.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "analysis/summary/summarize.hpp"
#include "analysis/summary/summary_columns.hpp"
#include "analysis/summary/summary_text.hpp"

namespace hmco::summary {

namespace {

// Aligned columns: text columns left, the rest right; a rule under the header row.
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

// The definitions behind the table's columns, for the optimum kind of the file.
std::string legend(Optimum optimum, bool generic, const SummaryOptions& o) {
  std::ostringstream os;
  const int pct = static_cast<int>(std::lround(100 * o.confidence));
  os << "θ_final, err, k, within and settle over finished, non-diverged runs: mean, median, IQR = Q3 − Q1 "
        "(linear quantiles), "
     << pct << "% CI = Student-t interval for the mean.\n";
  if (optimum == Optimum::kTwist)
    os << "err = median of wrap(θ_final − β) ∈ (−180°, 180°]; k = winding number round((θ − β)/360°), half turns "
          "down; within = |wrap| ≤ "
       << number_text(o.angle_tolerance_deg) << "° (Wilson " << pct << "% CI).\n";
  else if (optimum == Optimum::kCriticalDamping)
    os << "kd* = 2√((k_ph + Σ k_p) J) − k_dh (critical damping); err = median of k_d − kd*; within = |err| ≤ "
       << number_text(100 * o.gain_tolerance_rel) << "% of kd* (Wilson " << pct << "% CI).\n";
  else if (optimum == Optimum::kCriticalManifold)
    os << "err = median distance along k_d to the critical manifold K_d = 2√(K_p J); within = |err| ≤ "
       << number_text(100 * o.gain_tolerance_rel) << "% of that k_d* (Wilson " << pct << "% CI).\n";
  if (generic)
    os << "return = mean return G of each run's last loop (return_mean at n_updates); steps = environment steps "
          "of a run; median (IQR).\n";
  const std::string gain_band = number_text(100 * o.settle_gain_rel) + "%·|θ_final| + " + number_text(o.settle_gain_abs);
  os << "settle = first update after which θ stays within "
     << (generic ? gain_band : number_text(o.settle_angle_tol_deg) + "° (angles) / " + gain_band + " (gains)")
     << " of θ_final (engine/MODEL.md §5a); episodes = Σ loop episodes up to it; median (IQR).\n";
  return os.str();
}

}  // namespace

std::string format_table(const std::vector<CellSummary>& cells, const SummaryOptions& o, const std::string& title) {
  std::ostringstream os;
  if (!title.empty()) os << title << '\n';
  if (cells.empty()) {
    os << "(no cells)\n";
    return os.str();
  }
  os << legend(cells.front().optimum, cells.front().generic, o);
  std::vector<SummaryColumn> columns = summary_columns(cells.front(), o);
  std::erase_if(columns, [](const SummaryColumn& c) { return c.table.empty(); });
  std::vector<std::vector<std::string>> rows(1);
  std::vector<bool> left;
  for (const SummaryColumn& c : columns) rows[0].push_back(c.table), left.push_back(c.left);
  for (const CellSummary& s : cells) {
    std::vector<std::string>& row = rows.emplace_back();
    for (const SummaryColumn& c : columns) row.push_back(c.table_value(s));
  }
  os << align(rows, left);
  return os.str();
}

std::string format_csv(const std::vector<CellSummary>& cells) {
  if (cells.empty()) return "cell\n";
  std::vector<SummaryColumn> columns = summary_columns(cells.front(), {});
  std::erase_if(columns, [](const SummaryColumn& c) { return c.csv.empty(); });
  std::ostringstream os;
  for (std::size_t i = 0; i < columns.size(); ++i) os << (i ? "," : "") << csv_field(columns[i].csv);
  os << '\n';
  for (const CellSummary& s : cells) {
    for (std::size_t i = 0; i < columns.size(); ++i) os << (i ? "," : "") << csv_field(columns[i].csv_value(s));
    os << '\n';
  }
  return os.str();
}

}  // namespace hmco::summary
