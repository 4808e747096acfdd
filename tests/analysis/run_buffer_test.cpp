// The result writer's buffer of runs on its own (run_buffer.hpp): built without HDF5 (this target
// has neither its headers nor its library), so the policy of when runs go out is tested apart from
// the file they go into.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "analysis/results/run_buffer.hpp"

namespace hmco::results {
namespace {

RunRecord record(std::int64_t run) {
  RunRecord r;
  r.spec.run = run;
  r.n_steps = 1000 + run;  // travels with the record
  return r;
}

// Every stretch a sink was handed: its first run and its runs, checked to be consecutive.
struct Stretches {
  std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>> seen;
  RunBuffer::StretchSink sink() {
    return [this](std::int64_t first, const std::vector<const RunRecord*>& records) {
      std::vector<std::int64_t> runs;
      for (const RunRecord* r : records) {
        EXPECT_EQ(r->n_steps, 1000 + r->spec.run);
        runs.push_back(r->spec.run);
      }
      for (std::size_t i = 0; i < runs.size(); ++i) EXPECT_EQ(runs[i], first + static_cast<std::int64_t>(i));
      seen.emplace_back(first, runs);
    };
  }
};
using Seen = std::vector<std::pair<std::int64_t, std::vector<std::int64_t>>>;

TEST(RunBuffer, InOrderRunsGoOutOneWholeBlockAtATime) {
  RunBuffer buffer(10, 4);
  Stretches out;
  for (std::int64_t run = 0; run < 10; ++run) {
    buffer.add(record(run), out.sink());
    const std::size_t blocks = run < 3 ? 0 : run < 7 ? 1 : run < 9 ? 2 : 3;
    EXPECT_EQ(out.seen.size(), blocks) << "after run " << run;
  }
  EXPECT_EQ(out.seen, (Seen{{0, {0, 1, 2, 3}}, {4, {4, 5, 6, 7}}, {8, {8, 9}}}));  // the last block is short
  EXPECT_EQ(buffer.received_count(), 10);
  EXPECT_EQ(buffer.missing_count(), 0);
  EXPECT_EQ(buffer.first_missing(), 10);
}

TEST(RunBuffer, OutOfOrderRunsWaitForTheirBlockAndGoOutInRunOrder) {
  RunBuffer buffer(8, 4);
  Stretches out;
  for (std::int64_t run : {6, 2, 0, 5, 3, 4}) buffer.add(record(run), out.sink());
  EXPECT_TRUE(out.seen.empty());
  buffer.add(record(1), out.sink());
  EXPECT_EQ(out.seen, (Seen{{0, {0, 1, 2, 3}}}));
  buffer.add(record(7), out.sink());
  EXPECT_EQ(out.seen, (Seen{{0, {0, 1, 2, 3}}, {4, {4, 5, 6, 7}}}));
}

TEST(RunBuffer, AShardsBlockIsCompleteWithTheRunsTheShardHolds) {
  RunBuffer buffer(10, 4);
  ASSERT_EQ(buffer.range_problem(5, 10), "");
  buffer.expect_runs(5, 10);
  Stretches out;
  for (std::int64_t run : {5, 6, 7}) buffer.add(record(run), out.sink());
  EXPECT_EQ(out.seen, (Seen{{5, {5, 6, 7}}}));  // run 4 belongs to another shard
  EXPECT_EQ(buffer.missing_count(), 2);
  EXPECT_EQ(buffer.first_missing(), 8);
}

TEST(RunBuffer, DrainHandsOutEveryKeptRunInStretchesEndingAtGaps) {
  RunBuffer buffer(10, 4);
  Stretches out;
  for (std::int64_t run : {0, 2, 3, 9}) buffer.add(record(run), out.sink());
  EXPECT_TRUE(out.seen.empty());
  buffer.drain(out.sink());
  EXPECT_EQ(out.seen, (Seen{{0, {0}}, {2, {2, 3}}, {9, {9}}}));
  out.seen.clear();
  buffer.drain(out.sink());  // nothing kept any more
  EXPECT_TRUE(out.seen.empty());
  EXPECT_EQ(buffer.missing_count(), 6);
  EXPECT_EQ(buffer.first_missing(), 1);
}

TEST(RunBuffer, NamesRunsOutsideTheFileAndRunsGivenTwice) {
  RunBuffer buffer(10, 4);
  buffer.expect_runs(2, 6);
  EXPECT_EQ(buffer.problem(1), "run 1: outside the runs [2, 6) this file holds");
  EXPECT_EQ(buffer.problem(6), "run 6: outside the runs [2, 6) this file holds");
  EXPECT_EQ(buffer.problem(-1), "run -1: outside the runs [2, 6) this file holds");
  EXPECT_EQ(buffer.problem(2), "");
  Stretches out;
  buffer.add(record(2), out.sink());
  EXPECT_EQ(buffer.problem(2), "run 2: written twice");
  EXPECT_TRUE(buffer.received(2));
  EXPECT_FALSE(buffer.received(3));
  EXPECT_FALSE(buffer.received(10));
}

TEST(RunBuffer, TheRangeIsSetBeforeAnyRunAndLiesInTheStudy) {
  RunBuffer buffer(10, 4);
  EXPECT_EQ(buffer.range_problem(0, 10), "");
  EXPECT_EQ(buffer.range_problem(4, 4), "");
  EXPECT_NE(buffer.range_problem(-1, 4), "");
  EXPECT_NE(buffer.range_problem(5, 4), "");
  EXPECT_EQ(buffer.range_problem(0, 11), "[0, 11) must lie in [0, 10] and come before any write");
  Stretches out;
  buffer.add(record(0), out.sink());
  EXPECT_NE(buffer.range_problem(0, 10), "");
}

TEST(RunBuffer, ARunCountsAsReceivedWhenItsBlockFailsToGoOut) {
  RunBuffer buffer(4, 2);
  const RunBuffer::StretchSink failing = [](std::int64_t, const std::vector<const RunRecord*>&) {
    throw std::runtime_error("disk full");
  };
  Stretches out;
  buffer.add(record(0), out.sink());
  EXPECT_THROW(buffer.add(record(1), failing), std::runtime_error);
  EXPECT_TRUE(buffer.received(1));
  EXPECT_EQ(buffer.received_count(), 2);
  EXPECT_EQ(buffer.problem(1), "run 1: written twice");
}

}  // namespace
}  // namespace hmco::results
