#include "analysis/sensitivity/design_indices.hpp"

namespace hmco::sensitivity {
namespace {

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// The step from point k to k + 1 of a trajectory whose first cell is `first` (header comment).
MorrisStep morris_step(const Design& design, std::size_t first, std::size_t k, double delta, std::int64_t trajectory) {
  MorrisStep step{-1, 0};
  for (std::size_t i = 0; i < design.factors.size(); ++i) {
    const double v0 = design.values[i][first + k], v1 = design.values[i][first + k + 1];
    if (v0 == v1) continue;
    if (step.factor >= 0)
      throw DesignError("morris trajectory " + std::to_string(trajectory) + ", step " + std::to_string(k) +
                        " (cells " + std::to_string(first + k) + " and " + std::to_string(first + k + 1) +
                        ") moves factors " + design.factors[static_cast<std::size_t>(step.factor)] + " and " +
                        design.factors[i] + "; a step moves exactly one");
    step = {static_cast<int>(i), v1 > v0 ? delta : -delta};
  }
  if (step.factor < 0)
    throw DesignError("morris trajectory " + std::to_string(trajectory) + ", step " + std::to_string(k) + " (cells " +
                      std::to_string(first + k) + " and " + std::to_string(first + k + 1) +
                      ") moves no factor (an integer key whose rounded values coincide?); its effect is unknown");
  return step;
}

}  // namespace

std::int64_t design_points(const Design& d) {
  if (d.method != "saltelli" && d.method != "morris") {
    const bool known = d.method == "sobol" || d.method == "lhs" || d.method == "random" || d.method == "grid";
    throw DesignError("design method " + quoted(d.method) +
                      (known ? " has neither A/B blocks nor trajectories" : " is not a design method hmco knows") +
                      ": sensitivity indices need design method \"saltelli\" (Sobol' indices S1, ST) or \"morris\" "
                      "(elementary effects mu*, sigma)");
  }
  if (d.factors.empty()) throw DesignError("the design names no factors (root attribute design_factors)");
  if (d.samples < 2)
    throw DesignError("design_samples = " + std::to_string(d.samples) + ": the indices need at least 2 " +
                      (d.method == "morris" ? "trajectories" : "base samples"));
  if (d.method == "morris" && d.levels < 2)
    throw DesignError("design_levels = " + std::to_string(d.levels) + ": morris needs at least 2 grid levels");
  const auto k = static_cast<std::int64_t>(d.factors.size());
  return d.samples * (d.method == "morris" ? k + 1 : k + 2);
}

std::vector<GroupIndices> design_indices(std::span<const double> metric, const Design& d,
                                         const BootstrapOptions& options) {
  validate(options);
  const std::int64_t P = design_points(d);
  const auto cells = static_cast<std::int64_t>(metric.size());
  if (static_cast<std::int64_t>(d.point.size()) != cells)
    throw DesignError("design_point has " + std::to_string(d.point.size()) + " values for " + std::to_string(cells) +
                      " cells");
  if (cells == 0 || cells % P != 0)
    throw DesignError(std::to_string(cells) + " cells are not a whole number of designs of P = " + std::to_string(P) +
                      " points (" + d.method + ", N = " + std::to_string(d.samples) + ", d = " +
                      std::to_string(d.factors.size()) + ")");
  for (std::int64_t c = 0; c < cells; ++c)
    if (d.point[static_cast<std::size_t>(c)] != c % P)
      throw DesignError("cell " + std::to_string(c) + " has design_point " + std::to_string(d.point[static_cast<std::size_t>(c)]) +
                        ", expected cell mod P = " + std::to_string(c % P) + " (cell = sweep_cell * P + point)");
  const int k = static_cast<int>(d.factors.size());
  const bool morris = d.method == "morris";
  if (morris && (d.values.size() != d.factors.size()))
    throw DesignError("morris needs the value of every factor in every cell");
  for (const auto& v : d.values)
    if (static_cast<std::int64_t>(v.size()) != cells) throw DesignError("a factor variable does not have one value per cell");
  const double delta = morris ? morris_delta(d.levels) : 0;

  std::vector<GroupIndices> out;
  for (std::int64_t g = 0; g < cells / P; ++g) {
    GroupIndices group;
    group.sweep_cell = g;
    const std::span<const double> y = metric.subspan(static_cast<std::size_t>(g * P), static_cast<std::size_t>(P));
    if (!morris) {
      group.sobol = saltelli_indices(y, k, options);
    } else {
      std::vector<MorrisStep> steps;
      for (std::int64_t t = 0; t < d.samples; ++t)
        for (int s = 0; s < k; ++s)
          steps.push_back(morris_step(d, static_cast<std::size_t>(g * P + t * (k + 1)), static_cast<std::size_t>(s), delta, t));
      try {
        group.morris = morris_indices(y, k, steps);
      } catch (const std::invalid_argument& e) {
        throw DesignError(e.what());  // a trajectory that moves a factor twice is the file's fault
      }
    }
    out.push_back(std::move(group));
  }
  return out;
}

}  // namespace hmco::sensitivity
