#pragma once
// The result-file schema (version 3; the format is described in FORMAT.md beside this file): every dimension, variable and root-attribute name, the shape,
// element type and fill of every per-run variable, and the chunking policy. The writer creates the
// file from these tables and the reader checks a file against them, so a name lives in one place.
// The names they reserve for the file's own use are reserved_names.hpp. The tables are constexpr
// and need only the standard library (the config layer reads them without linking hmco_results).
//
// Layout (NetCDF-4 compatible, flat root group):
//   dimensions (1-D int64 dimension-scale datasets holding 0..n-1):
//     run (R = runs), update (U = trace rows, 0 = initial policy), param (P), cell (C), agent (A),
//     episode (E, only when some cell records episodes).
//   The per-run variable `cell(run)` shares its name with the dimension `cell`; NetCDF-4 resolves
//   that the standard way: the HDF5 dataset `cell` is the bare dimension scale (NAME = "This is a
//   netCDF dimension but not a netCDF variable."), the variable is stored as `_nc4_non_coord_cell`
//   and h5netcdf/netCDF-C present it as `cell`.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "engine/limits.hpp"

namespace hmco::results {

inline constexpr int kSchemaVersion = 3;  // 3: scenario outputs (below); 2: user-block checksum, Fletcher-32, v1.8 metadata
inline constexpr int kOldestSchemaVersion = 2;  // still read: its fixed variables are a scenario's outputs (FORMAT.md §4a)

enum class Dim { kRun, kUpdate, kParam, kCell, kAgent, kEpisode };
inline constexpr int kNumDims = 6;
inline constexpr std::array<std::string_view, kNumDims> kDimNames{"run", "update", "param", "cell", "agent", "episode"};
constexpr std::string_view dim_name(Dim d) { return kDimNames[static_cast<std::size_t>(d)]; }
// The longest each dimension may be: a study limit (engine/limits.hpp), for writer and readers alike.
constexpr std::int64_t dim_max(Dim d) { return limits::dimension_max(dim_name(d)); }
static_assert(dim_max(Dim::kRun) > 0 && dim_max(Dim::kUpdate) > 0 && dim_max(Dim::kParam) > 0 &&
              dim_max(Dim::kCell) > 0 && dim_max(Dim::kAgent) > 0 && dim_max(Dim::kEpisode) > 0);

// Dimension name → HDF5 dataset name is the identity; a dimension without a coordinate variable
// carries this NAME attribute (NetCDF-4 convention, followed by the length in %10d).
inline constexpr std::string_view kNotAVariable = "This is a netCDF dimension but not a netCDF variable.";
inline constexpr std::string_view kNonCoordPrefix = "_nc4_non_coord_";

enum class Element { kInt8, kInt32, kInt64, kFloat64 };
constexpr std::size_t element_bytes(Element e) {
  switch (e) {
    case Element::kInt8: return 1;
    case Element::kInt32: return 4;
    case Element::kInt64:
    case Element::kFloat64: return 8;
  }
  return 8;
}

// Variables with a leading `run` dimension. Integer variables use −1 as the HDF5 fill value (status
// −1 = pending = run not written); float variables use NaN. `fill_attribute` adds the matching CF
// `_FillValue` attribute (for floats and n_loop_episodes: a reader masks them; the other integers
// stay integers in xarray).
enum class RunVar {
  kCell, kReplicate, kStatus, kNUpdates, kNEpisodes, kNSteps, kNSkippedLoops, kThetaFinal,
  kTheta, kGrad, kReturnMean, kNLoopEpisodes, kSigma, kEpisodeReturn,
};
struct RunVariable {
  RunVar id;
  std::string_view name;          // NetCDF / xarray name
  std::string_view h5_name;       // HDF5 dataset name (differs only for `cell`)
  int rank;
  std::array<Dim, 3> dims;        // first `rank` used; dims[0] = kRun
  Element element;
  bool fill_attribute;
  std::string_view long_name;
  std::string_view units;         // empty = no `units` attribute
};

inline constexpr std::string_view kParamUnitsNote =
    "engine units, see param_units(param); angles in rad";

inline constexpr std::array<RunVariable, 14> kRunVariables{{
    {RunVar::kCell, "cell", "_nc4_non_coord_cell", 1, {Dim::kRun}, Element::kInt32, false,
     "cell index of the run (cell-major: run = cell*replicates + replicate)", ""},
    {RunVar::kReplicate, "replicate", "replicate", 1, {Dim::kRun}, Element::kInt32, false,
     "replicate index of the run within its cell", ""},
    {RunVar::kStatus, "status", "status", 1, {Dim::kRun}, Element::kInt8, false,
     "how the run ended (codes and names in flag_values, flag_meanings)", ""},
    {RunVar::kNUpdates, "n_updates", "n_updates", 1, {Dim::kRun}, Element::kInt32, false,
     "policy updates applied", ""},
    {RunVar::kNEpisodes, "n_episodes", "n_episodes", 1, {Dim::kRun}, Element::kInt64, false,
     "episodes simulated, skipped loops included", ""},
    {RunVar::kNSteps, "n_steps", "n_steps", 1, {Dim::kRun}, Element::kInt64, false,
     "environment steps simulated", ""},
    {RunVar::kNSkippedLoops, "n_skipped_loops", "n_skipped_loops", 1, {Dim::kRun}, Element::kInt32,
     false, "co-adaptation loops discarded without an update", ""},
    {RunVar::kThetaFinal, "theta_final", "theta_final", 2, {Dim::kRun, Dim::kParam},
     Element::kFloat64, true, "last finite policy parameters", kParamUnitsNote},
    {RunVar::kTheta, "theta", "theta", 3, {Dim::kRun, Dim::kUpdate, Dim::kParam}, Element::kFloat64,
     true, "policy parameters after the update (update 0 = initial policy)", kParamUnitsNote},
    {RunVar::kGrad, "grad", "grad", 3, {Dim::kRun, Dim::kUpdate, Dim::kParam}, Element::kFloat64,
     true, "gradient estimate that produced the update (update 0 = NaN)",
     "return per engine unit of the parameter, see param_units(param); angles in rad"},
    {RunVar::kReturnMean, "return_mean", "return_mean", 2, {Dim::kRun, Dim::kUpdate},
     Element::kFloat64, true, "mean return G of the loop that produced the update", ""},
    {RunVar::kNLoopEpisodes, "n_loop_episodes", "n_loop_episodes", 2, {Dim::kRun, Dim::kUpdate},
     Element::kInt32, true, "episodes in the loop that produced the update", ""},
    {RunVar::kSigma, "sigma", "sigma", 3, {Dim::kRun, Dim::kUpdate, Dim::kAgent},
     Element::kFloat64, true, "exploration variance Sigma after the update (a variance, not a std)",
     ""},
    {RunVar::kEpisodeReturn, "episode_return", "episode_return", 2, {Dim::kRun, Dim::kEpisode},
     Element::kFloat64, true, "return G of every episode, in simulation order", ""},
}};
inline constexpr std::size_t kNumRunVars = kRunVariables.size();
const RunVariable& run_variable(RunVar id);

// Scenario outputs (engine/scenarios/run_output.hpp): float64 per-run variables of dimensions (run)
// or (run, update), fill NaN, with long_name, units and this role attribute; the root attribute
// kScenarioOutputs names them in declaration order. Their names are the scenario's, so the schema
// reserves none of them; a file holds at most kMaxOutputs.
inline constexpr const char* kRoleAttribute = "hmco_role";
inline constexpr std::string_view kScenarioOutputRole = "scenario output";
inline constexpr std::size_t kMaxOutputs = 64;

// Per-parameter / per-agent string variables; per-cell sweep-axis variables are named by the study.
inline constexpr std::string_view kParamName = "param_name";
inline constexpr std::string_view kParamUnits = "param_units";
inline constexpr std::string_view kAgentName = "agent_name";
inline constexpr std::string_view kConfigKeyAttribute = "config_key";  // on each sweep-axis variable
// With a [design]: int32 (cell), the cell's design point in [0, P); cell = sweep_cell · P + design_point.
inline constexpr std::string_view kDesignPoint = "design_point";
// Only in a precision study's file (FORMAT.md §4.4), each over `cell`: the cell's runs (int32), why it
// stopped (int8: kStopReasonNames), the metric's estimate and its CI's half-width there (float64).
inline constexpr std::string_view kCellReplicates = "cell_replicates";
inline constexpr std::string_view kStopReason = "stop_reason";
inline constexpr std::string_view kPrecisionEstimate = "precision_estimate";
inline constexpr std::string_view kPrecisionCiHalfWidth = "precision_ci_half_width";
inline constexpr std::string_view kPrecisionCellVariables[] = {kCellReplicates, kStopReason, kPrecisionEstimate,
                                                               kPrecisionCiHalfWidth};

// Root attributes.
namespace attr {
inline constexpr const char* kSchemaVersion = "hmco_schema_version";
inline constexpr const char* kConventions = "Conventions";
inline constexpr const char* kVersion = "hmco_version";
inline constexpr const char* kGitCommit = "git_commit";
inline constexpr const char* kCommandLine = "command_line";
inline constexpr const char* kShard = "shard";  // only in shard files: "I/N"
inline constexpr const char* kStudyName = "study_name";
inline constexpr const char* kConfigToml = "config_toml";
inline constexpr const char* kSeed = "seed";
inline constexpr const char* kStreams = "streams";
inline constexpr const char* kCellsCorrelated = "cells_correlated";
inline constexpr const char* kRng = "rng";
inline constexpr const char* kReplicates = "replicates";
inline constexpr const char* kThreads = "threads";
inline constexpr const char* kLanes = "lanes";
inline constexpr const char* kWallSeconds = "wall_seconds";
inline constexpr const char* kEnvSteps = "env_steps";
inline constexpr const char* kCreatedUtc = "created_utc";
inline constexpr const char* kSweepAxes = "sweep_axes";  // sweep-axis variable names, space-separated, axis order
inline constexpr const char* kScenarioOutputs = "scenario_outputs";  // scenario-output names, space-separated (schema 3)
// Only with a [design] (FORMAT.md §4.3): its method, its factors' variable names (space-separated,
// factor order; also the last names of sweep_axes), N, seed, scramble (0/1), and levels (morris only).
inline constexpr const char* kDesignMethod = "design_method";
inline constexpr const char* kDesignFactors = "design_factors";
inline constexpr const char* kDesignSamples = "design_samples";
inline constexpr const char* kDesignSeed = "design_seed";
inline constexpr const char* kDesignScramble = "design_scramble";
inline constexpr const char* kDesignLevels = "design_levels";
// Only with [study.precision] (FORMAT.md §4.4): the rule — metric name, target half-width, confidence,
// max_replicates, batch. Their presence makes the file ragged (runs per cell in cell_replicates).
inline constexpr const char* kPrecisionMetric = "precision_metric";
inline constexpr const char* kPrecisionHalfWidth = "precision_half_width";
inline constexpr const char* kPrecisionConfidence = "precision_confidence";
inline constexpr const char* kPrecisionMaxReplicates = "precision_max_replicates";
inline constexpr const char* kPrecisionBatch = "precision_batch";
}  // namespace attr
inline constexpr std::string_view kConventionsValue = "CF-1.8";

// Chunking: whole runs along `run`, at most kMaxRunsPerChunk runs and about kChunkBytes per chunk;
// a run too large for one chunk is split along its next dimensions. Unwritten chunks are never
// allocated, so a partial file costs only what has been written.
inline constexpr std::int64_t kChunkBytes = std::int64_t{1} << 20;
inline constexpr std::int64_t kMaxRunsPerChunk = 64;
inline constexpr int kDeflateLevel = 1;
// The chunk shape for a dataset of shape `dims` (dims[0] = runs, every entry ≥ 1).
std::vector<std::uint64_t> chunk_shape(const std::vector<std::uint64_t>& dims, std::size_t element_bytes);

}  // namespace hmco::results
