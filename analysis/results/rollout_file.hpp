#pragma once
// The file `hmco simulate` writes: one deterministic rollout (engine/rollout.hpp, the columns a
// scenario's ScenarioRegistration::rollout gives) as CSV, or as a small HDF5 file of 1-D float64
// datasets, the first column the dimension scale of the others (FORMAT.md §10; not a result file:
// no user block, no schema version). Both forms come from the rollout's one column list.
//
// A file is written with the safety of a result file where it applies: through an output claim
// (output_claim.hpp: checked, locked, created exclusively as PATH.building, fsynced, and published
// by an atomic rename that replaces an existing file only with --overwrite); on any failure the
// unfinished file is deleted, so the file appears complete or not at all and an old one stays.
// Unlike a result file there is no checksum.
#include <cstdio>
#include <string>

#include "analysis/results/output_claim.hpp"
#include "engine/rollout.hpp"

namespace hmco::results {

// The CSV form to `out` (stdout or a file), streamed row by row: no in-memory copy of the text.
// False (errno set) when a write or the final flush failed.
bool write_rollout_csv(std::FILE* out, const hmco::Rollout& rollout);

// Writes `rollout` to the claimed output: HDF5 if its name ends in ".h5", else CSV.
// std::runtime_error("cannot write PATH: why") on any failure.
void write_rollout_file(OutputClaim& claim, const hmco::Rollout& rollout);
// The same, claiming `path` (no inputs) first: UsageError (output_files.hpp) if it cannot be
// written, or exists and !overwrite.
void write_rollout_file(const std::string& path, const hmco::Rollout& rollout, bool overwrite);

}  // namespace hmco::results
