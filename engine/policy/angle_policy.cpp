#include "engine/policy/angle_policy.hpp"

#include "engine/policy/rbf_field.hpp"

#include <array>
#include <numbers>
#include <vector>

namespace hmco {

void rbf_features(int n, double screen, double x, double y, double* phi) {
  if (n == 1) {  // one normalised feature is 1 everywhere: rbf_grid = 1 is the rotation family, bit for bit
    phi[0] = 1.0;
    return;
  }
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

void rbf_separable_features(int n, double support, double screen, double x, double y, RbfWindows* out) {
  const double spacing = rbf_spacing(n, screen);
  const double inv2w2 = rbf_inv_two_width2(spacing), radius2 = rbf_radius2(support, spacing);
  const int m = rbf_window(n, support);
  out->m = m;
  const double first_x = rbf_window_start(spacing, support, n, m, x);
  const double first_y = rbf_window_start(spacing, support, n, m, y);
  out->i0 = static_cast<int>(first_x);
  out->j0 = static_cast<int>(first_y);
  if (n == 1) {  // one normalised feature is 1 everywhere (as in rbf_features)
    out->gx[0] = out->gy[0] = 1.0;
    return;
  }
  double sx = 0.0, sy = 0.0;
  for (int t = 0; t < m; ++t) {
    out->gx[t] = rbf_raw_feature(spacing, inv2w2, radius2, first_x + t, x);
    out->gy[t] = rbf_raw_feature(spacing, inv2w2, radius2, first_y + t, y);
    sx += out->gx[t];
    sy += out->gy[t];
  }
  const double inv_x = 1.0 / sx, inv_y = 1.0 / sy;
  for (int t = 0; t < m; ++t) {
    out->gx[t] *= inv_x;
    out->gy[t] *= inv_y;
  }
}

double rbf_separable_field(const double* weights, int n, double support, double screen, Vec2 p) {
  RbfWindows f;
  rbf_separable_features(n, support, screen, p.x, p.y, &f);
  return rbf_field_value(weights, n, f.m, f.i0, f.j0, f.gx, f.gy);
}

double rbf_separable_log_density(const double* weights, int n, double support, double screen, Vec2 p,
                                 double beta_plus_eta, Vec2 d, Vec2 a, double sigma) {
  const double psi = beta_plus_eta - rbf_separable_field(weights, n, support, screen, p);
  const Vec2 mu = angle_policy_mean(std::cos(psi), std::sin(psi), d);
  const double r2 = (a.x - mu.x) * (a.x - mu.x) + (a.y - mu.y) * (a.y - mu.y);
  return -r2 / (2.0 * sigma) - std::log(2.0 * std::numbers::pi * sigma);
}

void rbf_separable_grad_log_density(const double* weights, int n, double support, double screen, Vec2 p,
                                    double beta_plus_eta, Vec2 d, Vec2 a, double sigma, double* grad) {
  RbfWindows f;
  rbf_separable_features(n, support, screen, p.x, p.y, &f);
  const double psi = beta_plus_eta - rbf_field_value(weights, n, f.m, f.i0, f.j0, f.gx, f.gy);
  const double c = std::cos(psi), s = std::sin(psi);
  const Vec2 mu = angle_policy_mean(c, s, d);
  const double dlogpi_dtheta = angle_policy_score(c, s, d, {(a.x - mu.x) / sigma, (a.y - mu.y) / sigma});
  for (int h = 0; h < n * n; ++h) grad[h] = 0.0;
  rbf_add_score(grad, n, f.m, f.i0, f.j0, f.gx, f.gy, dlogpi_dtheta);
}

}  // namespace hmco
