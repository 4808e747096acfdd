#include "analysis/sensitivity/design_file.hpp"

#include <sstream>

#include "analysis/results/h5_io.hpp"
#include "analysis/results/result_file.hpp"
#include "analysis/results/schema.hpp"

namespace hmco::sensitivity {
namespace {

// The design's names in the file (analysis/results/FORMAT.md §4.3), as its writer defines them.
constexpr const char* kMethod = results::attr::kDesignMethod;
constexpr const char* kFactors = results::attr::kDesignFactors;
constexpr const char* kSamples = results::attr::kDesignSamples;
constexpr const char* kLevels = results::attr::kDesignLevels;
const std::string kPoint(results::kDesignPoint);

// A variable over `cell`: one dimension of length cells (else DesignError naming it).
void check_over_cells(hid_t dataset, std::int64_t cells, const std::string& where) {
  const std::vector<hsize_t> shape = results::dataset_shape(dataset, where);
  if (shape.size() != 1 || shape[0] != static_cast<hsize_t>(cells))
    throw DesignError(where + ": not one value per cell (" + std::to_string(cells) + " cells)");
}

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

Design read_design(const results::ResultFile& f) {
  using namespace results;
  const H5Handle file = open_result_file(f.path, false);  // read_results verified the checksum
  const hid_t root = file.get();
  if (!has_attribute(root, kMethod, f.path))
    throw DesignError(f.path + ": the file holds no design (root attribute " + kMethod +
                      " missing: the study has no [design] table); sensitivity indices need a design of method "
                      "\"saltelli\" or \"morris\"");
  const auto need = [&](const char* name) {
    if (!has_attribute(root, name, f.path))
      throw DesignError(f.path + ": root attribute " + std::string(name) + " missing next to " + kMethod);
  };
  Design d;
  d.method = read_string_attribute(root, kMethod, f.path);
  need(kFactors);
  need(kSamples);
  d.factors = words(read_string_attribute(root, kFactors, f.path));
  d.samples = read_attribute<std::int64_t>(root, kSamples, f.path);
  if (d.method == "morris") {
    need(kLevels);
    d.levels = read_attribute<std::int32_t>(root, kLevels, f.path);
  }
  const std::string where = f.path + ": " + kPoint;
  if (!has_link(root, kPoint, f.path)) throw DesignError(f.path + ": variable " + kPoint + " missing next to " + kMethod);
  const H5Handle point = open_dataset(root, kPoint, where);
  if (!element_type_is(point.get(), Element::kInt32, where)) throw DesignError(where + " is not int32");
  check_over_cells(point.get(), f.cells, where);
  d.point.resize(static_cast<std::size_t>(f.cells));
  read_all(point.get(), H5T_NATIVE_INT32, d.point.data(), d.point.size(), where);
  for (const std::string& name : d.factors) {
    std::vector<double> values;
    for (const CellCoordinate& a : f.axes)
      if (a.variable == name && a.numeric) values = a.numbers;
    if (values.empty()) {  // a factor not listed among the sweep axes: its own variable over cell
      const std::string at = f.path + ": design factor " + name;
      if (!has_link(root, name, f.path)) throw DesignError(at + ": no such variable");
      const H5Handle ds = open_dataset(root, name, at);
      if (!element_type_is(ds.get(), Element::kFloat64, at)) throw DesignError(at + " is not float64");
      check_over_cells(ds.get(), f.cells, at);
      values.resize(static_cast<std::size_t>(f.cells));
      read_all(ds.get(), H5T_NATIVE_DOUBLE, values.data(), values.size(), at);
    }
    d.values.push_back(std::move(values));
  }
  return d;
}

}  // namespace hmco::sensitivity
