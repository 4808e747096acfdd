// The run journal's size bound (max_run_payload) is summed from the per-run columns of
// analysis/results/run_columns.hpp: a record with every row at its file length and an adapting
// human's trailer is exactly that long, and decodes; the bound is never below a real record.
#include <gtest/gtest.h>

#include "analysis/results/record_check.hpp"
#include "analysis/results/run_journal.hpp"
#include "tests/analysis/sample_results.hpp"

namespace hmco::results {
namespace {

TEST(RunJournalSize, ALargestRecordIsExactlyTheBound) {
  const Study study = testing::sample_study();
  const RecordShape shape = record_shape(study);
  RunRecord r = testing::sample_record(study, 4);  // all trace rows
  ASSERT_EQ(r.rows, shape.updates);
  r.zeta.assign(static_cast<std::size_t>(r.rows), 0.5);
  r.episode_returns.assign(static_cast<std::size_t>(shape.episodes), 1.0);
  ASSERT_EQ(record_problem(r, shape), "");
  const std::size_t fixed_human = encode_run_record(r).size();
  r.human_kp.assign(static_cast<std::size_t>(r.rows), 40.0);
  r.human_kp_final = 40.0;
  const std::vector<unsigned char> bytes = encode_run_record(r);
  EXPECT_EQ(bytes.size(), max_run_payload(shape));
  EXPECT_EQ(bytes.size() - fixed_human, 8 + 8 * r.human_kp.size() + 8);  // u64 count, the rows, the final value
  const RunRecord back = decode_run_record(bytes.data(), bytes.size(), shape, "test");
  EXPECT_EQ(back.human_kp, r.human_kp);
  EXPECT_EQ(back.zeta, r.zeta);
}

TEST(RunJournalSize, EverySampleRecordFitsTheBound) {
  const Study study = testing::sample_study();
  const RecordShape shape = record_shape(study);
  for (std::int64_t run = 0; run < study.num_runs(); ++run)
    EXPECT_LT(encode_run_record(testing::sample_record(study, run)).size(), max_run_payload(shape)) << run;
}

}  // namespace
}  // namespace hmco::results
