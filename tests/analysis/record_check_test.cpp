// record_problem() checks every per-run row column of analysis/results/run_columns.hpp, the adapting
// human's included, from the column's schema dimensions: each case below iterates the column list,
// so a column added there is checked here without a new line.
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

// Run 3 of the sample study (4 of 5 trace rows, ζ recorded) with an adapting human's trace.
RunRecord full_record(const Study& study) {
  RunRecord r = testing::sample_record(study, 3);
  for (int u = 0; u < r.rows; ++u) r.human_kp.push_back(30.0 + u);
  r.human_kp_final = r.human_kp.back();
  return r;
}

template <class Visit>
void for_each_row(Visit&& visit) {
  const auto scalar = [](const auto&) {};
  for_each_run_column(scalar, visit);
  for_each_human_column(scalar, visit);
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
  for (const auto* table : {kRunVariables.data(), kHumanRunVariables.data()}) {
    const std::size_t size = table == kRunVariables.data() ? kRunVariables.size() : kHumanRunVariables.size();
    for (std::size_t i = 0; i < size; ++i) n += table[i].rank >= 2 && pred(table[i]);
  }
  return n;
}

TEST(RecordCheck, AcceptsTheSampleRecordWithAnAdaptingHuman) {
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

}  // namespace
}  // namespace hmco::results
