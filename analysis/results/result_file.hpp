#pragma once
// Opening a finished result file, shared by the reader (result_reader.cpp) and merge's record reader
// (result_records.cpp): existence, not a journal, the whole-file checksum, HDF5, the schema version;
// and the length of a dimension. Internal to hmco_results (includes <hdf5.h>).
#include <cstdint>
#include <string>

#include "analysis/results/h5_handle.hpp"
#include "analysis/results/schema.hpp"

namespace hmco::results {

// The open file, read-only, after every check above; FormatError naming `path` otherwise.
H5Handle open_result_file(const std::string& path, bool verify_checksum);

// Length of dimension `d` (0 for an absent `episode`); FormatError if missing, not 1-D or implausible.
std::int64_t dimension_length(hid_t file, Dim d, const std::string& path);

}  // namespace hmco::results
