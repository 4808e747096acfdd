#pragma once
// The co-adaptation estimator of engine/MODEL.md §3 (Algorithm 3 lines 17–23, eREINFORCE with the optimal
// per-parameter baseline of thesis Eq. 3.25). Episodes are folded into running sums; no trajectory
// is stored. The gradient is computed exactly from the sums with the loop's own baseline (not the
// thesis' lagged running update, whose line 22 also squares ∇gll: a typo).
#include <cmath>
#include <limits>

namespace hmco {

// Running sums of one parameter component h over the N episodes of a loop.
struct ComponentSums {
  double z2g = 0;   // Σ z² G
  double z2 = 0;    // Σ z²
  double zg = 0;    // Σ z G
  double z = 0;     // Σ z
  double z2g2 = 0;  // Σ z² G²
};

struct ComponentEstimate {
  double baseline = 0;  // b_h = Σz²G / Σz² (0 when Σz² = 0)
  double gradient = 0;  // g_h = (1/N) Σ z (G − b_h)
  double std_error = std::numeric_limits<double>::infinity();  // se of g_h; ∞ for N < 2
};

// g, b and se from the sums. se comes from the sample variance of x_i = z_i (G_i − b), whose sum of
// squares expands to Σz²G² − 2bΣz²G + b²Σz² (clamped at 0 against rounding).
inline ComponentEstimate estimate_component(int n, const ComponentSums& s) {
  ComponentEstimate e;
  if (n <= 0) return e;
  e.baseline = s.z2 > 0 ? s.z2g / s.z2 : 0.0;
  const double b = e.baseline;
  e.gradient = (s.zg - b * s.z) / n;
  if (n >= 2) {
    const double sum_x2 = s.z2g2 - 2.0 * b * s.z2g + b * b * s.z2;
    // max(0, v), NaN → 0, as std::fmax but inline (fmax is a libm call at every episode's SE test);
    // a −0 that fmax might keep becomes +0, which no comparison of std_error can tell apart.
    const double raw = (sum_x2 - n * e.gradient * e.gradient) / (n - 1);
    const double variance = raw > 0.0 ? raw : 0.0;
    e.std_error = std::sqrt(variance / n);
  }
  return e;
}

// The SE stop rule: N ≥ n_min and se_h ≤ rel·|g_h| + abs for this component.
inline bool component_converged(int n, int n_min, const ComponentEstimate& e, double rel_tol, double abs_tol) {
  return n >= n_min && e.std_error <= rel_tol * std::fabs(e.gradient) + abs_tol;
}

}  // namespace hmco
