// The joystick rbf kernels, compiled once per instruction-set level (engine/isa.hpp); the step
// kernel is joystick_step_kernel.cpp.
#include "engine/scenarios/joystick/joystick_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/fast_math.hpp"
#include "engine/policy/angle_policy.hpp"
#include "engine/policy/rbf_field.hpp"
#include "engine/policy/score_rows.hpp"
#include "engine/rng.hpp"

namespace hmco {
namespace {

// Raw features of centre (first + t) per lane, added to the axis sum (a separate function with
// restrict arguments: GCC vectorises it across lanes, the same loop inlined in rbf_prepare_body not).
[[gnu::always_inline]] inline void rbf_feature_row(int begin, int end, const double* __restrict spacing,
                                                   const double* __restrict inv2w2, const double* __restrict radius2,
                                                   const double* __restrict first, const double* __restrict x, int t,
                                                   double* __restrict g, double* __restrict sum) {
  for (int lane = begin; lane < end; ++lane) {
    const double e = rbf_raw_feature(spacing[lane], inv2w2[lane], radius2[lane], first[lane] + t, x[lane]);
    g[lane] = e;
    sum[lane] += e;
  }
}

// The same for centres first + t … first + t + 3 of both axes in one loop: eight independent
// exponentials in flight (one Taylor chain is latency-bound when a block has few lanes); each axis
// sum still adds its features in centre order.
[[gnu::always_inline]] inline void rbf_feature_rows4(int begin, int end, const double* __restrict spacing,
                                                     const double* __restrict inv2w2, const double* __restrict radius2,
                                                     const double* __restrict first_x, const double* __restrict first_y,
                                                     const double* __restrict x, const double* __restrict y, int t,
                                                     double* __restrict gx0, double* __restrict gx1,
                                                     double* __restrict gx2, double* __restrict gx3,
                                                     double* __restrict gy0, double* __restrict gy1,
                                                     double* __restrict gy2, double* __restrict gy3,
                                                     double* __restrict sum_x, double* __restrict sum_y) {
  for (int lane = begin; lane < end; ++lane) {
    const double s = spacing[lane], w = inv2w2[lane], r2 = radius2[lane];
    const double fx = first_x[lane] + t, fy = first_y[lane] + t, px = x[lane], py = y[lane];
    const double ex0 = rbf_raw_feature(s, w, r2, fx, px), ex1 = rbf_raw_feature(s, w, r2, fx + 1, px);
    const double ex2 = rbf_raw_feature(s, w, r2, fx + 2, px), ex3 = rbf_raw_feature(s, w, r2, fx + 3, px);
    const double ey0 = rbf_raw_feature(s, w, r2, fy, py), ey1 = rbf_raw_feature(s, w, r2, fy + 1, py);
    const double ey2 = rbf_raw_feature(s, w, r2, fy + 2, py), ey3 = rbf_raw_feature(s, w, r2, fy + 3, py);
    gx0[lane] = ex0;
    gx1[lane] = ex1;
    gx2[lane] = ex2;
    gx3[lane] = ex3;
    gy0[lane] = ey0;
    gy1[lane] = ey1;
    gy2[lane] = ey2;
    gy3[lane] = ey3;
    sum_x[lane] = (((sum_x[lane] + ex0) + ex1) + ex2) + ex3;
    sum_y[lane] = (((sum_y[lane] + ey0) + ey1) + ey2) + ey3;
  }
}

// kFields: some lane's twist field is not uniform (else β(p) = β₀ and its divisions are skipped).
template <bool kFields>
[[gnu::always_inline]] inline void rbf_lane_setup(
    int begin, int end, int n, int m, double support, const double* __restrict side, const double* __restrict cx,
    const double* __restrict cy, const double* __restrict b0, const double* __restrict db,
    const double* __restrict kind, double* __restrict spacing, double* __restrict inv2w2, double* __restrict radius2,
    double* __restrict fx0, double* __restrict fy0, double* __restrict sx, double* __restrict sy,
    double* __restrict psi) {
  for (int lane = begin; lane < end; ++lane) {
    const double s = rbf_spacing(n, side[lane]);
    spacing[lane] = s;
    inv2w2[lane] = rbf_inv_two_width2(s);
    radius2[lane] = rbf_radius2(support, s);
    fx0[lane] = rbf_window_start(s, support, n, m, cx[lane]);
    fy0[lane] = rbf_window_start(s, support, n, m, cy[lane]);
    sx[lane] = 0.0;
    sy[lane] = 0.0;
    if constexpr (!kFields) {
      psi[lane] = b0[lane];
      continue;
    }
    const double x = cx[lane], y = cy[lane], l = side[lane];
    const double linear = b0[lane] + db[lane] * x / l;
    const double half = 0.5 * l;
    const double r = std::sqrt((x - half) * (x - half) + (y - half) * (y - half)) / (half * std::numbers::sqrt2);
    const double vortex = b0[lane] + db[lane] * r;
    psi[lane] = kind[lane] == 1.0 ? linear : (kind[lane] == 2.0 ? vortex : b0[lane]);
  }
}

[[gnu::always_inline]] inline void rbf_sincos(int begin, int end, const double* __restrict psi,
                                              double* __restrict spsi, double* __restrict cpsi) {
  for (int lane = begin; lane < end; ++lane) sincos_radians(psi[lane], &spsi[lane], &cpsi[lane]);
}

// A compact lane's packed z entries written back into z (rbf_field.hpp, rbf_window_values); the
// window stays packed (its W and z entries still equal W's and z's).
[[gnu::always_inline]] inline void rbf_window_write_back(const JoystickRbfArrays& k, int lane) {
  if (k.window_x[lane] < 0.0) return;
  const int n = k.grid, m = k.window;
  double* z = k.score + static_cast<std::int64_t>(lane) * n * n + static_cast<std::int64_t>(k.window_x[lane]) * n +
              static_cast<std::int64_t>(k.window_y[lane]);
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) z[static_cast<std::int64_t>(a) * n + b] = k.window_z[rbf_packed_index(lane, m * m, a * m + b)];
}

// Lanes whose window (first_x, first_y) is not the packed one write the old z entries back and pack
// the new window's W and z entries, marking its rows touched: O(m²) per move, nothing per step else.
[[gnu::always_inline]] inline void rbf_window_repack(const JoystickRbfArrays& k, int begin, int end) {
  const int n = k.grid, m = k.window;
  const std::int64_t h = static_cast<std::int64_t>(n) * n;
  for (int lane = begin; lane < end; ++lane) {
    if (k.first_x[lane] == k.window_x[lane] && k.first_y[lane] == k.window_y[lane]) continue;
    rbf_window_write_back(k, lane);
    const int i0 = static_cast<int>(k.first_x[lane]), j0 = static_cast<int>(k.first_y[lane]);
    const std::int64_t first = lane * h + static_cast<std::int64_t>(i0) * n + j0;
    const double* w = k.weights + first;
    const double* z = k.score + first;
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        const std::int64_t e = rbf_packed_index(lane, m * m, a * m + b);
        k.window_w[e] = w[static_cast<std::int64_t>(a) * n + b];
        k.window_z[e] = z[static_cast<std::int64_t>(a) * n + b];
      }
    k.touched->add_window(lane, i0, j0, m);
    k.window_x[lane] = k.first_x[lane];
    k.window_y[lane] = k.first_y[lane];
  }
}

