#include "studies/python/sensitivity_module.hpp"

#include <pybind11/stl.h>

#include "analysis/sensitivity/design_indices.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace hmco::python {
namespace {

py::list indices(const std::vector<double>& metric, const std::string& method, const std::vector<std::string>& factors,
                 std::int64_t samples, int levels, const std::vector<std::int32_t>& point,
                 const std::vector<std::vector<double>>& values, int resamples, double confidence, std::uint64_t seed) {
  sensitivity::Design d{method, factors, samples, levels, point, values};
  std::vector<sensitivity::GroupIndices> groups;
  try {
    groups = sensitivity::design_indices(metric, d, {resamples, confidence, seed});
  } catch (const sensitivity::DesignError& e) {
    throw py::value_error(e.what());
  } catch (const std::invalid_argument& e) {
    throw py::value_error(e.what());
  }
  py::list out;
  for (const sensitivity::GroupIndices& g : groups) {
    py::dict row;
    if (method == "morris") {
      std::vector<double> mu_star, mu, sigma;
      std::vector<std::int64_t> effects, dropped;
      for (const auto& m : g.morris.factors)
        mu_star.push_back(m.mu_star), mu.push_back(m.mu), sigma.push_back(m.sigma), effects.push_back(m.effects),
            dropped.push_back(m.dropped);
      row = py::dict("sweep_cell"_a = g.sweep_cell, "mu_star"_a = mu_star, "mu"_a = mu, "sigma"_a = sigma,
                     "effects"_a = effects, "dropped"_a = dropped, "trajectories"_a = g.morris.trajectories);
    } else {
      std::vector<double> s1, s1_low, s1_high, st, st_low, st_high;
      for (const auto& x : g.sobol.factors)
        s1.push_back(x.s1), s1_low.push_back(x.s1_low), s1_high.push_back(x.s1_high), st.push_back(x.st),
            st_low.push_back(x.st_low), st_high.push_back(x.st_high);
      row = py::dict("sweep_cell"_a = g.sweep_cell, "S1"_a = s1, "S1_low"_a = s1_low, "S1_high"_a = s1_high,
                     "ST"_a = st, "ST_low"_a = st_low, "ST_high"_a = st_high, "V"_a = g.sobol.variance,
                     "rows_used"_a = g.sobol.used, "rows_dropped"_a = g.sobol.dropped, "note"_a = g.sobol.reason);
    }
    out.append(row);
  }
  return out;
}

}  // namespace

void add_sensitivity(py::module_& m) {
  m.def("design_indices", &indices, "metric"_a, "method"_a, "factors"_a, "samples"_a, "levels"_a, "point"_a,
        "values"_a, "resamples"_a, "confidence"_a, "seed"_a,
        "Sensitivity indices of a design, one dict per sweep group (analysis/sensitivity/design_indices.hpp); "
        "ValueError naming the problem for a design without indices or bad options");
  m.attr("sensitivity_default_resamples") = sensitivity::kDefaultResamples;
  m.attr("sensitivity_default_seed") = sensitivity::kDefaultBootstrapSeed;
}

}  // namespace hmco::python
