// record_problem() checks every per-run row column of analysis/results/run_columns.hpp from the
// column's schema dimensions, and every scenario output from the study's declared list: each case
// below iterates those lists, so a column or output added there is checked here without a new line.
#include "analysis/results/record_check.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "analysis/results/run_columns.hpp"
#include "tests/analysis/sample_results.hpp"

namespace hmco::results {
namespace {

using ::testing::HasSubstr;

// Run 3 of the sample study (4 of 5 trace rows, cell 1): both sample outputs, zeta per update and
// level_final per run.
RunRecord full_record(const Study& study) {
  RunRecord r = testing::sample_record(study, 3);
  EXPECT_EQ(r.outputs.size(), 2u);
  for (const std::vector<double>& o : r.outputs) EXPECT_FALSE(o.empty());
  return r;
}

template <class Visit>
void for_each_row(Visit&& visit) {
  const auto scalar = [](const auto&) {};
  for_each_run_column(scalar, visit);
}

template <class T>
T padding() {
  if constexpr (std::is_floating_point_v<T>) return std::numeric_limits<T>::quiet_NaN();
  else return T{-1};
}

// The schema's per-run variables with inner dimensions that satisfy `pred`: the columns above must
// visit every one of them.
template <class Pred>
int schema_rows(Pred pred) {
  int n = 0;
  for (const RunVariable& v : kRunVariables) n += v.rank >= 2 && pred(v);
  return n;
}

TEST(RecordCheck, AcceptsTheSampleRecordWithItsOutputs) {
  const Study study = testing::sample_study();
  EXPECT_EQ(record_problem(full_record(study), record_shape(study)), "");
}

TEST(RecordCheck, NamesEveryRowColumnOfTheWrongSize) {
  const Study study = testing::sample_study();
  const RecordShape shape = record_shape(study);
  int checked = 0;
  for_each_row([&]<class T>(const RowColumn<T>& c) {
    const std::string name(run_variable(c.id).name);
    RunRecord r = full_record(study);
    std::vector<T>& row = c.field(r);
    if (c.id == RunVar::kEpisodeReturn) row.assign(static_cast<std::size_t>(shape.episodes) + 1, T{1});  // a bound
    else row.pop_back();
    const std::string problem = record_problem(r, shape);
    EXPECT_THAT(problem, HasSubstr(name)) << name;
    EXPECT_THAT(problem, HasSubstr("run 3: ")) << name;
    RunRecord empty = full_record(study);
    c.field(empty).clear();
    EXPECT_EQ(record_problem(empty, shape).empty(), c.may_be_empty) << name;
    ++checked;
  });
  EXPECT_EQ(checked, schema_rows([](const RunVariable&) { return true; }));
}

TEST(RecordCheck, RefusesAValueAfterTheLastUpdateInEveryTrace) {
  const Study study = testing::sample_study();
  const RecordShape shape = record_shape(study);
  // A record read back from a file: every trace padded to the file's rows.
  RunRecord padded = full_record(study);
  const int used = padded.rows;
  padded.rows = static_cast<int>(shape.updates);
  for_each_row([&]<class T>(const RowColumn<T>& c) {
    if (!is_trace(c.id)) return;
    std::vector<T>& row = c.field(padded);
    row.resize(row.size() / static_cast<std::size_t>(used) * static_cast<std::size_t>(padded.rows), padding<T>());
  });
  for (std::size_t o = 0; o < shape.outputs.size(); ++o)
    if (shape.outputs[o].per_update) padded.outputs[o].resize(static_cast<std::size_t>(padded.rows), padding<double>());
  ASSERT_EQ(record_problem(padded, shape), "");
  int traces = 0;
  for_each_row([&]<class T>(const RowColumn<T>& c) {
    if (!is_trace(c.id)) return;
    RunRecord r = padded;
    c.field(r).back() = T{1};
    EXPECT_THAT(record_problem(r, shape), HasSubstr("after update n_updates = 3")) << run_variable(c.id).name;
    ++traces;
  });
  EXPECT_EQ(traces, schema_rows([](const RunVariable& v) { return is_trace(v.id); }));
}

TEST(RecordCheck, NamesEveryScenarioOutputOfTheWrongSizeAndAcceptsAnEmptyOne) {
  const Study study = testing::sample_study();
  const RecordShape shape = record_shape(study);
  ASSERT_EQ(shape.outputs.size(), 2u);
  for (std::size_t o = 0; o < shape.outputs.size(); ++o) {
    const std::string& name = shape.outputs[o].name;
    for (const int change : {-1, +1}) {
      RunRecord r = full_record(study);
      if (change < 0) r.outputs[o].pop_back();
      else r.outputs[o].push_back(1.0);
      if (r.outputs[o].empty()) continue;  // a per-run output popped to none: the run lacks it, allowed
      const std::string problem = record_problem(r, shape);
      EXPECT_THAT(problem, HasSubstr(name)) << name << " " << change;
      EXPECT_THAT(problem, HasSubstr("run 3: ")) << name;
    }
    RunRecord empty = full_record(study);
    empty.outputs[o].clear();  // the run's cell lacks the output: NaN in the file
    EXPECT_EQ(record_problem(empty, shape), "") << name;
  }
  RunRecord fewer = full_record(study);
  fewer.outputs.pop_back();
  EXPECT_THAT(record_problem(fewer, shape), HasSubstr("1 scenario outputs, the study 2"));
}

TEST(RecordCheck, RefusesAValueAfterTheLastUpdateInAPerUpdateOutput) {
  const Study study = testing::sample_study();
  const RecordShape shape = record_shape(study);
  RunRecord padded = full_record(study);
  padded.rows = static_cast<int>(shape.updates);
  for_each_row([&]<class T>(const RowColumn<T>& c) {
    if (!is_trace(c.id)) return;
    std::vector<T>& row = c.field(padded);
    row.resize(row.size() / 4 * static_cast<std::size_t>(padded.rows), padding<T>());
  });
  for (std::size_t o = 0; o < shape.outputs.size(); ++o)
    if (shape.outputs[o].per_update) padded.outputs[o].resize(static_cast<std::size_t>(padded.rows), padding<double>());
  ASSERT_EQ(record_problem(padded, shape), "");
  int traces = 0;
  for (std::size_t o = 0; o < shape.outputs.size(); ++o) {
    if (!shape.outputs[o].per_update) continue;
    RunRecord r = padded;
    r.outputs[o].back() = 1.0;
    EXPECT_THAT(record_problem(r, shape), HasSubstr("after update n_updates = 3")) << shape.outputs[o].name;
    ++traces;
  }
  EXPECT_EQ(traces, 1);
}

}  // namespace
}  // namespace hmco::results