// The rbf prepare pass: passes 1–3 and 5 are across lanes (vectorised), pass 4 (θ(p), m² products)
// is per lane, vectorised along the window's rows. Per lane every value is computed by the same
// operations in the same order as rbf_separable_features / rbf_field_value (angle_policy.cpp).
// W: the level's register width in doubles (rbf_field.hpp).
template <int W>
[[gnu::always_inline]] inline void rbf_prepare_body(const JoystickRbfArrays& k, int begin, int end) {
  const int n = k.grid, m = k.window, stride = k.stride;
  const double support = k.support;
  const double* __restrict cx = k.cursor_x;
  const double* __restrict cy = k.cursor_y;
  const double* __restrict side = k.screen;
  double* __restrict spacing = k.spacing;
  double* __restrict inv2w2 = k.inv_two_width2;
  double* __restrict radius2 = k.radius2;
  double* __restrict sx = k.sum_x;
  double* __restrict sy = k.sum_y;
  double* __restrict psi = k.psi;
  double* __restrict fx0 = k.first_x;
  double* __restrict fy0 = k.first_y;
  const double* __restrict b0 = k.twist;
  const double* __restrict db = k.twist_delta;
  const double* __restrict kind = k.twist_kind;
  // 1. Per-lane axis constants, window starts and β(p) + η (the same expressions as JoystickScenario::twist_at).
  if (kind != nullptr)
    rbf_lane_setup<true>(begin, end, n, m, support, side, cx, cy, b0, db, kind, spacing, inv2w2, radius2, fx0, fy0, sx,
                         sy, psi);
  else
    rbf_lane_setup<false>(begin, end, n, m, support, side, cx, cy, b0, db, kind, spacing, inv2w2, radius2, fx0, fy0,
                          sx, sy, psi);
  if (k.human_noise != nullptr) {
    const double* __restrict noise = k.human_noise;
    for (int lane = begin; lane < end; ++lane) {  // η from word 2 of the step's block, as the main pass re-derives it
      const Philox4x32Block w = draw_block(k.seed, k.stream[lane], k.position[lane], DrawPurpose::kStep0);
      psi[lane] = psi[lane] + noise[lane] * (2.0 * uniform_open(w[2]) - 1.0);
    }
  }
  if (n == 1) {  // one normalised feature is 1 everywhere (rbf_separable_features)
    for (int lane = begin; lane < end; ++lane) k.gx[lane] = k.gy[lane] = 1.0;
  } else {
    // 2. Raw features and their sums: by the recurrence (agents.<name>.rbf_features, rbf_field.hpp),
    // or centre by centre (2m exponentials per lane).
    if (k.recurrence != nullptr) {
      rbf_recurrence_features<W>(begin, end, m, stride, support, spacing, inv2w2, radius2, fx0, fy0, cx, cy, k.gx, k.gy,
                              sx, sy, k.recurrence);
    } else {
      const auto row = [stride](double* g, int t) { return g + static_cast<std::int64_t>(t) * stride; };
      int t0 = 0;
      for (; t0 + 4 <= m; t0 += 4)
        rbf_feature_rows4(begin, end, spacing, inv2w2, radius2, fx0, fy0, cx, cy, t0, row(k.gx, t0), row(k.gx, t0 + 1),
                          row(k.gx, t0 + 2), row(k.gx, t0 + 3), row(k.gy, t0), row(k.gy, t0 + 1), row(k.gy, t0 + 2),
                          row(k.gy, t0 + 3), sx, sy);
      for (int t = t0; t < m; ++t) {
        rbf_feature_row(begin, end, spacing, inv2w2, radius2, fx0, cx, t, k.gx + static_cast<std::int64_t>(t) * stride, sx);
        rbf_feature_row(begin, end, spacing, inv2w2, radius2, fy0, cy, t, k.gy + static_cast<std::int64_t>(t) * stride, sy);
      }
    }
    // 3. Normalise each axis.
    for (int lane = begin; lane < end; ++lane) {
      sx[lane] = 1.0 / sx[lane];
      sy[lane] = 1.0 / sy[lane];
    }
    for (int t = 0; t < m; ++t) {
      double* __restrict gx = k.gx + static_cast<std::int64_t>(t) * stride;
      double* __restrict gy = k.gy + static_cast<std::int64_t>(t) * stride;
      for (int lane = begin; lane < end; ++lane) {
        gx[lane] *= sx[lane];
        gy[lane] *= sy[lane];
      }
    }
  }
  // 4. ψ = β(p) + η − θ(p).
  const std::int64_t h = static_cast<std::int64_t>(n) * n;
  if (m == 1 && n == 1) {  // one centre: rbf_field_value's arithmetic, written across lanes
    const double* __restrict w = k.weights;
    const double* __restrict gx = k.gx;
    const double* __restrict gy = k.gy;
    for (int lane = begin; lane < end; ++lane) {
      const double s0 = 0.0 + (gx[lane] * w[lane]) * gy[lane];
      psi[lane] = psi[lane] - ((s0 + 0.0) + (0.0 + 0.0));
    }
  } else if (k.step_features != nullptr) {  // dense: the features go to the lane's score buffer, θ(p) reads them there
    const std::int64_t two_n = 2 * static_cast<std::int64_t>(n);
    for (int lane = begin; lane < end; ++lane) {
      double* __restrict f = k.step_features + (static_cast<std::int64_t>(lane) * kRbfScoreBatch + k.buffered[lane]) * two_n;
      for (int t = 0; t < n; ++t) {
        f[t] = k.gx[static_cast<std::int64_t>(t) * stride + lane];
        f[n + t] = k.gy[static_cast<std::int64_t>(t) * stride + lane];
      }
      psi[lane] = psi[lane] - rbf_field_value<W>(k.weights + lane * h, n, n, 0, 0, f, f + n);
    }
  } else if (k.window_w != nullptr) {  // compact: θ(p) across lanes from the packed windows (re-packed where a window moved)
    rbf_window_repack(k, begin, end);
    double* __restrict theta = k.window_scratch;
    rbf_window_values<W>(begin, end, m, stride, k.window_w, k.gx, k.gy, theta);
    for (int lane = begin; lane < end; ++lane) psi[lane] = psi[lane] - theta[lane];
  } else {  // no packed windows (kernel tests): per lane on W itself, the same bits
    for (int lane = begin; lane < end; ++lane) {
      double gx[kRbfMaxWindow], gy[kRbfMaxWindow];
      for (int t = 0; t < m; ++t) {
        gx[t] = k.gx[static_cast<std::int64_t>(t) * stride + lane];
        gy[t] = k.gy[static_cast<std::int64_t>(t) * stride + lane];
      }
      const double theta_p = rbf_field_value<W>(k.weights + lane * h, n, m, static_cast<int>(fx0[lane]),
                                             static_cast<int>(fy0[lane]), gx, gy);
      psi[lane] = psi[lane] - theta_p;
    }
  }
  // 5. cos ψ, sin ψ (Eqs. 5.1–5.3).
  double* __restrict cpsi = k.cos_psi;
  double* __restrict spsi = k.sin_psi;
  rbf_sincos(begin, end, psi, spsi, cpsi);
}

