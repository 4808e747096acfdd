#pragma once
// What the engine is asked to compute (a Study: cells × replicates) and what it hands back for every
// run (a RunRecord). The study layer builds Studies from TOML; the io layer writes RunRecords.
#include <cstdint>
#include <string>
#include <limits>
#include <optional>
#include <vector>

#include "engine/options.hpp"
#include "engine/scenarios/run_output.hpp"

namespace hmco {

// How a run ended (engine/MODEL.md §5). Ordered by severity: the run status of several agents is the maximum.
enum class Status : std::int8_t { kPending = -1, kConverged = 0, kMaxUpdates = 1, kBudget = 2, kDiverged = 3 };
const char* status_name(Status s);

// One run of a study: which cell, which replicate, and the key of its random stream (engine/MODEL.md §2a).
struct RunSpec {
  std::int64_t run = 0;             // global run index (cell-major: run = cell·replicates + replicate)
  std::int32_t cell = 0;
  std::int32_t replicate = 0;
  std::uint64_t stream_id = 0;      // run (independent streams) or replicate (paired streams)
};

// A sweep axis as the study file states it: a config key path and its values (as TOML text).
struct SweepAxis {
  std::string key;                  // e.g. "scenario.twist_deg"
  std::string variable;             // its name in the result file, e.g. "twist_deg"
  bool numeric = true;              // numeric axes are stored as float64, the rest as strings
  std::vector<double> numbers;      // one per value (numeric axes)
  std::vector<std::string> labels;  // one per value (TOML text; strings unquoted)
};

// A sampling design over numeric keys ([design], studies/config/design_config.hpp): its factors are
// the last axes of the Study (after the [sweep]'s), each with one value per design point, and
// cell = sweep_cell · points + design point.
struct StudyDesign {
  std::string method;               // "sobol", "saltelli", "lhs", "random", "morris"
  std::int64_t samples = 0;         // N
  std::uint64_t seed = 0;
  bool scramble = false;
  int levels = 0;                   // morris only, else 0
  std::int64_t points = 1;          // P: design points per sweep cell
  std::size_t first_factor = 0;     // index of its first factor in Study::axes
};

// The metric a precision study ([study.precision]) makes precise per cell. Its value per cell is
// computed by `hmco summarize`'s own code (analysis/summary/within_share.hpp).
enum class PrecisionMetric { kShareWithin };  // share of the kept runs within the optimum's band
inline constexpr EnumName<PrecisionMetric> kPrecisionMetricNames[] = {{PrecisionMetric::kShareWithin, "share_within"}};
constexpr std::span<const EnumName<PrecisionMetric>> enum_names(PrecisionMetric) { return kPrecisionMetricNames; }

// Confidence of the interval whose half-width a precision study drives below its target.
inline constexpr double kPrecisionConfidence = 0.95;

struct Study {
  std::string name = "study";
  std::string description;          // free text of the study file (study.description)
  std::uint64_t seed = 1;
  Streams streams = Streams::kIndependent;
  int replicates = 1;               // runs per cell; with [study.precision] max_replicates, the stride of the runs
  // [study.precision] (DESIGN.md, analysis/results/FORMAT.md §4.4): each cell gets batches of
  // `precision_batch` replicates until the 95 % CI of the metric has half-width ≤ the target or it
  // has precision_max_replicates. Absent: precision_max_replicates = 0. The run of (cell, replicate)
  // is the run a fixed study with replicates = max_replicates has at the same index, bit for bit.
  PrecisionMetric precision_metric = PrecisionMetric::kShareWithin;
  double precision_half_width = 0.05;
  std::int64_t precision_max_replicates = 0;
  std::int64_t precision_batch = 20;
  bool precise() const { return precision_max_replicates > 0; }
  std::vector<SweepAxis> axes;      // cells are their cartesian product, first axis slowest, and
                                    // the design's factors last (moving together, fastest)
  std::optional<StudyDesign> design;
  std::vector<std::vector<int>> cell_index;  // per cell: index into each axis' values
  std::vector<CellOptions> cells;   // one resolved configuration per cell
  std::string resolved_toml;        // the full resolved config, stored in the result file
  // The scenario outputs of a study whose scenario is not registered in this process (a plugin's
  // file read without the plugin, studies/cli/stored_study.cpp): the file's own description, which
  // study_output_columns returns in place of the registration's (engine/scenarios/run_output.hpp).
  std::optional<std::vector<OutputColumn>> unregistered_outputs;

  // Runs of a fixed study; the most runs (cells × max_replicates, the run indices) of a precision study.
  std::int64_t num_runs() const { return static_cast<std::int64_t>(cells.size()) * replicates; }
  RunSpec run_spec(std::int64_t run) const;
  // Sizes of the result dimensions (shared by all cells).
  int num_params() const;
  int num_agents() const;
  int max_trace_rows() const;       // `update` dimension: 0 (initial policy) .. max updates
  std::int64_t max_episode_rows() const;  // `episode` dimension when episodes are recorded
  std::vector<std::string> param_names() const;  // "agent.param"
  std::vector<std::string> param_units() const;
  std::vector<std::string> agent_names() const;
};

// The description of the study-level keys ([study]; engine/fields.hpp, engine/option_fields.cpp).
const FieldList<Study>& study_fields();

// The result of one run. Traces are row-major (row = update index, 0 = initial policy), `rows`
// rows are filled; the writer pads the rest with NaN. Shapes in the comments.
struct RunRecord {
  RunSpec spec;
  Status status = Status::kPending;
  std::int32_t n_updates = 0;       // policy updates applied (rows − 1)
  std::int64_t n_episodes = 0;      // episodes simulated (all loops, skipped ones included)
  std::int64_t n_steps = 0;         // environment steps simulated
  std::int32_t n_skipped = 0;       // loops discarded (update_on_nmax = false)
  int rows = 0;
  std::vector<double> theta;        // (rows × P) parameters after each update [engine units]
  std::vector<double> grad;         // (rows × P) gradient that produced the update; row 0 NaN
  std::vector<double> return_mean;  // (rows) mean return G of that loop; row 0 NaN
  std::vector<std::int32_t> loop_episodes;  // (rows) episodes in that loop; row 0 = 0
  std::vector<double> sigma;        // (rows × A) exploration variance after each update
  std::vector<double> episode_returns;  // (n_episodes) when record.episodes = true
  std::vector<double> theta_final;  // (P) last finite θ
  // The scenario's declared outputs that the study's file holds (study_run_outputs,
  // engine/scenarios/run_output.hpp), in that order: (rows) for a per-update output, (1) for a
  // per-run one; empty where the run's cell lacks the output (the file then holds NaN).
  std::vector<std::vector<double>> outputs;
};

}  // namespace hmco
