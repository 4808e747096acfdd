#pragma once
// The file `hmco simulate` writes: one deterministic seesaw rollout (engine/simulate.hpp) as CSV,
// or as a small HDF5 file of 1-D float64 datasets (FORMAT.md §10; not a result file: no user block,
// no schema version). Both forms come from one column list (rollout_file.cpp).
//
// A file is written with the safety of a result file where it applies: created exclusively under a
// fresh temporary name next to it, fsynced, and published by an atomic rename that replaces an
// existing file only with `overwrite` (output_files.hpp, write_file_via); on any failure the
// temporary file is deleted, so the file appears complete or not at all and an old one stays.
// Unlike a result file there is no lock (one short process writes it) and no checksum.
#include <cstdio>
#include <string>

#include "engine/simulate.hpp"

namespace hmco::results {

// The CSV form to `out` (stdout or a file), streamed row by row: no in-memory copy of the text.
// False (errno set) when a write or the final flush failed.
bool write_rollout_csv(std::FILE* out, const hmco::SeesawRollout& rollout);

// Writes `rollout` to `path`: HDF5 if the name ends in ".h5", else CSV. Throws UsageError
// (output_files.hpp) if `path` exists and !overwrite, std::runtime_error("cannot write PATH: why")
// on any failure.
void write_rollout_file(const std::string& path, const hmco::SeesawRollout& rollout, bool overwrite);

}  // namespace hmco::results