template <int W>
[[gnu::always_inline]] inline void rbf_score_body(const JoystickRbfArrays& k, int begin, int end) {
  const int n = k.grid, m = k.window, stride = k.stride;
  const double* __restrict s = k.step_score;
  if (m == 1 && n == 1) {  // rbf_add_score's arithmetic across lanes; z is (lanes × 1)
    double* __restrict z = k.score;
    const double* __restrict gx = k.gx;
    const double* __restrict gy = k.gy;
    for (int lane = begin; lane < end; ++lane) z[lane] += (s[lane] * gx[lane]) * gy[lane];
    return;
  }
  const std::int64_t h = static_cast<std::int64_t>(n) * n;
  if (k.step_features != nullptr) {  // dense: buffer the step, add a full batch
    for (int lane = begin; lane < end; ++lane) {
      const std::int64_t first = static_cast<std::int64_t>(lane) * kRbfScoreBatch;
      int c = k.buffered[lane];
      k.step_scores[first + c] = s[lane];
      if (++c == kRbfScoreBatch) {
        rbf_add_scores<W>(k.score + lane * h, n, c, k.step_features + first * 2 * n, k.step_scores + first);
        c = 0;
      }
      k.buffered[lane] = c;
    }
    return;
  }
  if (k.window_z != nullptr) return rbf_window_add_scores<W>(begin, end, m, stride, k.window_z, k.gx, k.gy, s);
  for (int lane = begin; lane < end; ++lane) {  // no packed windows (kernel tests): on z itself, the same bits
    double gx[kRbfMaxWindow], gy[kRbfMaxWindow];
    for (int t = 0; t < m; ++t) {
      gx[t] = k.gx[static_cast<std::int64_t>(t) * stride + lane];
      gy[t] = k.gy[static_cast<std::int64_t>(t) * stride + lane];
    }
    rbf_add_score(k.score + lane * h, n, m, static_cast<int>(k.first_x[lane]), static_cast<int>(k.first_y[lane]), gx, gy,
                  s[lane]);
  }
}

