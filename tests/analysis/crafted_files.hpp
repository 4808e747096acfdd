#pragma once
// Crafted result files for the reader's structural checks: edit a valid file through HDF5, then
// re-stamp its whole-file checksum, so that what is tested is the check behind the checksum.
#include <cstdint>
#include <string>

namespace hmco::results::testing {

// Overwrites element `flat_index` (row-major) of dataset `dataset` with `value`, converted by HDF5
// to the dataset's type, and re-stamps the checksum. Throws std::runtime_error on any HDF5 failure.
void overwrite_element(const std::string& path, const std::string& dataset, std::uint64_t flat_index, double value);

}  // namespace hmco::results::testing
