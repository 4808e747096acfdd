// The schema's chunk policy and reserved names.
#include <gtest/gtest.h>

#include "analysis/results/reserved_names.hpp"
#include "analysis/results/run_columns.hpp"
#include "analysis/results/schema.hpp"

namespace hmco::results {
namespace {

std::uint64_t chunk_bytes(const std::vector<std::uint64_t>& chunk, std::size_t element) {
  std::uint64_t b = element;
  for (std::uint64_t c : chunk) b *= c;
  return b;
}

TEST(Schema, ChunkTakesWholeRunsUpToTheRunCap) {
  EXPECT_EQ(chunk_shape({1000, 101, 2}, 8), (std::vector<std::uint64_t>{64, 101, 2}));
  EXPECT_EQ(chunk_shape({10, 101, 2}, 8), (std::vector<std::uint64_t>{10, 101, 2}));
  EXPECT_EQ(chunk_shape({1000}, 1), (std::vector<std::uint64_t>{64}));
}

TEST(Schema, ChunkBytesAreCappedByFewerRuns) {
  const std::vector<std::uint64_t> c = chunk_shape({1000, 1001, 50}, 8);  // 400 kB per run
  EXPECT_EQ(c, (std::vector<std::uint64_t>{2, 1001, 50}));
  EXPECT_LE(chunk_bytes(c, 8), static_cast<std::uint64_t>(kChunkBytes));
}

TEST(Schema, RunLargerThanAChunkIsSplitAlongItsNextDimension) {
  const std::vector<std::uint64_t> c = chunk_shape({100, 1000000}, 8);  // 8 MB per run
  EXPECT_EQ(c[0], 1u);
  EXPECT_EQ(c[1], static_cast<std::uint64_t>(kChunkBytes) / 8);
}

// constexpr: the config layer uses the list without linking hmco_results.
static_assert(is_reserved_name("theta") && !is_reserved_name("twist_deg"));

TEST(Schema, ReservedNames) {
  EXPECT_TRUE(is_reserved_name("theta"));
  EXPECT_TRUE(is_reserved_name("run"));
  EXPECT_TRUE(is_reserved_name("cell"));
  EXPECT_TRUE(is_reserved_name("param_name"));
  EXPECT_FALSE(is_reserved_name("twist_deg"));
  EXPECT_EQ(run_variable(RunVar::kCell).h5_name, "_nc4_non_coord_cell");
  EXPECT_EQ(run_variable(RunVar::kEpisodeReturn).name, "episode_return");
  EXPECT_TRUE(is_reserved_name("_nc4_non_coord_twist_deg"));
}

// The list is the schema's own tables: every dimension, per-run variable (both names) and string variable.
TEST(Schema, EverySchemaNameIsReserved) {
  for (int d = 0; d < kNumDims; ++d) EXPECT_TRUE(is_reserved_name(dim_name(static_cast<Dim>(d)))) << d;
  for (const RunVariable& v : kRunVariables) {
    EXPECT_TRUE(is_reserved_name(v.name)) << v.name;
    EXPECT_TRUE(is_reserved_name(v.h5_name)) << v.h5_name;
  }
  for (std::string_view s : {kParamName, kParamUnits, kAgentName}) EXPECT_TRUE(is_reserved_name(s)) << s;
  for (std::string_view name : kReservedNames) EXPECT_FALSE(name.empty());
}

// The column list (run_columns.hpp) that writer, reader and merge share names every per-run
// variable of the schema exactly once, in schema order.
TEST(Schema, EveryPerRunVariableHasExactlyOneColumn) {
  std::vector<RunVar> seen;
  for_each_run_column([&](const auto& c) { seen.push_back(c.id); }, [&](const auto& c) { seen.push_back(c.id); });
  ASSERT_EQ(seen.size(), kRunVariables.size());
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], kRunVariables[i].id) << kRunVariables[i].name;
}

}  // namespace
}  // namespace hmco::results
