#include "analysis/sensitivity/sensitivity_format.hpp"

#include <algorithm>

#include "analysis/summary/summary_text.hpp"

namespace hmco::sensitivity {
namespace {

using summary::csv_field;
using summary::csv_number;
using summary::number_text;

using Rows = std::vector<std::vector<std::string>>;

std::string aligned(const Rows& rows) {
  std::vector<std::size_t> width;
  const auto length = [](const std::string& s) {  // code points, so "μ*" and "σ" align
    std::size_t n = 0;
    for (unsigned char c : s) n += (c & 0xC0) != 0x80;
    return n;
  };
  for (const auto& r : rows)
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (width.size() <= i) width.push_back(0);
      width[i] = std::max(width[i], length(r[i]));
    }
  std::string out;
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const std::size_t pad = width[i] - length(r[i]);
      line += (i == 0 ? r[i] + std::string(pad, ' ') : "  " + std::string(pad, ' ') + r[i]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + '\n';
  }
  return out;
}

}  // namespace

std::string format_table(const SensitivityReport& r) {
  const bool morris = r.method == "morris";
  std::string out = r.title.empty() ? "" : r.title + "\n";
  const int pct = static_cast<int>(r.bootstrap.confidence * 100 + 0.5);
  if (morris)
    out += "Morris elementary effects of " + r.metric +
           ": mu* = mean |EE|, mu = mean EE, sigma = sd of EE; EE per unit-cube range of the factor\n";
  else
    out += "Sobol' indices of " + r.metric + ": S1 (Saltelli 2010), ST (Jansen); " + std::to_string(pct) +
           "% percentile bootstrap CIs, " + std::to_string(r.bootstrap.resamples) + " resamples of the base rows (seed " +
           std::to_string(r.bootstrap.seed) + ")\n";
  for (std::size_t g = 0; g < r.groups.size(); ++g) {
    const GroupIndices& group = r.groups[g];
    std::string label;
    for (std::size_t a = 0; a < r.group_axes.size(); ++a)
      label += (a ? ", " : "") + r.group_axes[a] + " = " + r.group_values[g][a];
    out += "\n";
    Rows rows;
    if (morris) {
      out += (label.empty() ? "" : label + ": ") + std::to_string(group.morris.trajectories) + " trajectories\n";
      rows.push_back({"factor", "mu*", "mu", "sigma", "effects"});
      for (std::size_t i = 0; i < r.factors.size(); ++i) {
        const MorrisIndex& m = group.morris.factors[i];
        rows.push_back({r.factors[i], number_text(m.mu_star), number_text(m.mu), number_text(m.sigma),
                        std::to_string(m.effects) + (m.dropped ? " (" + std::to_string(m.dropped) + " n/a)" : "")});
      }
    } else {
      const SobolResult& s = group.sobol;
      out += (label.empty() ? "" : label + ": ") + std::to_string(s.used) + " of " + std::to_string(s.base_rows) +
             " base rows, V = " + number_text(s.variance) +
             (s.dropped ? " (" + std::to_string(s.dropped) + " rows without a value left out)" : "") + "\n";
      if (!s.reason.empty()) out += "indices n/a: " + s.reason + "\n";
      rows.push_back({"factor", "S1", std::to_string(pct) + "% CI", "ST", std::to_string(pct) + "% CI"});
      for (std::size_t i = 0; i < r.factors.size(); ++i) {
        const SobolIndex& x = s.factors[i];
        rows.push_back({r.factors[i], number_text(x.s1), summary::interval_text(x.s1_low, x.s1_high, false), number_text(x.st),
                        summary::interval_text(x.st_low, x.st_high, false)});
      }
    }
    out += aligned(rows);
  }
  return out;
}

std::string format_csv(const SensitivityReport& r) {
  const bool morris = r.method == "morris";
  std::string out;
  // Fields appended one by one: `"," + text` trips GCC 12's -Wrestrict false positive.
  const auto field = [&out](const std::string& text) {
    if (!out.empty() && out.back() != '\n') out += ',';
    out += text;
  };
  for (const std::string& a : r.group_axes) field(csv_field(a));
  field(morris ? "factor,mu_star,mu,sigma,effects,dropped" : "factor,S1,S1_low,S1_high,ST,ST_low,ST_high,V,rows_used,rows_dropped,note");
  out += '\n';
  for (std::size_t g = 0; g < r.groups.size(); ++g)
    for (std::size_t i = 0; i < r.factors.size(); ++i) {
      for (const std::string& v : r.group_values[g]) field(csv_field(v));
      field(csv_field(r.factors[i]));
      if (morris) {
        const MorrisIndex& m = r.groups[g].morris.factors[i];
        for (double v : {m.mu_star, m.mu, m.sigma}) field(csv_number(v));
        field(std::to_string(m.effects));
        field(std::to_string(m.dropped));
      } else {
        const SobolResult& s = r.groups[g].sobol;
        const SobolIndex& x = s.factors[i];
        for (double v : {x.s1, x.s1_low, x.s1_high, x.st, x.st_low, x.st_high, s.variance}) field(csv_number(v));
        field(std::to_string(s.used));
        field(std::to_string(s.dropped));
        field(csv_field(s.reason));
      }
      out += '\n';
    }
  return out;
}

}  // namespace hmco::sensitivity