template <int W>
[[gnu::always_inline]] inline void rbf_flush_body(const JoystickRbfArrays& k, int begin, int end) {
  if (k.window_z != nullptr)
    for (int lane = begin; lane < end; ++lane) rbf_window_write_back(k, lane);
  if (k.step_features == nullptr) return;
  const int n = k.grid;
  const std::int64_t h = static_cast<std::int64_t>(n) * n;
  for (int lane = begin; lane < end; ++lane) {
    const std::int64_t first = static_cast<std::int64_t>(lane) * kRbfScoreBatch;
    if (k.buffered[lane] > 0)
      rbf_add_scores<W>(k.score + lane * h, n, k.buffered[lane], k.step_features + first * 2 * n, k.step_scores + first);
    k.buffered[lane] = 0;
  }
}

void rbf_prepare_baseline(const JoystickRbfArrays& k, int begin, int end) { rbf_prepare_body<2>(k, begin, end); }
[[gnu::target("avx2")]] void rbf_prepare_avx2(const JoystickRbfArrays& k, int begin, int end) {
  rbf_prepare_body<4>(k, begin, end);
}
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] void rbf_prepare_avx512(const JoystickRbfArrays& k, int begin,
                                                                              int end) {
  rbf_prepare_body<8>(k, begin, end);
}
void rbf_score_baseline(const JoystickRbfArrays& k, int begin, int end) { rbf_score_body<2>(k, begin, end); }
[[gnu::target("avx2")]] void rbf_score_avx2(const JoystickRbfArrays& k, int begin, int end) {
  rbf_score_body<4>(k, begin, end);
}
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] void rbf_score_avx512(const JoystickRbfArrays& k, int begin,
                                                                            int end) {
  rbf_score_body<8>(k, begin, end);
}

