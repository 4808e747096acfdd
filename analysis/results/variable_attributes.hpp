#pragma once
// The attributes the schema fixes on a variable (FORMAT.md), for the writer that sets them and the
// reader that checks them: the `_FillValue` (NaN, −1 or none, schema.hpp), the `units` of a per-run
// variable, status' flag_values / flag_meanings, and none of the attributes by which a NetCDF
// reader (xarray, netCDF-C) would change the values it reads. Internal to hmco_results (<hdf5.h>).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "analysis/results/h5_handle.hpp"
#include "analysis/results/schema.hpp"

namespace hmco::results {

enum class Fill { kNone, kNaN, kMinusOne };
// The `_FillValue` attribute a per-run variable carries (schema.hpp fill_attribute).
Fill fill_of(const RunVariable& v);

// status' flag_values (-1..3) and flag_meanings (their names, space-separated).
std::vector<std::int8_t> status_flag_values();
std::string status_flag_meanings();

// Throws FormatError ("<path>: variable '<name>' ...") unless the dataset has the `_FillValue`
// `fill` (none for kNone) and no decoding attribute (scale_factor, add_offset, missing_value,
// _Unsigned).
void check_plain_attributes(hid_t dataset, const std::string& path, const std::string& name, Fill fill);
// The per-run variable's `units`: absent where the schema has none, else the schema's text (a
// units attribute such as "seconds" would make a NetCDF reader decode the counts as times).
void check_units(hid_t dataset, const std::string& path, const RunVariable& v);
// status' flag_values and flag_meanings exactly as the writer sets them.
void check_status_flags(hid_t dataset, const std::string& path);
// A variable's flag_values and flag_meanings (CF) exactly `values` and `meanings`: status', or a
// precision file's stop_reason (precision_cells.hpp).
void check_flags(hid_t dataset, const std::string& path, const std::string& name,
                 const std::vector<std::int64_t>& values, const std::string& meanings);

}  // namespace hmco::results
