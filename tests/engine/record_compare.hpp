#pragma once
// Bit-for-bit comparison of RunRecords, and the batched-vs-serial check every scenario must pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <string_view>

#include "engine/runner.hpp"
#include "engine/scenarios/run_output.hpp"

namespace hmco {

inline std::map<std::int64_t, RunRecord> run_all(const Study& study, int threads, int lanes) {
  std::vector<std::int64_t> ids(study.num_runs());
  for (std::int64_t r = 0; r < study.num_runs(); ++r) ids[r] = r;
  std::map<std::int64_t, RunRecord> out;
  std::mutex mutex;
  EngineSummary summary;
  run_study(study, ids, EngineOptions{threads, lanes}, [&](RunRecord&& rec) {
    std::lock_guard<std::mutex> lock(mutex);
    out.emplace(rec.spec.run, std::move(rec));
  }, nullptr, &summary);
  EXPECT_EQ(summary.runs_done, study.num_runs());
  return out;
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// The values of the declared output `name` in `r` of `study` (engine/scenarios/run_output.hpp):
// empty when the study's file has no such output or the run lacks it.
inline std::vector<double> output_of(const RunRecord& r, const Study& study, std::string_view name) {
  const int i = output_index(study, name);
  return i < 0 ? std::vector<double>{} : r.outputs.at(static_cast<std::size_t>(i));
}
// A per-run output's value, NaN where there is none.
inline double final_of(const RunRecord& r, const Study& study, std::string_view name) {
  const std::vector<double> v = output_of(r, study, name);
  return v.empty() ? std::numeric_limits<double>::quiet_NaN() : v.at(0);
}

inline void expect_identical(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.spec.run, b.spec.run);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.n_updates, b.n_updates);
  EXPECT_EQ(a.n_episodes, b.n_episodes);
  EXPECT_EQ(a.n_steps, b.n_steps);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_TRUE(same_bits(a.theta, b.theta)) << "run " << a.spec.run;
  EXPECT_TRUE(same_bits(a.grad, b.grad));
  EXPECT_TRUE(same_bits(a.return_mean, b.return_mean));
  EXPECT_TRUE(same_bits(a.loop_episodes, b.loop_episodes));
  EXPECT_TRUE(same_bits(a.sigma, b.sigma));
  // The scenario outputs both have: a study without an adapting human lacks the human's outputs,
  // which its scenario declares after the others (engine/scenarios/*/..._registration.cpp).
  for (std::size_t o = 0; o < std::min(a.outputs.size(), b.outputs.size()); ++o)
    EXPECT_TRUE(same_bits(a.outputs[o], b.outputs[o])) << "output " << o;
  EXPECT_TRUE(same_bits(a.theta_final, b.theta_final));
}

inline void check_batched_equals_serial(const Study& study) {
  std::map<std::int64_t, RunRecord> serial;
  for (std::int64_t r = 0; r < study.num_runs(); ++r) serial.emplace(r, run_single(study, r));
  for (const auto& [run, rec] : serial) ASSERT_EQ(rec.outputs.size(), study_run_outputs(study).size()) << run;
  for (auto [threads, lanes] : {std::pair{1, 1}, std::pair{2, 7}, std::pair{0, 1024}, std::pair{2, 3}}) {
    const auto batched = run_all(study, threads, lanes);
    ASSERT_EQ(batched.size(), serial.size());
    for (const auto& [run, rec] : serial) expect_identical(batched.at(run), rec);
  }
}

}  // namespace hmco