void rbf_flush_baseline(const JoystickRbfArrays& k, int begin, int end) { rbf_flush_body<2>(k, begin, end); }
[[gnu::target("avx2")]] void rbf_flush_avx2(const JoystickRbfArrays& k, int begin, int end) {
  rbf_flush_body<4>(k, begin, end);
}
[[gnu::target("avx512f,avx512dq,avx512vl,avx512bw")]] void rbf_flush_avx512(const JoystickRbfArrays& k, int begin,
                                                                            int end) {
  rbf_flush_body<8>(k, begin, end);
}

}  // namespace

void joystick_rbf_prepare_kernel(Isa isa, const JoystickRbfArrays& arrays, int begin, int end) {
  switch (isa) {
    case Isa::kAvx512: return rbf_prepare_avx512(arrays, begin, end);
    case Isa::kAvx2: return rbf_prepare_avx2(arrays, begin, end);
    case Isa::kBaseline: break;
  }
  rbf_prepare_baseline(arrays, begin, end);
}

void joystick_rbf_score_kernel(Isa isa, const JoystickRbfArrays& arrays, int begin, int end) {
  switch (isa) {
    case Isa::kAvx512: return rbf_score_avx512(arrays, begin, end);
    case Isa::kAvx2: return rbf_score_avx2(arrays, begin, end);
    case Isa::kBaseline: break;
  }
  rbf_score_baseline(arrays, begin, end);
}

void joystick_rbf_flush_kernel(Isa isa, const JoystickRbfArrays& arrays, int begin, int end) {
  switch (isa) {
    case Isa::kAvx512: return rbf_flush_avx512(arrays, begin, end);
    case Isa::kAvx2: return rbf_flush_avx2(arrays, begin, end);
    case Isa::kBaseline: break;
  }
  rbf_flush_baseline(arrays, begin, end);
}

}  // namespace hmco
