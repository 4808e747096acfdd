#pragma once
// Every per-run variable of the result file, listed once: the schema row it is stored as
// (schema.hpp kRunVariables), the RunRecord field it comes from, and the ResultFile field it is read
// into. The writer (RunRecord → file), the reader (file → ResultFile, and ResultFile → RunRecord for
// the value checks) and the record reader of merge (file → RunRecord) all iterate this one list, so a
// new per-run variable of the core is: its schema row, its RunRecord field, its ResultFile field, one
// line here, and hmco/io.py. A scenario's own per-run values are not listed here: it declares them
// (engine/scenarios/run_output.hpp) and they travel as RunRecord::outputs.
//
// A column is a per-run scalar (one value per run) or a per-run row (the run's values along the
// variable's other dimensions, row-major; traces are (update × ·), padded after the run's rows).
#include <cstdint>
#include <vector>

#include "analysis/results/result_reader.hpp"
#include "analysis/results/schema.hpp"
#include "engine/study.hpp"

namespace hmco::results {

template <class T>
struct ScalarColumn {
  RunVar id;
  T& (*field)(RunRecord&);             // the run's value
  std::vector<T> ResultFile::*file;    // (runs)
};

template <class T>
struct RowColumn {
  RunVar id;
  std::vector<T>& (*field)(RunRecord&);  // the run's row, possibly shorter than the file's (padded)
  std::vector<T> ResultFile::*file;      // (runs × row length)
  bool may_be_empty = true;              // false: every finished run has this row (record_check.cpp)
};

// Calls scalar(column) for every ScalarColumn and row(column) for every RowColumn, in schema order.
template <class Scalar, class Row>
void for_each_run_column(Scalar&& scalar, Row&& row) {
  scalar(ScalarColumn<std::int32_t>{RunVar::kCell, [](RunRecord& r) -> std::int32_t& { return r.spec.cell; },
                                    &ResultFile::cell});
  scalar(ScalarColumn<std::int32_t>{RunVar::kReplicate,
                                    [](RunRecord& r) -> std::int32_t& { return r.spec.replicate; },
                                    &ResultFile::replicate});
  scalar(ScalarColumn<Status>{RunVar::kStatus, [](RunRecord& r) -> Status& { return r.status; }, &ResultFile::status});
  scalar(ScalarColumn<std::int32_t>{RunVar::kNUpdates, [](RunRecord& r) -> std::int32_t& { return r.n_updates; },
                                    &ResultFile::n_updates});
  scalar(ScalarColumn<std::int64_t>{RunVar::kNEpisodes, [](RunRecord& r) -> std::int64_t& { return r.n_episodes; },
                                    &ResultFile::n_episodes});
  scalar(ScalarColumn<std::int64_t>{RunVar::kNSteps, [](RunRecord& r) -> std::int64_t& { return r.n_steps; },
                                    &ResultFile::n_steps});
  scalar(ScalarColumn<std::int32_t>{RunVar::kNSkippedLoops, [](RunRecord& r) -> std::int32_t& { return r.n_skipped; },
                                    &ResultFile::n_skipped_loops});
  row(RowColumn<double>{RunVar::kThetaFinal, [](RunRecord& r) -> std::vector<double>& { return r.theta_final; },
                        &ResultFile::theta_final, false});
  row(RowColumn<double>{RunVar::kTheta, [](RunRecord& r) -> std::vector<double>& { return r.theta; },
                        &ResultFile::theta, false});
  row(RowColumn<double>{RunVar::kGrad, [](RunRecord& r) -> std::vector<double>& { return r.grad; },
                        &ResultFile::grad});
  row(RowColumn<double>{RunVar::kReturnMean, [](RunRecord& r) -> std::vector<double>& { return r.return_mean; },
                        &ResultFile::return_mean});
  row(RowColumn<std::int32_t>{RunVar::kNLoopEpisodes,
                              [](RunRecord& r) -> std::vector<std::int32_t>& { return r.loop_episodes; },
                              &ResultFile::n_loop_episodes});
  row(RowColumn<double>{RunVar::kSigma, [](RunRecord& r) -> std::vector<double>& { return r.sigma; },
                        &ResultFile::sigma});
  row(RowColumn<double>{RunVar::kEpisodeReturn,
                        [](RunRecord& r) -> std::vector<double>& { return r.episode_returns; },
                        &ResultFile::episode_return});
}

// The scenario outputs (engine/scenarios/run_output.hpp) follow these columns: their list is the
// file's (ResultFile::outputs) or the study's (study_output_columns), each one float64, its record
// row RunRecord::outputs[i] of (rows) values per update or (1) per run, or empty (stored as NaN).
// record_length says how long a full row is.
inline std::size_t output_length(const OutputColumn& c, std::size_t rows) { return c.per_update ? rows : 1; }

// What a reader may skip: the traces (dimension `update`) and the optional episode returns.
inline bool is_trace(RunVar id) {
  const RunVariable& v = run_variable(id);
  return v.rank >= 2 && v.dims[1] == Dim::kUpdate;
}
inline bool is_episodes(RunVar id) { return id == RunVar::kEpisodeReturn; }

}  // namespace hmco::results
