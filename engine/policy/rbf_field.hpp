#pragma once
// The rbf correction field θ(p) = fxᵀ W fy in its separable form (engine/MODEL.md §6.1): per axis,
// a window of m normalised Gaussians g (m = n for dense features, m = min(⌊2R⌋ + 1, n) for a
// compact support of R grid spacings), so a step costs 2m exponentials and m² products, not n²
// exponentials. Every function here is per lane, branch-free and made of IEEE +, −, ×, ÷ and
// hmco's exp_bounded only: the vector kernels (engine/scenarios/joystick_kernel.cpp, compiled per
// ISA level) and the scalar reference (engine/policy/angle_policy.cpp) call the same code, so they
// give the same bits.
#include <cstdint>
#include <limits>

#include "engine/fast_math.hpp"

namespace hmco {

// Largest window length per axis (rbf_grid ≤ 32).
inline constexpr int kRbfMaxWindow = 64;

// Window length per axis: n (dense, support ≤ 0) or the most centres within R spacings of a point.
inline int rbf_window(int n, double support) {
  if (support <= 0.0) return n;
  const double m = static_cast<double>(static_cast<std::int64_t>(2.0 * support)) + 1.0;  // ⌊2R⌋ + 1
  return m < n ? static_cast<int>(m) : n;
}

// floor(v) for |v| < 2⁵¹ without a rounding instruction (SSE2 has none): round to nearest by
// the 1.5·2⁵² trick, then step down where that rounded up. Exact.
inline double floor_exact(double v) {
  const double k = (v + 0x1.8p52) - 0x1.8p52;
  return k > v ? k - 1.0 : k;
}

// Per-axis constants of a lane (scalars, not a struct: GCC vectorises loops over them): grid
// spacing L/n, 1/(2·width²) with width = spacing, and the squared support radius (R·spacing)²
// (+inf for dense features).
inline double rbf_spacing(int n, double screen) {
  const double l = screen > 0.0 ? screen : 1.0;  // lanes that never held a run have screen 0
  return l / n;
}
inline double rbf_inv_two_width2(double spacing) { return 1.0 / (2.0 * spacing * spacing); }
inline double rbf_radius2(double support, double spacing) {
  const double r = support * spacing;
  return support > 0.0 ? r * r : std::numeric_limits<double>::infinity();
}

// First centre index of the window at coordinate x (as a double): ⌈x/spacing − ½ − R⌉ clamped to
// [0, n − m]; that window holds every centre within R spacings of x (0 for dense features).
inline double rbf_window_start(double spacing, double support, int n, int m, double x) {
  const double v = x / spacing - 0.5 - support;
  const double ceil_v = -floor_exact(-v);
  const double hi = static_cast<double>(n - m);
  const double start = ceil_v < 0.0 ? 0.0 : (ceil_v > hi ? hi : ceil_v);
  return support > 0.0 ? start : 0.0;
}

// exp(−(x − c)²/(2 width²)) of centre `index` (a double), 0 outside the support. The same
// argument, bit for bit, as the dense rbf_features (angle_policy.cpp).
inline double rbf_raw_feature(double spacing, double inv_two_width2, double radius2, double index, double x) {
  const double c = (index + 0.5) * spacing;
  const double e = exp_bounded(-(x - c) * (x - c) * inv_two_width2);
  return (x - c) * (x - c) <= radius2 ? e : 0.0;
}

// θ(p) = Σ_ab gx_a W[(i0 + a)·n + j0 + b] gy_b over the m×m window of the row-major n×n weights w.
// u_b = Σ_a gx_a W_ab is summed over a in order (elementwise in b: vectorises, same bits at any
// width); Σ_b u_b gy_b in four interleaved partial sums combined as (s0 + s1) + (s2 + s3).
[[gnu::always_inline]] inline double rbf_field_value(const double* __restrict w, int n, int m, int i0, int j0,
                                                     const double* __restrict gx, const double* __restrict gy) {
  double u[kRbfMaxWindow];
  const double* row = w + static_cast<std::int64_t>(i0) * n + j0;
  for (int b = 0; b < m; ++b) u[b] = gx[0] * row[b];
  for (int a = 1; a < m; ++a) {
    const double* r = row + static_cast<std::int64_t>(a) * n;
    const double g = gx[a];
    for (int b = 0; b < m; ++b) u[b] += g * r[b];
  }
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int b = 0;
  for (; b + 4 <= m; b += 4) {
    s0 += u[b] * gy[b];
    s1 += u[b + 1] * gy[b + 1];
    s2 += u[b + 2] * gy[b + 2];
    s3 += u[b + 3] * gy[b + 3];
  }
  for (; b < m; ++b) s0 += u[b] * gy[b];
  return (s0 + s1) + (s2 + s3);
}

// z[(i0 + a)·n + j0 + b] += (s·gx_a)·gy_b: the step's score s·φ(p) added as a rank-1 update of the
// window (elementwise: vectorises along b, same bits at any width).
[[gnu::always_inline]] inline void rbf_add_score(double* __restrict z, int n, int m, int i0, int j0,
                                                 const double* __restrict gx, const double* __restrict gy, double s) {
  double* row = z + static_cast<std::int64_t>(i0) * n + j0;
  for (int a = 0; a < m; ++a) {
    double* r = row + static_cast<std::int64_t>(a) * n;
    const double sa = s * gx[a];
    for (int b = 0; b < m; ++b) r[b] += sa * gy[b];
  }
}

}  // namespace hmco
