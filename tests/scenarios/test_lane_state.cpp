// A scenario's per-lane state is one table (engine/scenarios/lane_state.hpp): the table itself
// (sizes, initial values, alignment, the counts it gives), and, for every registered scenario —
// the built-ins, the bandit and the reach example linked in — at several option settings and lane
// counts, that the registration's memory() is the table the scenario allocates, and that
// `hmco plan`'s bound of it (scenario_memory_bound, studies/cli/resource_bounds.cpp) holds the heap
// the scenario really takes after every lane has started a run and stepped.
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "engine/lanes.hpp"
#include "engine/scenarios/lane_state.hpp"
#include "engine/scenarios/registry.hpp"
#include "studies/cli/resource_bounds.hpp"
#include "studies/config/study_loader.hpp"
#include "tests/scenarios/counting_heap.hpp"
#include "tests/test_paths.hpp"

namespace hmco {
namespace {

using i64 = std::int64_t;

struct Sample {
  explicit Sample(int per_lane) : per_lane(per_lane) {}
  const int per_lane;
  LaneState table;
  LaneArray<double> x{table, "x"};
  LaneArray<std::uint8_t> flag{table, "flag", 1, 1};
  LaneArray<int> rows{table, "rows", per_lane, -3};
  LaneArray<double> unused{table, "unused", 0};
  LaneArray<double> packed{table, "packed", 2, 0.5, 8};
};

TEST(LaneState, AllocatesEachDeclaredArrayWithItsSizeAndInitialValue) {
  Sample s(3);
  EXPECT_EQ(s.x.data(), nullptr);  // nothing before allocate
  s.table.allocate(5);
  ASSERT_EQ(s.table.arrays().size(), 5u);
  EXPECT_EQ(s.table.arrays()[2]->name(), "rows");
  EXPECT_EQ(s.x.size(), 5);
  EXPECT_EQ(s.rows.size(), 15);
  EXPECT_EQ(s.unused.size(), 0);
  EXPECT_EQ(s.unused.data(), nullptr);  // 0 per lane: not allocated
  EXPECT_EQ(s.packed.size(), 16);       // 5 lanes rounded up to 8, 2 each
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(s.x[i], 0.0);
    EXPECT_EQ(s.flag[i], 1);
  }
  for (int i = 0; i < 15; ++i) EXPECT_EQ(s.rows[i], -3);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(s.packed[i], 0.5);
  EXPECT_EQ(s.rows.row(2), s.rows.data() + 6);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(s.x.data()) % 64, 0u);  // on a cache line
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(s.rows.data()) % 64, 0u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(s.flag.data()) % 64, 0u);
  const double* before = s.x.data();
  s.table.allocate(9);  // once: the kernels' pointers never move
  EXPECT_EQ(s.x.data(), before);
  EXPECT_EQ(s.x.size(), 5);
}

TEST(LaneState, CountsExactlyWhatItAllocates) {
  Sample s(4);
  const std::vector<LaneAllocation> m = s.table.memory();
  ASSERT_EQ(m.size(), 4u);  // `unused` allocates nothing and is not counted
  EXPECT_EQ(m[0].lane_bytes, 8);
  EXPECT_EQ(m[1].lane_bytes, 1);
  EXPECT_EQ(m[2].lane_bytes, 16);
  EXPECT_EQ(m[3].lane_bytes, 16);
  EXPECT_EQ(m[3].block_bytes, 7 * 16);  // up to 7 more lanes of a layout in chunks of 8
  for (int lanes : {1, 5, 8, 64, 65}) {
    EXPECT_EQ(s.table.bytes(lanes), 8 * lanes + lanes + 16 * lanes + 16 * ((lanes + 7) / 8 * 8)) << lanes;
  }
  s.table.allocate(5);
  EXPECT_EQ(s.table.allocated_bytes(), s.table.bytes(5));
}

// ---- every registered scenario ----

struct Case {
  std::string file;                    // a study file under the source tree
  std::vector<std::string> overrides;  // key=value, as hmco run's --set
};

std::vector<Case> cases() {
  const std::string joystick = "studies/thesis/joystick_beta50.toml";
  return {
      {joystick, {}},                                                  // rotation
      {joystick, {"agents.machine.policy=\"rbf\"", "agents.machine.rbf_grid=6"}},  // dense rbf
      {joystick, {"agents.machine.policy=\"rbf\"", "agents.machine.rbf_grid=12",
                  "agents.machine.rbf_support=2"}},                  // compact rbf
      {joystick, {"agents.machine.policy=\"rbf\"", "agents.machine.rbf_grid=6",
                  "agents.machine.rbf_features=\"recurrence\""}},  // rbf, recurrence features (their scratch rows)
      {"studies/beyond/joystick_adapting_human.toml", {}},
      {"studies/thesis/seesaw_human.toml", {}},                        // one agent
      {"studies/thesis/seesaw_duo.toml", {}},                          // two agents
      {"tests/plugins/data/bandit.toml", {}},
      {"examples/scenarios/reach/reach.toml", {}},
  };
}

