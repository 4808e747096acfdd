#include "studies/python/run_schema.hpp"

#include <cmath>
#include <limits>

#include "analysis/results/schema.hpp"
#include "engine/scenarios/registry.hpp"

namespace hmco::python {
namespace py = pybind11;
using namespace pybind11::literals;

namespace {

py::dict row(const results::RunVariable& v) {
  using results::Element;
  const bool floating = v.element == Element::kFloat64;
  const std::size_t size = results::element_bytes(v.element);
  py::object fill = py::none();
  if (v.fill_attribute)
    fill = floating ? py::object(py::float_(std::numeric_limits<double>::quiet_NaN())) : py::object(py::int_(-1));
  py::list dims;
  bool episode = false;
  for (int d = 0; d < v.rank; ++d) {
    const results::Dim dim = v.dims[static_cast<std::size_t>(d)];
    dims.append(py::str(std::string(results::dim_name(dim))));
    episode = episode || dim == results::Dim::kEpisode;
  }
  // Optional: present only with its dimension (episode).
  return py::dict("name"_a = std::string(v.name), "h5_name"_a = std::string(v.h5_name), "dims"_a = py::tuple(dims),
                  "kind"_a = floating ? "f" : "i", "size"_a = size, "fill"_a = fill,
                  "optional"_a = episode, "long_name"_a = std::string(v.long_name),
                  "units"_a = std::string(v.units));
}

}  // namespace

py::list run_variables() {
  py::list rows;
  for (const results::RunVariable& v : results::kRunVariables) rows.append(row(v));
  return rows;
}

py::tuple precision_cell_variables() {
  py::list names;
  for (const std::string_view name : results::kPrecisionCellVariables) names.append(std::string(name));
  return py::tuple(names);
}

py::list schema2_outputs() {
  py::list rows;
  for (const ScenarioRegistration& reg : scenarios())
    for (const RunOutput& o : reg.outputs)
      if (!o.schema2_name.empty())
        rows.append(py::dict("kind"_a = std::string(reg.name), "name"_a = std::string(o.name),
                             "schema2_name"_a = std::string(o.schema2_name),
                             "per_update"_a = o.shape == OutputShape::kUpdate, "long_name"_a = std::string(o.long_name),
                             "units"_a = std::string(o.units)));
  return rows;
}

}  // namespace hmco::python
