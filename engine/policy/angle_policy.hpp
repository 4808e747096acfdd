#pragma once
// The joystick machine's Gaussian policy (thesis Eq. 5.3, engine/MODEL.md §6.1): a ~ N(μ, Σ·I₂) with
// μ = R(−θ(p)) u_j, where u_j = R(β(p)) R(η) (q − p)/‖q − p‖ is what the joystick makes of the
// human's command. With ψ = β(p) + η − θ(p) the mean is μ = R(ψ) d, d the unit direction to the
// target. θ(p) is the correction field:
//   rotation: θ(p) = θ                       (H = 1)
//   rbf:      θ(p) = Σ_i w_i φ_i(p)          (H = n², φ normalised Gaussians on an n×n grid)
// so ∂μ/∂w_i = φ_i(p) · ∂μ/∂θ and ∇_w log π = φ(p) · (∂μ/∂θ)ᵀ (a − μ)/Σ.
#include <cmath>

namespace hmco {

struct Vec2 {
  double x = 0, y = 0;
};

// μ = R(ψ) d.
inline Vec2 angle_policy_mean(double cos_psi, double sin_psi, Vec2 d) {
  return {cos_psi * d.x - sin_psi * d.y, sin_psi * d.x + cos_psi * d.y};
}

// ∂μ/∂θ = −R'(ψ) d (ψ = β + η − θ): the 2×1 Jacobian of the mean in the correction angle.
inline Vec2 angle_policy_mean_dtheta(double cos_psi, double sin_psi, Vec2 d) {
  return {sin_psi * d.x + cos_psi * d.y, -cos_psi * d.x + sin_psi * d.y};
}

// (∂μ/∂θ)ᵀ w for a 2-vector w, e.g. w = (a − μ)/Σ gives ∂ log π/∂θ.
inline double angle_policy_score(double cos_psi, double sin_psi, Vec2 d, Vec2 w) {
  const Vec2 j = angle_policy_mean_dtheta(cos_psi, sin_psi, d);
  return j.x * w.x + j.y * w.y;
}

// Normalised Gaussian radial basis functions on an n×n grid over the screen [0, L]²: centres at
// ((i + ½)L/n, (j + ½)L/n), width = grid spacing L/n; φ sums to 1, so w = β·1 gives θ(p) = β.
// Separable, so it costs 2n exp() and n² products. Writes n² values (index i·n + j, i along x).
void rbf_features(int n, double screen, double x, double y, double* phi);

// The separable rbf features (engine/policy/rbf_field.hpp) at p, as the vector path computes them:
// window length m per axis, first centre indices i0 (x) and j0 (y), and the m normalised values
// per axis; φ_ij = gx[i − i0]·gy[j − j0] inside the window, 0 outside. support = R in grid
// spacings (agents.<name>.rbf_support), 0 = dense (m = n, i0 = j0 = 0).
struct RbfWindows {
  int m = 0, i0 = 0, j0 = 0;
  double gx[64] = {}, gy[64] = {};
};
void rbf_separable_features(int n, double support, double screen, double x, double y, RbfWindows* out);

// θ(p) = fxᵀ W fy of the separable form, bit for bit as the vector path.
double rbf_separable_field(const double* weights, int n, double support, double screen, Vec2 p);

// log π and ∇_w log π of the rbf family in the separable form with support R (0 = dense): the
// vector path's policy, for the finite-difference tests.
double rbf_separable_log_density(const double* weights, int n, double support, double screen, Vec2 p,
                                 double beta_plus_eta, Vec2 d, Vec2 a, double sigma);
void rbf_separable_grad_log_density(const double* weights, int n, double support, double screen, Vec2 p,
                                    double beta_plus_eta, Vec2 d, Vec2 a, double sigma, double* grad);

// log N(a; μ, Σ I₂) of the joystick policy for the parameters θ (H) at cursor p: the function the
// analytic score is tested against. `rbf_grid` = 0 means the rotation family.
double angle_policy_log_density(const double* theta, int rbf_grid, double screen, Vec2 p, double beta_plus_eta,
                                Vec2 d, Vec2 a, double sigma);

// The analytic ∇_θ log π (H values) for the same arguments.
void angle_policy_grad_log_density(const double* theta, int rbf_grid, double screen, Vec2 p, double beta_plus_eta,
                                   Vec2 d, Vec2 a, double sigma, double* grad);

}  // namespace hmco
