#include "analysis/results/variable_attributes.hpp"

#include <cmath>

#include "analysis/results/h5_io.hpp"
#include "analysis/results/result_reader.hpp"
#include "engine/study.hpp"

namespace hmco::results {
namespace {

// The attributes by which a NetCDF reader would change the values it reads; the schema has none.
constexpr std::string_view kDecodingAttributes[] = {"scale_factor", "add_offset", "missing_value", "_Unsigned"};
constexpr int kFirstStatus = -1, kLastStatus = 3;

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw FormatError(path + ": " + what); }

}  // namespace

Fill fill_of(const RunVariable& v) {
  if (!v.fill_attribute) return Fill::kNone;
  return v.element == Element::kFloat64 ? Fill::kNaN : Fill::kMinusOne;
}

std::vector<std::int8_t> status_flag_values() {
  std::vector<std::int8_t> values;
  for (int s = kFirstStatus; s <= kLastStatus; ++s) values.push_back(static_cast<std::int8_t>(s));
  return values;
}

std::string status_flag_meanings() {
  std::string meanings;
  for (int s = kFirstStatus; s <= kLastStatus; ++s) {
    if (!meanings.empty()) meanings += ' ';
    meanings += status_name(static_cast<Status>(s));
  }
  return meanings;
}

void check_plain_attributes(hid_t dataset, const std::string& path, const std::string& name, Fill fill) {
  const std::string where = path + ": " + name, who = "variable '" + name + "'";
  for (std::string_view a : kDecodingAttributes)
    if (has_attribute(dataset, std::string(a), where))
      fail(path, who + " has attribute '" + std::string(a) + "', which the schema does not have (it would change "
                 "the values read)");
  const bool present = has_attribute(dataset, "_FillValue", where);
  if (fill == Fill::kNone) {
    if (present) fail(path, who + " has a _FillValue attribute, which the schema does not have");
    return;
  }
  const char* expected = fill == Fill::kNaN ? "nan" : "-1";
  if (!present) fail(path, who + " lacks its _FillValue attribute (" + expected + ")");
  const AttributeKind kind = attribute_kind(dataset, "_FillValue", where);
  bool ok = kind.values == 1;
  if (ok && fill == Fill::kNaN) ok = kind.type_class == H5T_FLOAT && std::isnan(read_attribute<double>(dataset, "_FillValue", where));
  if (ok && fill == Fill::kMinusOne)
    ok = kind.type_class == H5T_INTEGER && read_attribute<std::int64_t>(dataset, "_FillValue", where) == -1;
  if (!ok) fail(path, who + " has a _FillValue other than the schema's (" + expected + ")");
}

void check_units(hid_t dataset, const std::string& path, const RunVariable& v) {
  const std::string name(v.name), where = path + ": " + name;
  if (!has_attribute(dataset, "units", where)) return;
  const std::string units = read_string_attribute(dataset, "units", where);
  if (v.units.empty())
    fail(path, "variable '" + name + "' has units '" + units + "', which the schema does not give it (a NetCDF "
               "reader may decode it, e.g. as a time span)");
  if (units != v.units)
    fail(path, "variable '" + name + "' has units '" + units + "', expected '" + std::string(v.units) + "'");
}

void check_flags(hid_t dataset, const std::string& path, const std::string& name,
                 const std::vector<std::int64_t>& values, const std::string& meanings) {
  const std::string where = path + ": " + name, who = "variable '" + name + "'";
  if (!has_attribute(dataset, "flag_values", where) || !has_attribute(dataset, "flag_meanings", where))
    fail(path, who + " lacks its flag_values / flag_meanings attributes");
  if (attribute_kind(dataset, "flag_values", where).type_class != H5T_INTEGER ||
      read_integer_attribute(dataset, "flag_values", where) != values)
    fail(path, who + ": flag_values are not the schema's " + std::to_string(values.front()) + ".." +
                   std::to_string(values.back()));
  const std::string found = read_string_attribute(dataset, "flag_meanings", where);
  if (found != meanings) fail(path, who + ": flag_meanings '" + found + "' are not the schema's '" + meanings + "'");
}

void check_status_flags(hid_t dataset, const std::string& path) {
  const std::vector<std::int8_t> codes = status_flag_values();
  check_flags(dataset, path, "status", std::vector<std::int64_t>(codes.begin(), codes.end()), status_flag_meanings());
}

}  // namespace hmco::results