std::string describe(const Case& c, int lanes) {
  std::string s = c.file;
  for (const std::string& o : c.overrides) s += " " + o;
  return s + ", " + std::to_string(lanes) + " lanes";
}

// The bytes the declaration says, without malloc overheads.
i64 declared_bytes(const ScenarioMemory& m, i64 lanes) {
  i64 b = m.block_bytes;
  for (i64 x : m.block_allocations) b += x;
  for (const LaneAllocation& a : m.lane_arrays) b += lanes * a.lane_bytes + a.block_bytes;
  return b;
}

TEST(LaneState, EveryRegisteredScenarioAllocatesWhatItsRegistrationCounts) {
  std::set<std::string> covered;
  for (const Case& c : cases()) {
    const Study study = config::load_study_file(std::string(test::source_dir()) + "/" + c.file, c.overrides);
    const CellOptions& first = study.cells.front();
    const ScenarioRegistration* r = find_scenario(first.scenario);
    ASSERT_NE(r, nullptr);
    covered.insert(std::string(r->name));
    const ScenarioMemory m = r->memory(first);
    for (int lanes : {1, 64}) {
      SCOPED_TRACE(describe(c, lanes));
      Lanes block = make_lanes(study, lanes);
      const i64 before = test::counted_heap_bytes();
      i64 used = -1, table_bytes = 0;
      for (AgentLanes& a : block.agents) a.sigma_sqrt.setOnes();
      {
        const std::unique_ptr<Scenario> s = r->make(&block);
        // Every lane takes a run (lazily allocated state would appear now), steps and ends an episode.
        for (int l = 0; l < lanes; ++l) {
          block.cell[l] = &study.cells[static_cast<std::size_t>(l) % study.cells.size()];
          block.stream_id[l] = static_cast<std::uint64_t>(l);
          s->start_run(l);
        }
        for (int k = 0; k < 3; ++k) {
          s->step(0, lanes);
          block.run_steps += std::uint64_t{1};
          block.episode_steps += 1;
        }
        for (int l = 0; l < lanes; ++l) {
          s->end_episode(l);
          s->start_episode(l);
        }
        if (before >= 0) used = test::counted_heap_bytes() - before;

        // The table the scenario allocated is the one its registration counts (first, in order).
        const LaneState* table = s->lane_state();
        ASSERT_NE(table, nullptr) << r->name << " keeps no LaneState";
        const std::vector<LaneAllocation> own = table->memory();
        ASSERT_LE(own.size(), m.lane_arrays.size());
        for (std::size_t i = 0; i < own.size(); ++i) {
          EXPECT_EQ(own[i].lane_bytes, m.lane_arrays[i].lane_bytes) << table->arrays()[i]->name();
          EXPECT_EQ(own[i].block_bytes, m.lane_arrays[i].block_bytes) << table->arrays()[i]->name();
        }
        // Its allocation: exactly the table's count for these lanes, which lies within the declared
        // lanes·lane_bytes and the packed layouts' rounding (≤ 7 lanes of each packed array).
        i64 lane_part = 0, rounding = 0;
        for (const LaneAllocation& a : own) {
          lane_part += lanes * a.lane_bytes;
          rounding += a.block_bytes;
        }
        table_bytes = table->allocated_bytes();
        EXPECT_EQ(table_bytes, table->bytes(lanes));
        EXPECT_GE(table->allocated_bytes(), lane_part);
        EXPECT_LE(table->allocated_bytes(), lane_part + rounding);
      }
      // The heap it really took (its object, the table, anything else it allocated) within the
      // bound hmco plan sums; and at least the table, so the measurement sees it.
      if (used < 0) continue;  // a sanitizer's allocator, not counted: measured by the lines above only
      const cli::ScenarioBound bound = cli::scenario_memory_bound(m);
      EXPECT_LE(used, lanes * bound.per_lane + bound.per_block) << "declared " << declared_bytes(m, lanes) << " B";
      EXPECT_GE(used, table_bytes + static_cast<i64>(sizeof(void*)));
    }
  }
  for (const ScenarioRegistration& r : scenarios())
    EXPECT_TRUE(covered.count(std::string(r.name))) << "no case for the registered scenario " << r.name;
}

}  // namespace
}  // namespace hmco
