#pragma once
// Opening a finished result file, shared by the reader (result_reader.cpp) and merge's record reader
// (result_records.cpp): existence, not a journal, the whole-file checksum, HDF5, the schema version,
// only the file's own plain datasets; the length of a dimension; the file's structure (everything but
// the per-run variables). Internal to hmco_results (includes <hdf5.h>). An untrusted file is opened
// only in a reader process (reader_process.hpp).
#include <cstdint>
#include <string>

#include "analysis/results/h5_handle.hpp"
#include "analysis/results/schema.hpp"

namespace hmco::results {

// The open file, read-only, after every check above; FormatError naming `path` otherwise. "Only its
// own plain datasets": every link in the root group is a hard link to a dataset (no external or soft
// link, no group), stored in the file (no external raw-data files, no virtual dataset) with no
// filter but the ones hmco writes (shuffle, deflate, Fletcher-32); dynamically loaded filter
// plugins are switched off. So everything read is this file's own bytes, decoded as hmco wrote them.
H5Handle open_result_file(const std::string& path, bool verify_checksum);

// Length of dimension `d` (0 for an absent `episode`); FormatError if missing, not 1-D or implausible.
std::int64_t dimension_length(hid_t file, Dim d, const std::string& path);

struct ResultFile;
// Root attributes, dimensions, the name variables, the sweep axes and whether the human's columns
// exist, checked as read_results checks them (result_reader.cpp); the per-run variables are left empty.
void read_file_structure(hid_t file, const std::string& path, ResultFile& out);

}  // namespace hmco::results
