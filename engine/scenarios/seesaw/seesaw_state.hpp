#pragma once
// The seesaw's per-lane state, declared once (engine/scenarios/lane_state.hpp): SeesawScenario
// allocates it, wires its kernel to it, and its registration's memory() counts it. Every array is
// (lanes) long unless said; per-agent arrays are (agents × lanes), agent a's lanes at a·lanes.
#include <algorithm>
#include <cstdint>

#include "engine/options.hpp"
#include "engine/scenarios/lane_state.hpp"

namespace hmco {

class SeesawState {
 public:
  explicit SeesawState(const CellOptions& first)
      : agents(static_cast<std::int64_t>(first.agents.size())), normals(learned_gains(first)), dt_init(first.learning.dt) {}
  const std::int64_t agents;        // agents of the study (the same in every cell)
  // Exploration normals per step: every agent owns as many as it learns gains (action exploration
  // uses the first), so the count is the same in every lane and cell of the study.
  const int normals;
  const double dt_init;
  LaneState table;

  // Environment state is public, as in MuJoCo's mjData: tests and tools read and set it.
  LaneArray<double> angle{table, "angle"};  // beam angle φ [rad]
  LaneArray<double> rate{table, "rate"};    // angular rate ω [rad/s]

  // Cell constants copied at run start (read by step).
  LaneArray<double> inertia{table, "inertia", 1, 1.0};  // J [kg m²]; 1: lanes without a run stay finite when stepped
  LaneArray<double> dt{table, "dt", 1, dt_init};       // Δt [s]
  LaneArray<double> human_kp{table, "human_kp"}, human_kd{table, "human_kd"};  // fixed human gains
  LaneArray<double> human_noise{table, "human_noise"};  // human torque noise amplitude [N m]
  LaneArray<double> fall_angle{table, "fall_angle"};    // |φ| beyond this ends the episode; 0 = never [rad]
  LaneArray<double> fixed_kp{table, "fixed_kp", agents}, fixed_kd{table, "fixed_kd", agents};  // the gains an agent does not learn (agents × lanes)
  LaneArray<double> gain_exploration{table, "gain_exploration", agents};  // 1 = the agent explores in gain space (agents × lanes)
  // The adapting human (engine/MODEL.md §6.4; engine/scenarios/seesaw/seesaw_human.hpp).
  LaneArray<double> human_adapts{table, "human_adapts"};            // 1 = the lane's human adapts after every episode
  LaneArray<double> episode_abs_angle{table, "episode_abs_angle"};  // Σ |φ'| over the episode's steps so far [rad]

 protected:
  // Exploration normals of the step (normals × lanes; at least the 4 an amortised block gives).
  LaneArray<double> normals_{table, "normals", std::max(2 * ((normals + 1) / 2), 4)};
  // Step scratch.
  LaneArray<double> torque_{table, "torque"}, total_kp_{table, "total_kp"}, total_kd_{table, "total_kd"},
      noise_torque_{table, "noise_torque"};
  // Amortised draws (engine/amortized_normals.hpp, NormalCacheArrays): each lane's block of four
  // normals (4 × lanes) and the refill's scratch.
  LaneArray<double> normal_cache_{table, "normal_cache", 4};
  LaneArray<int> refill_lane_{table, "refill_lane"};
  LaneArray<std::uint64_t> refill_stream_{table, "refill_stream"}, refill_block_{table, "refill_block"};
  LaneArray<double> refill_normals_{table, "refill_normals", 4};

 private:
  static int learned_gains(const CellOptions& first) {
    int n = 0;
    for (const AgentOptions& a : first.agents) n += static_cast<int>(a.learns.size());
    return n;
  }
};

}  // namespace hmco
