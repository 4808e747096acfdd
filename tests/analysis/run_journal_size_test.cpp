// The run journal's size bound (max_run_payload) is summed from the per-run columns of
// analysis/results/run_columns.hpp and the study's scenario outputs: a record with every row and
// every output at its file length is exactly that long, and decodes; the bound is never below a
// real record.
#include <gtest/gtest.h>

#include "analysis/results/record_check.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/run_journal.hpp"
#include "tests/analysis/sample_results.hpp"

namespace hmco::results {
namespace {

TEST(RunJournalSize, ALargestRecordIsExactlyTheBound) {
  const Study study = testing::sample_study();
  const RecordShape shape = record_shape(study);
  RunRecord r = testing::sample_record(study, 4);  // all trace rows
  ASSERT_EQ(r.rows, shape.updates);
  ASSERT_EQ(shape.outputs.size(), 2u);  // zeta (update), level_final (run)
  r.outputs[0].assign(static_cast<std::size_t>(r.rows), 0.5);
  r.outputs[1].clear();
  r.episode_returns.assign(static_cast<std::size_t>(shape.episodes), 1.0);
  ASSERT_EQ(record_problem(r, shape), "");
  const std::size_t without_final = encode_run_record(r).size();
  r.outputs[1] = {40.0};
  const std::vector<unsigned char> bytes = encode_run_record(r);
  EXPECT_EQ(bytes.size(), max_run_payload(shape));
  EXPECT_EQ(bytes.size() - without_final, 8u);  // the per-run output's value (its count is there either way)
  const RunRecord back = decode_run_record(bytes.data(), bytes.size(), shape, "test");
  EXPECT_EQ(back.outputs, r.outputs);
  // A shape without outputs has a bound 2 × 8 + 8 × rows smaller: the bound counts every output.
  RecordShape bare = shape;
  bare.outputs.clear();
  EXPECT_EQ(max_run_payload(shape) - max_run_payload(bare), 8 + 8 * static_cast<std::uint64_t>(shape.updates) + 8 + 8);
  // An output longer than the shape allows is refused before anything is allocated for it.
  RunRecord longer = r;
  longer.outputs[1] = {1.0, 2.0};
  const std::vector<unsigned char> bad = encode_run_record(longer);
  EXPECT_THROW(decode_run_record(bad.data(), bad.size(), shape, "test"), FormatError);
}

TEST(RunJournalSize, EverySampleRecordFitsTheBound) {
  const Study study = testing::sample_study();
  const RecordShape shape = record_shape(study);
  for (std::int64_t run = 0; run < study.num_runs(); ++run)
    EXPECT_LT(encode_run_record(testing::sample_record(study, run)).size(), max_run_payload(shape)) << run;
}

}  // namespace
}  // namespace hmco::results
