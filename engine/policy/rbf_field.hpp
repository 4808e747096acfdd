#pragma once
// The rbf correction field θ(p) = fxᵀ W fy in its separable form (engine/MODEL.md §6.1): per axis,
// a window of m normalised Gaussians g (m = n for dense features, m = min(⌊2R⌋ + 1, n) for a
// compact support of R grid spacings), so a step costs 2m exponentials and m² products, not n²
// exponentials. Every function here is per lane, branch-free and made of IEEE +, −, ×, ÷ and
// hmco's exp_bounded only: the vector kernels (engine/scenarios/joystick/joystick_kernel.cpp, compiled per
// ISA level) and the scalar reference (engine/policy/angle_policy.cpp) call the same code, so they
// give the same bits.
#include <cstdint>
#include <limits>

#include "engine/fast_math.hpp"

namespace hmco {

// Largest window length per axis: the largest rbf_grid (engine/scenarios/joystick/joystick_registration.cpp).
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

// agents.<name>.rbf_features = "recurrence" (engine/MODEL.md §6.1, where its bound is derived).
// Along an axis the raw features e_t = exp(−(u − t)²/2), u = (x − c_0)/spacing, satisfy
// e_{t±1} = e_t·r_t with r_t = exp(±(u − t) − ½), and each next ratio is the last times e^{−1}: from
// the window's nearest centre t*, whose e_{t*} is the exact path's own bits, the others are
// products, three exponentials per axis instead of m: the exponentials across lanes (vectorised)
// into kRbfRecurrenceRows scratch rows per axis, stride apart, then the products in registers, 8
// lanes at a time (rbf_recurrence_features, below the blocks).
inline constexpr int kRbfRecurrenceRows = 4;  // per axis: t*, e_{t*}, first ratio up, first ratio down
inline constexpr double kRbfInvE = 0.36787944117144233;  // e^{−1}, rounded to nearest
// A running value below this is set to 0: far tails stay out of subnormal arithmetic (its
// absolute error, ≤ 2⁻¹⁰⁰⁰ a feature, is inside the bound).
inline constexpr double kRbfRecurrenceFloor = 0x1p-1000;

// t* (a window index, as a double), e_{t*} and the first ratios up and down of lanes [begin, end).
[[gnu::always_inline]] inline void rbf_recurrence_start(int begin, int end, int m, const double* __restrict spacing,
                                                        const double* __restrict inv2w2,
                                                        const double* __restrict radius2,
                                                        const double* __restrict first, const double* __restrict x,
                                                        double* __restrict nearest, double* __restrict anchor,
                                                        double* __restrict up, double* __restrict down) {
  const double last = m - 1;
  for (int lane = begin; lane < end; ++lane) {
    const double s = spacing[lane], f = first[lane], p = x[lane];
    const double k = floor_exact(p / s) - f;  // the nearest centre (centre i covers [i, i + 1) spacings), unclamped
    const double t = k < 0.0 ? 0.0 : (k > last ? last : k);
    nearest[lane] = t;
    anchor[lane] = rbf_raw_feature(s, inv2w2[lane], radius2[lane], f + t, p);
    const double d = (p - (f + t + 0.5) * s) / s;  // u − t*, from rbf_raw_feature's centre
    up[lane] = exp_bounded(d - 0.5);
    down[lane] = exp_bounded(-d - 0.5);
  }
}

// Blocks of D doubles (D = 4 or 8) made of the ISA level's registers of W doubles (W = 2 SSE2,
// 4 AVX2, 8 AVX-512; GCC vector extensions): elementwise IEEE + and × only, so a block computes
// the bits its elements would one by one, whatever W. W must match the level a function is
// compiled for: a vector wider than the level's registers is kept in memory by GCC and costs
// several times the instructions (an 8-wide block at AVX2 did, 2026-12-22). Every function below
// takes W as its template argument; its default is the level this translation unit is compiled at.
#if defined(__AVX512F__)
inline constexpr int kRbfNativeWidth = 8;
#elif defined(__AVX2__)
inline constexpr int kRbfNativeWidth = 4;
#else
inline constexpr int kRbfNativeWidth = 2;
#endif
// Blocks pass only through always-inline functions (by reference): no call ABI, so -Wpsabi's note does not apply.
#if defined(__clang__)
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wpsabi"
#elif defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
template <int W>
struct RbfRegister;
template <>
struct RbfRegister<2> {
  typedef double type __attribute__((vector_size(16)));
};
template <>
struct RbfRegister<4> {
  typedef double type __attribute__((vector_size(32)));
};
template <>
struct RbfRegister<8> {
  typedef double type __attribute__((vector_size(64)));
};

template <int D, int W>
struct RbfBlock {
  static constexpr int kRegisterWidth = D < W ? D : W;
  static constexpr int kRegisters = D / kRegisterWidth;
  typename RbfRegister<kRegisterWidth>::type r[kRegisters];  // {} is +0.0 everywhere
};
template <int W>
using RbfBlock8 = RbfBlock<8, W>;
template <int W>
using RbfBlock4 = RbfBlock<4, W>;

template <int D, int W>
[[gnu::always_inline]] inline RbfBlock<D, W> operator+(const RbfBlock<D, W>& x, const RbfBlock<D, W>& b) {
  RbfBlock<D, W> a = x;
  for (int i = 0; i < RbfBlock<D, W>::kRegisters; ++i) a.r[i] += b.r[i];
  return a;
}
template <int D, int W>
[[gnu::always_inline]] inline RbfBlock<D, W>& operator+=(RbfBlock<D, W>& a, const RbfBlock<D, W>& b) {
  for (int i = 0; i < RbfBlock<D, W>::kRegisters; ++i) a.r[i] += b.r[i];
  return a;
}
template <int D, int W>
[[gnu::always_inline]] inline RbfBlock<D, W> operator-(const RbfBlock<D, W>& x, const RbfBlock<D, W>& b) {
  RbfBlock<D, W> a = x;
  for (int i = 0; i < RbfBlock<D, W>::kRegisters; ++i) a.r[i] -= b.r[i];
  return a;
}
template <int D, int W>
[[gnu::always_inline]] inline RbfBlock<D, W> operator*(const RbfBlock<D, W>& x, const RbfBlock<D, W>& b) {
  RbfBlock<D, W> a = x;
  for (int i = 0; i < RbfBlock<D, W>::kRegisters; ++i) a.r[i] *= b.r[i];
  return a;
}
template <int D, int W>
[[gnu::always_inline]] inline RbfBlock<D, W> operator*(double s, const RbfBlock<D, W>& x) {
  RbfBlock<D, W> b;
  for (int i = 0; i < RbfBlock<D, W>::kRegisters; ++i) b.r[i] = s * x.r[i];
  return b;
}

// A block (or one double) at any double of an array: register by register (one memcpy of a whole
// block would go through the stack), no alignment or aliasing assumption.
template <class B>
[[gnu::always_inline]] inline B rbf_load(const double* p) {
  B v;
  if constexpr (requires { B::kRegisters; }) {
    for (int i = 0; i < B::kRegisters; ++i) __builtin_memcpy(&v.r[i], p + i * B::kRegisterWidth, sizeof v.r[i]);
  } else {
    __builtin_memcpy(&v, p, sizeof v);
  }
  return v;
}
template <class B>
[[gnu::always_inline]] inline void rbf_store(double* p, const B& v) {
  if constexpr (requires { B::kRegisters; }) {
    for (int i = 0; i < B::kRegisters; ++i) __builtin_memcpy(p + i * B::kRegisterWidth, &v.r[i], sizeof v.r[i]);
  } else {
    __builtin_memcpy(p, &v, sizeof v);
  }
}

// u_b = Σ_a gx_a W_ab for the columns b ∈ [b0, b0 + 32) of the window, a in order: four independent
// sums in flight, so the loop is not bound by the latency of one addition.
template <int W>
[[gnu::always_inline]] inline void rbf_column_sums32(const double* __restrict row, std::int64_t n, int m, int b0,
                                                     const double* __restrict gx, double* __restrict u) {
  using B = RbfBlock8<W>;
  const double* r = row + b0;
  B c0 = gx[0] * rbf_load<B>(r), c1 = gx[0] * rbf_load<B>(r + 8);
  B c2 = gx[0] * rbf_load<B>(r + 16), c3 = gx[0] * rbf_load<B>(r + 24);
  for (int a = 1; a < m; ++a) {
    r += n;
    const double g = gx[a];
    c0 += g * rbf_load<B>(r);
    c1 += g * rbf_load<B>(r + 8);
    c2 += g * rbf_load<B>(r + 16);
    c3 += g * rbf_load<B>(r + 24);
  }
  rbf_store(u + b0, c0);
  rbf_store(u + b0 + 8, c1);
  rbf_store(u + b0 + 16, c2);
  rbf_store(u + b0 + 24, c3);
}

// The same for the columns [b0, b0 + width of B).
template <class B>
[[gnu::always_inline]] inline void rbf_column_sums(const double* __restrict row, std::int64_t n, int m, int b0,
                                                   const double* __restrict gx, double* __restrict u) {
  B acc = gx[0] * rbf_load<B>(row + b0);
  for (int a = 1; a < m; ++a) acc += gx[a] * rbf_load<B>(row + a * n + b0);
  rbf_store(u + b0, acc);
}

// θ(p) = Σ_ab gx_a W[(i0 + a)·n + j0 + b] gy_b over the m×m window of the row-major n×n weights w.
// u_b = Σ_a gx_a W_ab is summed over a in order (columns in blocks of 32, 8, 4 and 1: each u_b gets
// the same bits whatever its block); Σ_b u_b gy_b in four interleaved partial sums combined as
// (s0 + s1) + (s2 + s3).
template <int W = kRbfNativeWidth>
[[gnu::always_inline]] inline double rbf_field_value(const double* __restrict w, int n, int m, int i0, int j0,
                                                     const double* __restrict gx, const double* __restrict gy) {
  double u[kRbfMaxWindow];
  const double* row = w + static_cast<std::int64_t>(i0) * n + j0;
  int b = 0;
  for (; b + 32 <= m; b += 32) rbf_column_sums32<W>(row, n, m, b, gx, u);
  for (; b + 8 <= m; b += 8) rbf_column_sums<RbfBlock8<W>>(row, n, m, b, gx, u);
  for (; b + 4 <= m; b += 4) rbf_column_sums<RbfBlock4<W>>(row, n, m, b, gx, u);
  for (; b < m; ++b) {
    double acc = gx[0] * row[b];
    for (int a = 1; a < m; ++a) acc += gx[a] * row[static_cast<std::int64_t>(a) * n + b];
    u[b] = acc;
  }
  RbfBlock4<W> s{};  // the four partial sums s0 … s3 as one block
  b = 0;
  for (; b + 4 <= m; b += 4) s += rbf_load<RbfBlock4<W>>(u + b) * rbf_load<RbfBlock4<W>>(gy + b);
  double t[4];
  rbf_store(t, s);
  for (; b < m; ++b) t[0] += u[b] * gy[b];
  return (t[0] + t[1]) + (t[2] + t[3]);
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

// The compact features' windows packed across lanes (JoystickRbfArrays::window_w / window_z): the
// lanes in chunks of 8, a chunk's m² entries one after the other, 8 lanes each, so a block of 8
// lanes reads one contiguous run of m²·64 bytes whatever H and the lane count (a row per entry
// across all lanes would put 49 streams a lane count apart, which alias in L1 at 256 lanes). Per
// lane the two functions below do the operations of rbf_field_value / rbf_add_score in the same
// order (u_b over a in order, starting from gx_0·W_0b; the four partial sums s_(b mod 4) for
// b < 4⌊m/4⌋, the rest into s0; (s0 + s1) + (s2 + s3)), so every lane gets the bits the per-lane
// functions give it.
inline std::int64_t rbf_packed_index(std::int64_t lane, int m2, int entry) {
  return (lane / 8 * m2 + entry) * 8 + lane % 8;
}
// Doubles a packed window array holds for `lanes` lanes (whole chunks).
inline std::int64_t rbf_packed_size(std::int64_t lanes, int m2) { return (lanes + 7) / 8 * 8 * m2; }

// Lanes [begin, end) as single lanes up to a chunk boundary, whole chunks of 8, single lanes. The
// lambdas passed here must be always-inline: an outlined lambda loses its caller's ISA target and
// computes its blocks at the baseline level (same bits, several times the instructions).
template <class Single, class Block>
[[gnu::always_inline]] inline void rbf_for_lane_blocks(int begin, int end, Single&& single, Block&& block) {
  std::int64_t l = begin;
  for (; l < end && l % 8 != 0; ++l) single(l);
  for (; l + 8 <= end; l += 8) block(l);
  for (; l < end; ++l) single(l);
}

// θ(p) of the lanes [l, l + width of B) (B = RbfBlock8 at a chunk's first lane, or double for one
// lane): u_b in a register summed over a, then into its partial sum.
template <class B>
[[gnu::always_inline]] inline void rbf_window_values_at(std::int64_t l, int m, std::int64_t stride,
                                                        const double* __restrict w, const double* __restrict gx,
                                                        const double* __restrict gy, double* __restrict theta) {
  const double* p = w + rbf_packed_index(l, m * m, 0);  // entry e at p + 8e
  B s[4] = {B{}, B{}, B{}, B{}};                           // +0.0
  const int blocked = m / 4 * 4;
  for (int b = 0; b < m; ++b) {
    B u = rbf_load<B>(gx + l) * rbf_load<B>(p + 8 * b);
    for (int a = 1; a < m; ++a) u += rbf_load<B>(gx + a * stride + l) * rbf_load<B>(p + 8 * (a * m + b));
    s[b < blocked ? b % 4 : 0] += u * rbf_load<B>(gy + b * stride + l);
  }
  rbf_store(theta + l, (s[0] + s[1]) + (s[2] + s[3]));
}

// θ(p) = gxᵀ W gy of lanes [begin, end) from their packed windows; gx, gy are (m × stride) rows.
template <int W = kRbfNativeWidth>
[[gnu::always_inline]] inline void rbf_window_values(int begin, int end, int m, std::int64_t stride,
                                                     const double* __restrict w, const double* __restrict gx,
                                                     const double* __restrict gy, double* __restrict theta) {
  rbf_for_lane_blocks(
      begin, end, [&](std::int64_t l) __attribute__((always_inline)) { rbf_window_values_at<double>(l, m, stride, w, gx, gy, theta); },
      [&](std::int64_t l) __attribute__((always_inline)) { rbf_window_values_at<RbfBlock8<W>>(l, m, stride, w, gx, gy, theta); });
}

// z_ab += (s·gx_a)·gy_b of the lanes [l, l + width of B) on their packed windows.
template <class B>
[[gnu::always_inline]] inline void rbf_window_add_scores_at(std::int64_t l, int m, std::int64_t stride,
                                                            double* __restrict z, const double* __restrict gx,
                                                            const double* __restrict gy, const double* __restrict s) {
  double* p = z + rbf_packed_index(l, m * m, 0);
  const B score = rbf_load<B>(s + l);
  for (int a = 0; a < m; ++a) {
    const B sa = score * rbf_load<B>(gx + a * stride + l);
    for (int b = 0; b < m; ++b) {
      double* r = p + 8 * (a * m + b);
      rbf_store(r, rbf_load<B>(r) + sa * rbf_load<B>(gy + b * stride + l));
    }
  }
}

// z_ab += (s·gx_a)·gy_b of lanes [begin, end) on their packed windows.
template <int W = kRbfNativeWidth>
[[gnu::always_inline]] inline void rbf_window_add_scores(int begin, int end, int m, std::int64_t stride,
                                                         double* __restrict z, const double* __restrict gx,
                                                         const double* __restrict gy, const double* __restrict s) {
  rbf_for_lane_blocks(
      begin, end, [&](std::int64_t l) __attribute__((always_inline)) { rbf_window_add_scores_at<double>(l, m, stride, z, gx, gy, s); },
      [&](std::int64_t l) __attribute__((always_inline)) { rbf_window_add_scores_at<RbfBlock8<W>>(l, m, stride, z, gx, gy, s); });
}

// Elementwise a == b ? x : y, a < b ? x : y and a value in every element, for blocks and single doubles.
template <class B>
[[gnu::always_inline]] inline B rbf_splat(double v) {
  if constexpr (requires { B::kRegisters; }) {
    B b;
    for (int i = 0; i < B::kRegisters; ++i) b.r[i] = typename RbfRegister<B::kRegisterWidth>::type{} + v;
    return b;
  } else {
    return v;
  }
}
enum class RbfCompare { kEqual, kLess, kLessEqual };
template <RbfCompare kCmp, class V>
[[gnu::always_inline]] inline void rbf_select_one(const V& a, const V& b, const V& x, const V& y, V* out) {
  if constexpr (kCmp == RbfCompare::kEqual) *out = a == b ? x : y;
  else if constexpr (kCmp == RbfCompare::kLess) *out = a < b ? x : y;
  else *out = a <= b ? x : y;
}
template <RbfCompare kCmp, class B>
[[gnu::always_inline]] inline B rbf_select(const B& a, const B& b, const B& x, const B& y) {
  B out;
  if constexpr (requires { B::kRegisters; }) {
    for (int i = 0; i < B::kRegisters; ++i) rbf_select_one<kCmp>(a.r[i], b.r[i], x.r[i], y.r[i], &out.r[i]);
  } else {
    rbf_select_one<kCmp>(a, b, x, y, &out);
  }
  return out;
}

// One axis of the recurrence for the lanes [l, l + width of B) (a chunk of 8, or one lane), its
// state in registers: up from t* over the window (0 below t*), down from t* below it, then the
// compact support's cut (kCut; the exact path's test, bit for bit) and the sum in centre order.
template <class B, bool kCut>
[[gnu::always_inline]] inline void rbf_recurrence_axis_at(std::int64_t l, int m, std::int64_t stride,
                                                          const double* __restrict spacing,
                                                          const double* __restrict radius2,
                                                          const double* __restrict first, const double* __restrict x,
                                                          const double* __restrict nearest,
                                                          const double* __restrict anchor,
                                                          const double* __restrict up, const double* __restrict down,
                                                          double* __restrict g, double* __restrict sum) {
  const B at = rbf_load<B>(nearest + l), e0 = rbf_load<B>(anchor + l), zero = rbf_splat<B>(0.0);
  const B floor = rbf_splat<B>(kRbfRecurrenceFloor);
  B value = zero, ratio = zero;
  const B first_up = rbf_load<B>(up + l);
  for (int t = 0; t < m; ++t) {
    const B tv = rbf_splat<B>(t), next = value * ratio;
    value = rbf_select<RbfCompare::kEqual>(tv, at, e0, rbf_select<RbfCompare::kLess>(next, floor, zero, next));
    ratio = rbf_select<RbfCompare::kEqual>(tv, at, first_up, kRbfInvE * ratio);
    rbf_store(g + t * stride + l, rbf_select<RbfCompare::kLess>(tv, at, zero, value));
  }
  value = ratio = zero;
  const B first_down = rbf_load<B>(down + l);
  for (int t = m - 1; t >= 0; --t) {
    const B tv = rbf_splat<B>(t), next = value * ratio;
    value = rbf_select<RbfCompare::kEqual>(tv, at, e0, rbf_select<RbfCompare::kLess>(next, floor, zero, next));
    ratio = rbf_select<RbfCompare::kEqual>(tv, at, first_down, kRbfInvE * ratio);
    double* r = g + t * stride + l;
    rbf_store(r, rbf_select<RbfCompare::kLess>(tv, at, value, rbf_load<B>(r)));
  }
  B total = rbf_load<B>(sum + l);
  const B s = rbf_load<B>(spacing + l), f = rbf_load<B>(first + l), p = rbf_load<B>(x + l);
  const B r2 = rbf_load<B>(radius2 + l), half = rbf_splat<B>(0.5);
  for (int t = 0; t < m; ++t) {
    double* r = g + t * stride + l;
    B e = rbf_load<B>(r);
    if constexpr (kCut) {
      const B c = (f + rbf_splat<B>(t) + half) * s;  // rbf_raw_feature's centre
      const B d = p - c;
      e = rbf_select<RbfCompare::kLessEqual>(d * d, r2, e, zero);
      rbf_store(r, e);
    }
    total += e;
  }
  rbf_store(sum + l, total);
}

// Both axes' raw features (m rows of gx and gy, stride apart) and sums by the recurrence for lanes
// [begin, end); `scratch` holds 2·kRbfRecurrenceRows rows. support > 0: compact support's cut.
template <int W = kRbfNativeWidth>
[[gnu::always_inline]] inline void rbf_recurrence_features(
    int begin, int end, int m, std::int64_t stride, double support, const double* __restrict spacing,
    const double* __restrict inv2w2, const double* __restrict radius2, const double* __restrict first_x,
    const double* __restrict first_y, const double* __restrict x, const double* __restrict y, double* __restrict gx,
    double* __restrict gy, double* __restrict sum_x, double* __restrict sum_y, double* __restrict scratch) {
  double* sx = scratch;  // t*, e_{t*}, first ratio up, first ratio down of each axis
  double* sy = scratch + kRbfRecurrenceRows * stride;
  rbf_recurrence_start(begin, end, m, spacing, inv2w2, radius2, first_x, x, sx, sx + stride, sx + 2 * stride,
                       sx + 3 * stride);
  rbf_recurrence_start(begin, end, m, spacing, inv2w2, radius2, first_y, y, sy, sy + stride, sy + 2 * stride,
                       sy + 3 * stride);
  const auto axes = [&]<class B, bool kCut>(std::int64_t l) __attribute__((always_inline)) {
    rbf_recurrence_axis_at<B, kCut>(l, m, stride, spacing, radius2, first_x, x, sx, sx + stride, sx + 2 * stride,
                                    sx + 3 * stride, gx, sum_x);
    rbf_recurrence_axis_at<B, kCut>(l, m, stride, spacing, radius2, first_y, y, sy, sy + stride, sy + 2 * stride,
                                    sy + 3 * stride, gy, sum_y);
  };
  if (support > 0.0)
    rbf_for_lane_blocks(
        begin, end, [&](std::int64_t l) __attribute__((always_inline)) { axes.template operator()<double, true>(l); },
        [&](std::int64_t l) __attribute__((always_inline)) { axes.template operator()<RbfBlock8<W>, true>(l); });
  else
    rbf_for_lane_blocks(
        begin, end, [&](std::int64_t l) __attribute__((always_inline)) { axes.template operator()<double, false>(l); },
        [&](std::int64_t l) __attribute__((always_inline)) { axes.template operator()<RbfBlock8<W>, false>(l); });
}

// Steps whose dense scores a lane buffers before adding them to z (rbf_add_scores).
inline constexpr int kRbfScoreBatch = 16;

// z_ab += Σ_k (s_k·gx_ka)·gy_kb over `steps` buffered steps of a dense n×n field, k in order: the bits
// of rbf_add_score called once per step, with z read and written once per batch instead of once per
// step. Step k's features are f + 2nk (gx, n values, then gy, n values); its score is s[k]. Tiles of
// W/2 rows × 16 columns stay in registers across the steps (eight registers of sums in flight at
// every W, so AVX2's sixteen registers hold the tile, its gy and a broadcast).
template <int W = kRbfNativeWidth>
[[gnu::always_inline]] inline void rbf_add_scores(double* __restrict z, int n, int steps, const double* __restrict f,
                                                  const double* __restrict s) {
  using B8 = RbfBlock8<W>;
  using B4 = RbfBlock4<W>;
  constexpr int kRows = W / 2;
  double sgx[kRbfScoreBatch * kRbfMaxWindow];  // s_k·gx_ka, as rbf_add_score forms it
  for (int k = 0; k < steps; ++k)
    for (int a = 0; a < n; ++a) sgx[k * n + a] = s[k] * f[2 * k * n + a];
  const double* gy = f + n;
  const std::int64_t two_n = 2 * static_cast<std::int64_t>(n);
  int b = 0;
  for (; b + 16 <= n; b += 16) {
    int a = 0;
    for (; a + kRows <= n; a += kRows) {
      double* r = z + static_cast<std::int64_t>(a) * n + b;
      B8 c[2 * kRows];
      for (int i = 0; i < kRows; ++i) {
        c[2 * i] = rbf_load<B8>(r + i * n);
        c[2 * i + 1] = rbf_load<B8>(r + i * n + 8);
      }
      for (int k = 0; k < steps; ++k) {
        const B8 g0 = rbf_load<B8>(gy + k * two_n + b), g1 = rbf_load<B8>(gy + k * two_n + b + 8);
        const double* sa = sgx + k * n + a;
        for (int i = 0; i < kRows; ++i) {
          c[2 * i] += sa[i] * g0;
          c[2 * i + 1] += sa[i] * g1;
        }
      }
      for (int i = 0; i < kRows; ++i) {
        rbf_store(r + i * n, c[2 * i]);
        rbf_store(r + i * n + 8, c[2 * i + 1]);
      }
    }
    for (; a < n; ++a) {
      double* r = z + static_cast<std::int64_t>(a) * n + b;
      B8 c0 = rbf_load<B8>(r), c1 = rbf_load<B8>(r + 8);
      for (int k = 0; k < steps; ++k) {
        c0 += sgx[k * n + a] * rbf_load<B8>(gy + k * two_n + b);
        c1 += sgx[k * n + a] * rbf_load<B8>(gy + k * two_n + b + 8);
      }
      rbf_store(r, c0);
      rbf_store(r + 8, c1);
    }
  }
  for (; b + 4 <= n; b += 4) {  // column blocks of four
    for (int a = 0; a < n; ++a) {
      double* r = z + static_cast<std::int64_t>(a) * n + b;
      B4 c = rbf_load<B4>(r);
      for (int k = 0; k < steps; ++k) c += sgx[k * n + a] * rbf_load<B4>(gy + k * two_n + b);
      rbf_store(r, c);
    }
  }
  for (; b < n; ++b) {
    for (int a = 0; a < n; ++a) {
      double c = z[static_cast<std::int64_t>(a) * n + b];
      for (int k = 0; k < steps; ++k) c += sgx[k * n + a] * gy[k * two_n + b];
      z[static_cast<std::int64_t>(a) * n + b] = c;
    }
  }
}

#if defined(__clang__)
#pragma clang diagnostic pop
#elif defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

}  // namespace hmco
