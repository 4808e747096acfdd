#pragma once
// Bit-for-bit comparison of RunRecords, and the batched-vs-serial check every scenario must pass.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <mutex>

#include "engine/runner.hpp"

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
  EXPECT_TRUE(same_bits(a.zeta, b.zeta));
  EXPECT_TRUE(same_bits(a.theta_final, b.theta_final));
}

inline void check_batched_equals_serial(const Study& study) {
  std::map<std::int64_t, RunRecord> serial;
  for (std::int64_t r = 0; r < study.num_runs(); ++r) serial.emplace(r, run_single(study, r));
  for (auto [threads, lanes] : {std::pair{1, 1}, std::pair{2, 7}, std::pair{0, 1024}, std::pair{2, 3}}) {
    const auto batched = run_all(study, threads, lanes);
    ASSERT_EQ(batched.size(), serial.size());
    for (const auto& [run, rec] : serial) expect_identical(batched.at(run), rec);
  }
}

}  // namespace hmco
