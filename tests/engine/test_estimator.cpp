// The co-adaptation estimator (engine/MODEL.md §3) on synthetic episodes against direct computation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/estimator.hpp"
#include "engine/rng.hpp"

namespace hmco {
namespace {

struct Episodes {
  std::vector<double> z, G;
};

Episodes synthetic(int n, double slope, std::uint64_t seed) {
  Episodes e;
  for (int i = 0; i < n; ++i) {
    const auto w = draw_block(seed, 0, i, DrawPurpose::kStep0);
    double a, b;
    box_muller(w[0], w[1], &a, &b);
    e.z.push_back(a);
    e.G.push_back(5.0 + slope * a + 0.5 * b);  // E[z G] = slope
  }
  return e;
}

ComponentSums fold(const Episodes& e) {
  ComponentSums s;
  for (std::size_t i = 0; i < e.z.size(); ++i) {
    const double z = e.z[i], g = e.G[i];
    s.z2g += z * z * g;
    s.z2 += z * z;
    s.zg += z * g;
    s.z += z;
    s.z2g2 += z * z * g * g;
  }
  return s;
}

TEST(Estimator, BaselineGradientAndErrorEqualTheClosedForm) {
  for (int n : {2, 5, 37, 400}) {
    const Episodes e = synthetic(n, 1.7, n);
    double num = 0, den = 0;
    for (int i = 0; i < n; ++i) {
      num += e.z[i] * e.z[i] * e.G[i];
      den += e.z[i] * e.z[i];
    }
    const double b = num / den;  // Eq. 3.25, optimal baseline
    std::vector<double> x(n);
    double mean = 0;
    for (int i = 0; i < n; ++i) mean += (x[i] = e.z[i] * (e.G[i] - b)) / n;
    double var = 0;
    for (int i = 0; i < n; ++i) var += (x[i] - mean) * (x[i] - mean) / (n - 1);
    const ComponentEstimate got = estimate_component(n, fold(e));
    EXPECT_NEAR(got.baseline, b, 1e-12 * std::fabs(b));
    EXPECT_NEAR(got.gradient, mean, 1e-10 * (1 + std::fabs(mean)));
    EXPECT_NEAR(got.std_error, std::sqrt(var / n), 1e-8 * std::sqrt(var / n));
  }
}

TEST(Estimator, ZeroScoresGiveZeroBaselineAndGradient) {
  ComponentSums s;
  s.zg = 0;
  const ComponentEstimate e = estimate_component(10, s);
  EXPECT_EQ(e.baseline, 0.0);
  EXPECT_EQ(e.gradient, 0.0);
  EXPECT_EQ(e.std_error, 0.0);
}

TEST(Estimator, SingleEpisodeHasInfiniteError) {
  const ComponentEstimate e = estimate_component(1, fold(synthetic(1, 1.0, 3)));
  EXPECT_TRUE(std::isinf(e.std_error));
}

TEST(Estimator, MeanOverLoopsIsUnbiasedUpToTheBaselineFactor) {
  // E[g] = slope·(1 − ~3/(N+2)) (engine/MODEL.md §3); over 2000 loops of N = 20 the mean must sit within
  // 4 standard errors of that.
  const int loops = 2000, n = 20;
  const double slope = 1.5;
  double sum = 0, sum2 = 0;
  for (int l = 0; l < loops; ++l) {
    const double g = estimate_component(n, fold(synthetic(n, slope, 1000 + l))).gradient;
    sum += g;
    sum2 += g * g;
  }
  const double mean = sum / loops;
  const double se = std::sqrt((sum2 / loops - mean * mean) / (loops - 1));
  EXPECT_NEAR(mean, slope * (1.0 - 3.0 / (n + 2)), 4 * se);
  EXPECT_GT(std::fabs(mean - slope), 4 * se) << "the bias towards 0 should be visible at N = 20";
}

TEST(StopRule, NeedsNMinAndSmallError) {
  ComponentEstimate e;
  e.gradient = 2.0;
  e.std_error = 0.15;
  EXPECT_FALSE(component_converged(9, 10, e, 0.1, 0.0));   // N < n_min
  EXPECT_TRUE(component_converged(10, 10, e, 0.1, 0.0));   // 0.15 ≤ 0.2
  e.std_error = 0.25;
  EXPECT_FALSE(component_converged(50, 10, e, 0.1, 0.0));
  EXPECT_TRUE(component_converged(50, 10, e, 0.1, 0.05));  // 0.25 ≤ 0.2 + 0.05
}

}  // namespace
}  // namespace hmco
