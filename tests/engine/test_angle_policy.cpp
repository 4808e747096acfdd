// ∇_θ log π of the joystick policy families against central finite differences (engine/MODEL.md §1).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "engine/policy/angle_policy.hpp"
#include "engine/rng.hpp"

namespace hmco {
namespace {

// Central difference of log π in θ_h; step chosen so truncation (∝ ε²) and rounding (∝ 1e-16/ε)
// errors are both ~1e-10, well under the 1e-6 relative tolerance.
double fd_component(std::vector<double> theta, int h, int rbf_grid, double screen, Vec2 p, double beta, Vec2 d, Vec2 a,
                    double sigma) {
  const double eps = 1e-5;
  theta[h] += eps;
  const double up = angle_policy_log_density(theta.data(), rbf_grid, screen, p, beta, d, a, sigma);
  theta[h] -= 2 * eps;
  const double down = angle_policy_log_density(theta.data(), rbf_grid, screen, p, beta, d, a, sigma);
  return (up - down) / (2 * eps);
}

void check_family(int rbf_grid) {
  const int h_count = rbf_grid == 0 ? 1 : rbf_grid * rbf_grid;
  const double screen = 70.0;
  for (int trial = 0; trial < 50; ++trial) {
    const auto w = draw_block(11, trial, 0, DrawPurpose::kStep0);
    const auto v = draw_block(11, trial, 1, DrawPurpose::kStep0);
    std::vector<double> theta(h_count);
    for (int h = 0; h < h_count; ++h) theta[h] = 3.0 * (uniform_open(draw_block(12, trial, h, DrawPurpose::kStep0)[0]) - 0.5);
    const Vec2 p{screen * uniform_open(w[0]), screen * uniform_open(w[1])};
    const double angle = 6.283 * uniform_open(w[2]);
    const Vec2 d{std::cos(angle), std::sin(angle)};
    const Vec2 a{2.0 * uniform_open(w[3]) - 1.0, 2.0 * uniform_open(v[0]) - 1.0};
    const double beta = 2.0 * uniform_open(v[1]);
    const double sigma = 0.05 + uniform_open(v[2]);
    std::vector<double> grad(h_count);
    angle_policy_grad_log_density(theta.data(), rbf_grid, screen, p, beta, d, a, sigma, grad.data());
    for (int h = 0; h < h_count; ++h) {
      const double fd = fd_component(theta, h, rbf_grid, screen, p, beta, d, a, sigma);
      const double scale = std::max(1.0, std::fabs(fd));
      ASSERT_LT(std::fabs(grad[h] - fd) / scale, 1e-6) << "trial " << trial << " h " << h;
    }
  }
}

TEST(AnglePolicy, RotationScoreMatchesFiniteDifferences) { check_family(0); }
TEST(AnglePolicy, RbfScoreMatchesFiniteDifferences) { check_family(3); }
TEST(AnglePolicy, RbfWithOneCentreIsTheRotationFamily) { check_family(1); }

TEST(AnglePolicy, RbfFeaturesArePositiveAndSumToOne) {
  for (int n : {1, 2, 5, 16}) {
    std::vector<double> phi(n * n);
    for (double x : {0.0, 3.3, 35.0, 70.0}) {
      rbf_features(n, 70.0, x, 70.0 - x, phi.data());
      EXPECT_NEAR(std::accumulate(phi.begin(), phi.end(), 0.0), 1.0, 1e-12);
      for (double f : phi) EXPECT_GT(f, 0.0);
    }
  }
}

TEST(AnglePolicy, RbfFeaturePeaksAtItsCentre) {
  const int n = 4;
  std::vector<double> phi(n * n);
  const double spacing = 70.0 / n;
  rbf_features(n, 70.0, 2.5 * spacing, 0.5 * spacing, phi.data());  // centre i = 2, j = 0
  const auto best = std::max_element(phi.begin(), phi.end()) - phi.begin();
  EXPECT_EQ(best, 2 * n + 0);
}

TEST(AnglePolicy, MeanPointsAtTheTargetWhenThetaCancelsTheTwist) {
  const Vec2 d{0.6, 0.8};
  const Vec2 mu = angle_policy_mean(std::cos(0.0), std::sin(0.0), d);
  EXPECT_DOUBLE_EQ(mu.x, d.x);
  EXPECT_DOUBLE_EQ(mu.y, d.y);
}

}  // namespace
}  // namespace hmco
