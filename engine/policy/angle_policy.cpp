#include "engine/policy/angle_policy.hpp"

#include <array>
#include <numbers>
#include <vector>

namespace hmco {

void rbf_features(int n, double screen, double x, double y, double* phi) {
  constexpr int kMaxGrid = 64;
  std::array<double, kMaxGrid> fx{}, fy{};
  const double spacing = screen / n;
  const double inv_two_width2 = 1.0 / (2.0 * spacing * spacing);
  double sx = 0, sy = 0;
  for (int i = 0; i < n; ++i) {
    const double c = (i + 0.5) * spacing;
    fx[i] = std::exp(-(x - c) * (x - c) * inv_two_width2);
    fy[i] = std::exp(-(y - c) * (y - c) * inv_two_width2);
    sx += fx[i];
    sy += fy[i];
  }
  // Σ_ij fx_i fy_j = sx·sy, so normalising each axis normalises the grid. Far outside the screen
  // both sums could underflow; the cursor is clamped to the screen, where sx ≥ exp(−1/8) > 0.
  const double inv_x = 1.0 / sx, inv_y = 1.0 / sy;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) phi[i * n + j] = fx[i] * inv_x * fy[j] * inv_y;
}

static double correction_angle(const double* theta, int rbf_grid, double screen, Vec2 p, std::vector<double>* phi) {
  if (rbf_grid == 0) return theta[0];
  phi->resize(static_cast<std::size_t>(rbf_grid) * rbf_grid);
  rbf_features(rbf_grid, screen, p.x, p.y, phi->data());
  double angle = 0;
  for (std::size_t i = 0; i < phi->size(); ++i) angle += theta[i] * (*phi)[i];
  return angle;
}

double angle_policy_log_density(const double* theta, int rbf_grid, double screen, Vec2 p, double beta_plus_eta,
                                Vec2 d, Vec2 a, double sigma) {
  std::vector<double> phi;
  const double psi = beta_plus_eta - correction_angle(theta, rbf_grid, screen, p, &phi);
  const Vec2 mu = angle_policy_mean(std::cos(psi), std::sin(psi), d);
  const double r2 = (a.x - mu.x) * (a.x - mu.x) + (a.y - mu.y) * (a.y - mu.y);
  return -r2 / (2.0 * sigma) - std::log(2.0 * std::numbers::pi * sigma);
}

void angle_policy_grad_log_density(const double* theta, int rbf_grid, double screen, Vec2 p, double beta_plus_eta,
                                   Vec2 d, Vec2 a, double sigma, double* grad) {
  std::vector<double> phi;
  const double psi = beta_plus_eta - correction_angle(theta, rbf_grid, screen, p, &phi);
  const double c = std::cos(psi), s = std::sin(psi);
  const Vec2 mu = angle_policy_mean(c, s, d);
  const double dlogpi_dtheta = angle_policy_score(c, s, d, {(a.x - mu.x) / sigma, (a.y - mu.y) / sigma});
  if (rbf_grid == 0) {
    grad[0] = dlogpi_dtheta;
    return;
  }
  for (std::size_t i = 0; i < phi.size(); ++i) grad[i] = phi[i] * dlogpi_dtheta;
}

}  // namespace hmco
