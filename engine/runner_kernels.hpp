#pragma once
// The runner's per-step bookkeeping over all lanes, vectorised and compiled per instruction-set
// level like the scenario kernels (engine/isa.hpp): returns, step counters, and how many active
// lanes end their episode at this step (so the scalar scan runs only when one does).
#include <cstdint>

#include "engine/isa.hpp"

namespace hmco {

struct StepBookkeeping {
  int lanes = 0;
  const double* reward = nullptr;        // r of this step (lanes)
  const double* gamma = nullptr;         // γ (lanes)
  const double* thesis_return = nullptr; // 1 = R ← r + γR, 0 = discounted (lanes)
  double* episode_return = nullptr;      // G (lanes)
  double* discount = nullptr;            // γ^k (lanes)
  std::int32_t* episode_steps = nullptr; // k (lanes)
  const std::int32_t* horizon = nullptr; // K (lanes)
  std::uint64_t* run_steps = nullptr;    // steps of the run (lanes)
  const std::uint8_t* active = nullptr;  // lane holds a run (lanes)
  const std::uint8_t* done = nullptr;    // the scenario ended the episode (lanes)
  int* ending = nullptr;                 // out: the lanes whose episode ends now, ascending (lanes)
  std::uint8_t* ends_now = nullptr;      // scratch: 1 = the lane's episode ends now (lanes)
};

// Advances returns and counters by one step; lists in `ending` the active lanes whose episode ends
// now (done, or k reached K) and returns how many there are.
int step_bookkeeping(Isa isa, const StepBookkeeping& b);

}  // namespace hmco
