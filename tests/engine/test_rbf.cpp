// The rbf family on the vector path (engine/policy/rbf_field.hpp, engine/MODEL.md §6.1): the vector
// exp, the kernels bit-identical across ISA levels and to the scalar reference (the blocked field
// value and the batched dense scores to the plain loops they replaced), the score against
// finite differences (dense and compact support), the reassociation bound against the scalar path
// it replaced (per step and over whole runs), and the truncation bound of compact support.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include "engine/fast_math.hpp"
#include "engine/isa.hpp"
#include "engine/policy/angle_policy.hpp"
#include "engine/policy/rbf_field.hpp"
#include "engine/policy/score_rows.hpp"
#include "engine/rng.hpp"
#include "engine/runner.hpp"
#include "engine/scenarios/joystick/joystick_kernel.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "record_compare.hpp"
#include "study_fixtures.hpp"

namespace hmco {
namespace {

constexpr double kU = 0x1p-53;  // unit roundoff of double

double uniform(std::uint64_t stream, std::uint64_t i, int word = 0) {
  return uniform_open(draw_block(77, stream, i, DrawPurpose::kStep0)[word]);
}

TEST(FastMath, ExpWithinAnUlpOfLibm) {
  for (std::uint32_t i = 0; i < 400000; ++i) {
    // Half the draws in the features' range [−n²/2, 0], the rest over the whole clamp range.
    const double x = i % 2 ? -512.0 * uniform(1, i) : -708.0 + 1417.0 * uniform(2, i);
    const double ref = std::exp(x);
    ASSERT_LE(std::fabs(exp_bounded(x) - ref), 2 * 0x1p-52 * ref) << x;
  }
  EXPECT_EQ(exp_bounded(0.0), 1.0);
  EXPECT_EQ(exp_bounded(-800.0), exp_bounded(-708.0));  // clamped: a normal number, not 0
  EXPECT_TRUE(std::isnan(exp_bounded(std::nan(""))));
}

// sincos_radians as it was (std::clamp, then the fraction by an int64 cast): the reduction that
// replaced it (no conversion, so its loops vectorise) must give its bits for every angle.
void sincos_radians_by_cast(double angle, double* sine, double* cosine) {
  double turns = std::clamp(angle * (0.5 / std::numbers::pi), -0x1p52, 0x1p52);
  turns -= static_cast<double>(static_cast<std::int64_t>(turns));
  turns += turns < 0.0 ? 1.0 : 0.0;
  turns = turns >= 1.0 ? 0.0 : turns;
  sincos_turns(turns, sine, cosine);
}

TEST(FastMath, SincosRadiansReductionKeepsTheBitsOfTheIntegerCast) {
  std::vector<double> angles = {0.0, -0.0, 1e-300, -1e-300, -1e-17, -4e-16, 2 * std::numbers::pi,
                                -2 * std::numbers::pi, std::numbers::pi, -std::numbers::pi, 1e6, -1e6,
                                0x1p51 * 2 * std::numbers::pi, -0x1p51 * 2 * std::numbers::pi, 0x1p52 * 6.3, -0x1p52 * 6.3,
                                0x1p60, -0x1p60, 1e300, -1e300, std::numeric_limits<double>::infinity(),
                                -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min()};
  for (int k = -40; k <= 40; ++k) {  // whole and half turns, and their neighbours
    for (double turns : {k * 0.5, k * 0.25}) {
      const double a = turns * 2 * std::numbers::pi;
      angles.insert(angles.end(), {a, std::nextafter(a, 1e300), std::nextafter(a, -1e300)});
    }
  }
  for (int e = 40; e <= 60; ++e)  // |turns| around 2⁵¹–2⁵³, where the rounding trick's range ends
    for (double m : {1.0, 1.25, 1.5, 1.75, 1.9999999999999998}) {
      const double t = std::ldexp(m, e);
      for (double v : {t, t + 0.5, t - 0.5, -t, -t - 0.5}) angles.push_back(v * 2 * std::numbers::pi);
    }
  for (std::uint32_t i = 0; i < 200000; ++i) {
    const double u = uniform(5, i);
    angles.push_back(i % 3 == 0 ? (u - 0.5) * 40.0 : (i % 3 == 1 ? (u - 0.5) * 1e-12 : std::ldexp(u - 0.5, static_cast<int>(i % 120))));
  }
  for (double a : angles) {
    double s0, c0, s1, c1;
    sincos_radians_by_cast(a, &s0, &c0);
    sincos_radians(a, &s1, &c1);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(s0), std::bit_cast<std::uint64_t>(s1)) << "sin, angle " << a;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(c0), std::bit_cast<std::uint64_t>(c1)) << "cos, angle " << a;
  }
  double s, c;  // NaN stays NaN (the cast of NaN it replaces was undefined)
  sincos_radians(std::numeric_limits<double>::quiet_NaN(), &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
}

TEST(RbfField, WindowStartHoldsEveryCentreWithinTheSupport) {
  for (int n : {1, 3, 16, 32})
    for (double r : {1.0, 1.5, 2.0, 3.7, 40.0}) {
      const int m = rbf_window(n, r);
      const double spacing = rbf_spacing(n, 70.0);
      for (int i = 0; i < 2000; ++i) {
        const double x = i == 0 ? 0.0 : (i == 1 ? 70.0 : 70.0 * uniform(3, i));
        const int first = static_cast<int>(rbf_window_start(spacing, r, n, m, x));
        ASSERT_GE(first, 0);
        ASSERT_LE(first + m, n);
        int kept = 0;
        for (int c = 0; c < n; ++c) {
          const bool within = std::fabs(x - (c + 0.5) * spacing) <= r * spacing;
          if (within) {
            ASSERT_TRUE(c >= first && c < first + m) << "n " << n << " R " << r << " x " << x << " c " << c;
          }
          kept += within;
        }
        ASSERT_GE(kept, 1);
      }
    }
}

// Central difference of the separable family's log π in w_h (as test_angle_policy.cpp).
void check_separable_fd(int n, double support) {
  const int h_count = n * n;
  const double screen = 70.0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<double> w(h_count);
    for (int h = 0; h < h_count; ++h) w[h] = 3.0 * (uniform(10 + trial, h) - 0.5);
    const Vec2 p{screen * uniform(4, trial, 0), screen * uniform(4, trial, 1)};
    const double angle = 6.283 * uniform(4, trial, 2);
    const Vec2 d{std::cos(angle), std::sin(angle)};
    const Vec2 a{2.0 * uniform(4, trial, 3) - 1.0, 2.0 * uniform(5, trial, 0) - 1.0};
    const double beta = 2.0 * uniform(5, trial, 1);
    const double sigma = 0.05 + uniform(5, trial, 2);
    std::vector<double> grad(h_count);
    rbf_separable_grad_log_density(w.data(), n, support, screen, p, beta, d, a, sigma, grad.data());
    for (int h = 0; h < h_count; ++h) {
      const double eps = 1e-5;
      std::vector<double> up = w, down = w;
      up[h] += eps;
      down[h] -= eps;
      const double fd = (rbf_separable_log_density(up.data(), n, support, screen, p, beta, d, a, sigma) -
                         rbf_separable_log_density(down.data(), n, support, screen, p, beta, d, a, sigma)) /
                        (2 * eps);
      ASSERT_LT(std::fabs(grad[h] - fd) / std::max(1.0, std::fabs(fd)), 1e-6)
          << "n " << n << " R " << support << " trial " << trial << " h " << h;
    }
  }
}

TEST(RbfField, DenseScoreMatchesFiniteDifferences) {
  check_separable_fd(1, 0.0);
  check_separable_fd(3, 0.0);
}
TEST(RbfField, CompactScoreMatchesFiniteDifferences) {
  check_separable_fd(8, 1.0);
  check_separable_fd(8, 2.5);
}

// The separable features and field against the scalar path they replaced (rbf_features, a
// sequential Σ_h w_h φ_h, std::exp). First-order worst-case bounds, u = 2⁻⁵³:
//   features  |gx_i·gy_j − φ_ij| ≤ (2n + 12)·u·φ_ij (+1e-300 where φ underflows)       (exp ≤ 2u each, the axis sums ≤ n·u,
//                                                           the division and products u each)
//   field     |θ_new − θ_old| ≤ (H + 7n + 24)·u·Σ_h |w_h| φ_h   (old: the sequential sum ≤ H·u;
//                                                           new: u_b ≤ n·u, the 4-way sum ≤ (n/4 + 2)·u)
TEST(RbfField, SeparableEqualsTheDenseScalarPathWithinReassociation) {
  double worst_feature = 0, worst_field = 0;
  for (int n : {1, 2, 5, 16, 32}) {
    const int h_count = n * n;
    std::vector<double> phi(h_count), w(h_count);
    for (int trial = 0; trial < 300; ++trial) {
      for (int h = 0; h < h_count; ++h) w[h] = 4.0 * (uniform(20 + trial, h) - 0.5) + (trial % 3 == 0 ? 1.0 : 0.0);
      const double x = trial < 2 ? 70.0 * trial : 70.0 * uniform(6, trial, 0), y = 70.0 * uniform(6, trial, 1);
      rbf_features(n, 70.0, x, y, phi.data());
      RbfWindows f;
      rbf_separable_features(n, 0.0, 70.0, x, y, &f);
      ASSERT_EQ(f.m, n);
      double old_theta = 0, abs_sum = 0;
      for (int h = 0; h < h_count; ++h) {
        old_theta += w[h] * phi[h];
        abs_sum += std::fabs(w[h]) * phi[h];
      }
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          // Far corners underflow (φ ~ e^−992 at n = 32): there only the absolute error is defined.
          const double diff = std::fabs(f.gx[i] * f.gy[j] - phi[i * n + j]);
          if (phi[i * n + j] > 1e-290) worst_feature = std::max(worst_feature, diff / (kU * phi[i * n + j] * (2 * n + 12)));
          ASSERT_LE(diff, (2 * n + 12) * kU * phi[i * n + j] + 1e-300) << "n " << n << " i " << i << " j " << j;
        }
      const double new_theta = rbf_separable_field(w.data(), n, 0.0, 70.0, {x, y});
      const double err = std::fabs(new_theta - old_theta) / (kU * abs_sum);
      worst_field = std::max(worst_field, err / (h_count + 7 * n + 24));
      ASSERT_LE(err, h_count + 7 * n + 24) << "n " << n << " trial " << trial;
    }
  }
  std::printf("largest error / bound: features %.3f, field %.3f\n", worst_feature, worst_field);
}

// Compact support R (grid spacings) against dense features, same W: truncating and renormalising
// each axis moves at most a mass δ_x (δ_y) of that axis' distribution, so the joint moves at most
// δ_x + δ_y, and θ(p), an average of W under it, by at most (δ_x + δ_y)·(max W − min W), with
// δ ≤ 2 e^{1/8} Σ_{k≥0} e^{−(R+k)²/2} (dropped centres lie beyond R spacings on either side, one spacing
// apart; the kept sum is ≥ e^{−1/8}, a centre within half a spacing). engine/MODEL.md §6.1 gives the values.
double truncation_delta(double r) {
  double tail = 0;
  for (int k = 0; k < 64; ++k) tail += std::exp(-(r + k) * (r + k) / 2);
  return 2.0 * std::exp(0.125) * tail;
}

TEST(RbfField, CompactSupportTruncationIsBounded) {
  for (int n : {8, 16, 32})
    for (double r : {1.0, 1.5, 2.0, 3.0, 4.0}) {
      const int h_count = n * n;
      std::vector<double> w(h_count);
      double worst = 0;
      for (int trial = 0; trial < 200; ++trial) {
        double lo = 1e300, hi = -1e300;
        for (int h = 0; h < h_count; ++h) {
          w[h] = trial % 2 ? 3.0 * (uniform(30 + trial, h) - 0.5) : (h % 2 ? 1.0 : -1.0);  // random, checkerboard
          lo = std::min(lo, w[h]);
          hi = std::max(hi, w[h]);
        }
        const Vec2 p{70.0 * uniform(7, trial, 0), 70.0 * uniform(7, trial, 1)};
        const double dense = rbf_separable_field(w.data(), n, 0.0, 70.0, p);
        const double compact = rbf_separable_field(w.data(), n, r, 70.0, p);
        const double bound = 2.0 * truncation_delta(r) * (hi - lo) + 1e-12;
        worst = std::max(worst, std::fabs(compact - dense) / bound);
        ASSERT_LE(std::fabs(compact - dense), bound) << "n " << n << " R " << r;
      }
      if (n == 32) std::printf("R %.1f: δ(R) = %.3g, largest |Δθ| / bound %.3f\n", r, truncation_delta(r), worst);
    }
}

// The rbf kernels' scratch and outputs for `lanes` lanes of an n×n grid (z starts at 0.25).
struct RbfOutputs {
  RbfOutputs(int lanes, int n)
      : spacing(lanes), inv2w2(lanes), radius2(lanes), sum_x(lanes), sum_y(lanes), psi(lanes), first_x(lanes),
        first_y(lanes), gx(static_cast<std::size_t>(n) * lanes), gy(static_cast<std::size_t>(n) * lanes),
        cos_psi(lanes), sin_psi(lanes), z(static_cast<std::size_t>(lanes) * n * n, 0.25),
        window_w(rbf_packed_size(lanes, n * n)), window_z(window_w.size()), window_x(lanes, -1.0),
        window_y(lanes, -1.0), window_scratch(lanes), touched(lanes, n, n) {}
  // Compact features (window < grid) also need the packed windows (JoystickRbfArrays::window_w).
  void attach(JoystickRbfArrays* k) {
    if (k->window < k->grid) {
      k->window_w = window_w.data();
      k->window_z = window_z.data();
      k->window_x = window_x.data();
      k->window_y = window_y.data();
      k->window_scratch = window_scratch.data();
      k->touched = &touched;
    }
    k->spacing = spacing.data();
    k->inv_two_width2 = inv2w2.data();
    k->radius2 = radius2.data();
    k->sum_x = sum_x.data();
    k->sum_y = sum_y.data();
    k->psi = psi.data();
    k->first_x = first_x.data();
    k->first_y = first_y.data();
    k->gx = gx.data();
    k->gy = gy.data();
    k->cos_psi = cos_psi.data();
    k->sin_psi = sin_psi.data();
    k->score = z.data();
  }
  std::vector<double> spacing, inv2w2, radius2, sum_x, sum_y, psi, first_x, first_y, gx, gy, cos_psi, sin_psi, z;
  std::vector<double> window_w, window_z, window_x, window_y, window_scratch;
  ScoreRows touched;
};

// The kernels' inputs, one lane per entry (seed 3; no human noise, no step score yet).
JoystickRbfArrays rbf_inputs(int n, double support, const std::vector<std::uint64_t>& stream,
                             const std::vector<std::uint64_t>& position, const std::vector<double>& twist,
                             const std::vector<double>& delta, const std::vector<double>& kind,
                             const std::vector<double>& side, const std::vector<double>& x,
                             const std::vector<double>& y, const std::vector<double>& w) {
  JoystickRbfArrays k;
  k.grid = n;
  k.window = rbf_window(n, support);
  k.support = support;
  k.stride = static_cast<int>(stream.size());
  k.seed = 3;
  k.stream = stream.data();
  k.position = position.data();
  k.twist = twist.data();
  k.twist_delta = delta.data();
  k.twist_kind = kind.data();
  k.screen = side.data();
  k.cursor_x = x.data();
  k.cursor_y = y.data();
  k.weights = w.data();
  return k;
}

// The two kernels at every ISA level: same bits as each other and as the scalar reference.
TEST(Isa, RbfKernelsAreBitIdenticalAcrossLevelsAndToTheReference) {
  const int lanes = 203;  // odd: vector bodies and scalar tails both run
  for (auto [n, support] : {std::pair{1, 0.0}, std::pair{5, 0.0}, std::pair{16, 2.5}, std::pair{6, 1.0}}) {
    const int h_count = n * n;
    std::vector<std::uint64_t> stream(lanes), position(lanes);
    std::vector<double> noise(lanes), twist(lanes), delta(lanes), kind(lanes), side(lanes), x(lanes), y(lanes),
        w(static_cast<std::size_t>(lanes) * h_count), step_score(lanes);
    for (int l = 0; l < lanes; ++l) {
      stream[l] = 31u * l;
      position[l] = 1000u + l;
      noise[l] = l % 3 ? 0.1 : 0.0;
      twist[l] = 2.0 * uniform(8, l, 0) - 1.0;
      delta[l] = uniform(8, l, 1);
      kind[l] = l % 3;
      side[l] = l % 4 ? 70.0 : 10.0;
      x[l] = l % 7 == 0 ? 0.0 : side[l] * uniform(8, l, 2);
      y[l] = l % 11 == 0 ? side[l] : side[l] * uniform(8, l, 3);
      step_score[l] = 2.0 * uniform(9, l, 0) - 1.0;
      for (int h = 0; h < h_count; ++h) w[static_cast<std::size_t>(l) * h_count + h] = 2.0 * uniform(40 + l, h) - 1.0;
    }
    std::vector<std::vector<double>> outputs;
    for (Isa isa : {Isa::kBaseline, Isa::kAvx2, Isa::kAvx512}) {
      if (!isa_supported(isa)) continue;
      RbfOutputs out(lanes, n);
      JoystickRbfArrays k = rbf_inputs(n, support, stream, position, twist, delta, kind, side, x, y, w);
      k.human_noise = noise.data();
      k.step_score = step_score.data();
      out.attach(&k);
      joystick_rbf_prepare_kernel(isa, k, 0, lanes);
      joystick_rbf_score_kernel(isa, k, 0, lanes);
      joystick_rbf_flush_kernel(isa, k, 0, lanes);  // compact: the packed z entries back into z
      for (int l = 0; l < lanes; ++l) {  // the scalar reference, lane by lane
        const double theta_p = rbf_separable_field(w.data() + static_cast<std::size_t>(l) * h_count, n, support,
                                                   side[l], {x[l], y[l]});
        RbfWindows f;
        rbf_separable_features(n, support, side[l], x[l], y[l], &f);
        std::vector<double> zr(h_count, 0.25);
        rbf_add_score(zr.data(), n, f.m, f.i0, f.j0, f.gx, f.gy, step_score[l]);
        ASSERT_EQ(std::memcmp(zr.data(), out.z.data() + static_cast<std::size_t>(l) * h_count, h_count * sizeof(double)), 0)
            << isa_name(isa) << " n " << n << " lane " << l;
        const double linear = twist[l] + delta[l] * x[l] / side[l];
        const double half = 0.5 * side[l];
        const double r =
            std::sqrt((x[l] - half) * (x[l] - half) + (y[l] - half) * (y[l] - half)) / (half * std::numbers::sqrt2);
        double base = kind[l] == 1 ? linear : (kind[l] == 2 ? twist[l] + delta[l] * r : twist[l]);
        const auto b = draw_block(3, stream[l], position[l], DrawPurpose::kStep0);
        base = base + noise[l] * (2.0 * uniform_open(b[2]) - 1.0);
        ASSERT_EQ(out.psi[l], base - theta_p) << isa_name(isa) << " n " << n << " lane " << l;
      }
      std::vector<double> all;
      for (const auto* v : {&out.psi, &out.first_x, &out.first_y, &out.gx, &out.gy, &out.cos_psi, &out.sin_psi, &out.z})
        all.insert(all.end(), v->begin(), v->end());
      outputs.push_back(all);
    }
    for (std::size_t l = 1; l < outputs.size(); ++l)
      EXPECT_EQ(std::memcmp(outputs[0].data(), outputs[l].data(), outputs[0].size() * sizeof(double)), 0)
          << "level " << l << " differs from baseline, n " << n;
  }
}

// agents.<name>.rbf_features = "recurrence" against the exact features (engine/MODEL.md §6.1's
// bound, u = 2⁻⁵³): per lane and axis Σ_t |g̃_t − g_t| ≤ (150 + 26n)·u, and |θ̃(p) − θ(p)| ≤
// (312 + 60n)·u·max|W|, for dense and compact features, cursors at the walls, inside and on
// centres; the recurrence gives the same bits at every ISA level, and not those of the exact path.
TEST(Isa, RecurrenceFeaturesStayWithinTheirBoundOfTheExactOnes) {
  const int lanes = 29;  // chunks of 8 and single lanes
  const double u = 0x1p-53;
  double overall_g = 0.0, overall_theta = 0.0;
  for (int n : {2, 3, 5, 8, 16, 17, 32, 33, kRbfMaxWindow}) {
    for (double support : {0.0, 1.0, 3.0, 5.0}) {
      const int h_count = n * n;
      std::vector<std::uint64_t> stream(lanes), position(lanes);
      std::vector<double> twist(lanes, 0.0), delta(lanes, 0.0), kind(lanes, 0.0), side(lanes), x(lanes), y(lanes),
          w(static_cast<std::size_t>(lanes) * h_count);
      double w_max = 0.0;
      for (int l = 0; l < lanes; ++l) {
        side[l] = l % 5 ? 70.0 : 3.0;
        const double spacing = side[l] / n;
        x[l] = l % 7 == 0 ? 0.0 : (l % 7 == 1 ? side[l] : side[l] * uniform(12, l + n, 0));
        y[l] = l % 9 == 2 ? (l % n + 0.5) * spacing : side[l] * uniform(12, l + n, 1);  // on a centre
        for (int h = 0; h < h_count; ++h) {
          w[static_cast<std::size_t>(l) * h_count + h] = 3.0 * uniform(13 + l, h) - 1.0;
          w_max = std::max(w_max, std::fabs(w[static_cast<std::size_t>(l) * h_count + h]));
        }
      }
      std::vector<double> recurrence_rows(static_cast<std::size_t>(2 * kRbfRecurrenceRows) * lanes);
      RbfOutputs exact(lanes, n);
      JoystickRbfArrays ke = rbf_inputs(n, support, stream, position, twist, delta, kind, side, x, y, w);
      ke.twist_kind = nullptr;
      exact.attach(&ke);
      joystick_rbf_prepare_kernel(Isa::kBaseline, ke, 0, lanes);
      const int m = ke.window;
      std::vector<double> first;  // the recurrence's outputs at the first level, for the others
      double worst_g = 0.0, worst_theta = 0.0;
      for (Isa isa : {Isa::kBaseline, Isa::kAvx2, Isa::kAvx512}) {
        if (!isa_supported(isa)) continue;
        RbfOutputs rec(lanes, n);
        JoystickRbfArrays kr = rbf_inputs(n, support, stream, position, twist, delta, kind, side, x, y, w);
        kr.twist_kind = nullptr;
        rec.attach(&kr);
        kr.recurrence = recurrence_rows.data();
        joystick_rbf_prepare_kernel(isa, kr, 0, lanes);
        std::vector<double> all;
        for (const auto* v : {&rec.psi, &rec.gx, &rec.gy}) all.insert(all.end(), v->begin(), v->end());
        if (first.empty()) first = all;
        ASSERT_EQ(std::memcmp(first.data(), all.data(), all.size() * sizeof(double)), 0) << isa_name(isa) << " n " << n;
        for (int l = 0; l < lanes; ++l) {
          ASSERT_EQ(rec.first_x[l], exact.first_x[l]);
          for (const auto* g : {&rec.gx, &rec.gy}) {
            const auto& e = g == &rec.gx ? exact.gx : exact.gy;
            double l1 = 0.0;
            for (int t = 0; t < m; ++t) {
              const std::size_t i = static_cast<std::size_t>(t) * lanes + l;
              l1 += std::fabs((*g)[i] - e[i]);
              if (e[i] == 0.0) {
                ASSERT_EQ((*g)[i], 0.0) << "the support's cut, n " << n << " t " << t;
              }
            }
            worst_g = std::max(worst_g, l1 / ((150.0 + 26.0 * n) * u));
          }
          worst_theta = std::max(worst_theta, std::fabs(rec.psi[l] - exact.psi[l]) / ((312.0 + 60.0 * n) * u * w_max));
        }
      }
      ASSERT_LE(worst_g, 1.0) << "n " << n << " R " << support;
      ASSERT_LE(worst_theta, 1.0) << "n " << n << " R " << support;
      if (n >= 8) {  // at n ≥ 8 the products round differently from the exponentials somewhere
        ASSERT_GT(worst_g, 0.0) << "the recurrence did not run, n " << n << " R " << support;
      }
      overall_g = std::max(overall_g, worst_g);
      overall_theta = std::max(overall_theta, worst_theta);
    }
  }
  std::printf("largest Σ|Δg| / bound %.3g, |Δθ| / bound %.3g\n", overall_g, overall_theta);
}

// rbf_field_value's blocked columns (32, 8, 4, 1 wide) against the plain loops they replaced: u_b
// summed over rows in order, then the four interleaved partial sums. Same bits for every window.
double field_value_plain(const double* w, int n, int m, int i0, int j0, const double* gx, const double* gy) {
  double u[kRbfMaxWindow];
  const double* row = w + static_cast<std::int64_t>(i0) * n + j0;
  for (int b = 0; b < m; ++b) u[b] = gx[0] * row[b];
  for (int a = 1; a < m; ++a)
    for (int b = 0; b < m; ++b) u[b] += gx[a] * row[static_cast<std::int64_t>(a) * n + b];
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

TEST(RbfField, BlockedFieldValueEqualsThePlainLoops) {
  for (int n : {1, 2, 3, 4, 5, 7, 8, 9, 12, 16, 17, 31, 32, 33, 40, 64}) {
    std::vector<double> w(static_cast<std::size_t>(n) * n);
    for (std::size_t h = 0; h < w.size(); ++h) w[h] = 2.0 * uniform(50 + n, h) - 1.0;
    for (int m : {1, 3, 4, 7, 8, 11, 32, 33, n}) {
      if (m > n) continue;
      double gx[kRbfMaxWindow], gy[kRbfMaxWindow];
      for (int t = 0; t < m; ++t) {
        gx[t] = uniform(60 + m, t, 0);
        gy[t] = uniform(60 + m, t, 1);
      }
      for (int i0 : {0, n - m})
        for (int j0 : {0, (n - m) / 2}) {
          const double plain = field_value_plain(w.data(), n, m, i0, j0, gx, gy);
          const double blocked[] = {rbf_field_value<2>(w.data(), n, m, i0, j0, gx, gy),  // every register width
                                    rbf_field_value<4>(w.data(), n, m, i0, j0, gx, gy),
                                    rbf_field_value<8>(w.data(), n, m, i0, j0, gx, gy)};
          for (const double& v : blocked)
            ASSERT_EQ(std::memcmp(&v, &plain, sizeof(double)), 0)
                << "n " << n << " m " << m << " i0 " << i0 << " width " << 2 * (1 << (&v - blocked));
        }
    }
  }
}

// rbf_add_scores (a batch of buffered steps, z read once) against rbf_add_score once per step:
// the same bits for every grid size up to the largest (blocked rows and columns, and their tails),
// batch length and register width (its row tiles are W/2 rows).
template <int W>
void expect_batched_scores_equal_one_update_per_step() {
  for (int n : {2, 3, 4, 5, 7, 8, 9, 12, 15, 16, 17, 20, 31, 32, 33, 63, kRbfMaxWindow}) {
    const int h_count = n * n;
    for (int steps : {1, 2, 5, kRbfScoreBatch - 1, kRbfScoreBatch}) {
      std::vector<double> f(static_cast<std::size_t>(steps) * 2 * n), s(steps), z(h_count), zr(h_count);
      for (std::size_t i = 0; i < f.size(); ++i) f[i] = uniform(70 + n, i, steps % 4);
      for (int k = 0; k < steps; ++k) s[k] = 4.0 * uniform(71, k, n % 4) - 2.0;
      for (int h = 0; h < h_count; ++h) z[h] = zr[h] = uniform(72, h) - 0.5;
      rbf_add_scores<W>(z.data(), n, steps, f.data(), s.data());
      for (int k = 0; k < steps; ++k)
        rbf_add_score(zr.data(), n, n, 0, 0, f.data() + 2 * k * n, f.data() + 2 * k * n + n, s[k]);
      ASSERT_EQ(std::memcmp(z.data(), zr.data(), h_count * sizeof(double)), 0)
          << "n " << n << " steps " << steps << " width " << W;
    }
  }
}
TEST(RbfField, BatchedScoresEqualOneUpdatePerStep) {
  expect_batched_scores_equal_one_update_per_step<2>();
  expect_batched_scores_equal_one_update_per_step<4>();
  expect_batched_scores_equal_one_update_per_step<8>();
}

// Dense features buffer their scores in the kernel (JoystickRbfArrays::step_features): over more
// steps than a batch, flushed at the end, z and ψ of every lane get the scalar reference's bits,
// at every ISA level.
TEST(Isa, BufferedDenseScoresEqualTheReferenceStepByStep) {
  const int lanes = 13;  // one vector body and a tail at every width
  for (int n : {2, 5, 8, 17, 32}) {
    const int h_count = n * n;
    for (int steps : {1, kRbfScoreBatch, 2 * kRbfScoreBatch + 3}) {
      std::vector<std::uint64_t> stream(lanes), position(lanes);
      std::vector<double> twist(lanes), delta(lanes, 0.0), kind(lanes, 0.0), side(lanes, 70.0),
          w(static_cast<std::size_t>(lanes) * h_count);
      for (int l = 0; l < lanes; ++l) {
        twist[l] = 2.0 * uniform(8, l, 0) - 1.0;
        for (int h = 0; h < h_count; ++h) w[static_cast<std::size_t>(l) * h_count + h] = 2.0 * uniform(40 + l, h) - 1.0;
      }
      std::vector<double> reference(static_cast<std::size_t>(lanes) * h_count, 0.25);
      bool make_reference = true;  // the reference is built during the first level's steps
      for (Isa isa : {Isa::kBaseline, Isa::kAvx2, Isa::kAvx512}) {
        if (!isa_supported(isa)) continue;
        std::vector<double> x(lanes), y(lanes), step_score(lanes),
            features(static_cast<std::size_t>(lanes) * kRbfScoreBatch * 2 * n), scores(lanes * kRbfScoreBatch);
        std::vector<int> buffered(lanes, 0);
        RbfOutputs out(lanes, n);
        JoystickRbfArrays k = rbf_inputs(n, 0.0, stream, position, twist, delta, kind, side, x, y, w);
        k.step_score = step_score.data();
        out.attach(&k);
        k.step_features = features.data();
        k.step_scores = scores.data();
        k.buffered = buffered.data();
        for (int step = 0; step < steps; ++step) {
          for (int l = 0; l < lanes; ++l) {
            x[l] = 70.0 * uniform(90 + step, l, 0);
            y[l] = 70.0 * uniform(90 + step, l, 1);
            step_score[l] = 2.0 * uniform(91 + step, l, 2) - 1.0;
          }
          joystick_rbf_prepare_kernel(isa, k, 0, lanes);
          joystick_rbf_score_kernel(isa, k, 0, lanes);
          for (int l = 0; l < lanes; ++l) {
            ASSERT_LT(buffered[l], kRbfScoreBatch);
            const double* wl = w.data() + static_cast<std::size_t>(l) * h_count;
            ASSERT_EQ(out.psi[l], twist[l] - rbf_separable_field(wl, n, 0.0, 70.0, {x[l], y[l]}))
                << isa_name(isa) << " n " << n << " step " << step << " lane " << l;
            if (!make_reference) continue;
            RbfWindows f;
            rbf_separable_features(n, 0.0, 70.0, x[l], y[l], &f);
            rbf_add_score(reference.data() + static_cast<std::size_t>(l) * h_count, n, f.m, f.i0, f.j0, f.gx, f.gy,
                          step_score[l]);
          }
        }
        joystick_rbf_flush_kernel(isa, k, 0, lanes);
        for (int l = 0; l < lanes; ++l) ASSERT_EQ(buffered[l], 0);
        ASSERT_EQ(std::memcmp(out.z.data(), reference.data(), out.z.size() * sizeof(double)), 0)
            << isa_name(isa) << " n " << n << " steps " << steps;
        make_reference = false;
      }
    }
  }
}

// Compact features on packed windows (JoystickRbfArrays::window_w): cursors that walk, sometimes
// by more than a spacing and sometimes by a jump across the screen, so windows stay, move by one
// centre and move far; a flush in the middle (the window stays packed). ψ at every step and z at
// the end get the scalar reference's bits at every ISA level, and every entry of z that changed
// lies in the touched rows (engine/policy/score_rows.hpp).
TEST(Isa, PackedCompactWindowsEqualTheReferenceAsTheyMove) {
  const int lanes = 13;
  for (auto [n, support] : {std::pair{8, 1.0}, std::pair{17, 2.0}, std::pair{64, 3.0}, std::pair{40, 5.0}}) {
    const int h_count = n * n, steps = 40;
    std::vector<std::uint64_t> stream(lanes), position(lanes);
    std::vector<double> twist(lanes), delta(lanes, 0.0), kind(lanes, 0.0), side(lanes, 70.0),
        w(static_cast<std::size_t>(lanes) * h_count);
    for (int l = 0; l < lanes; ++l) {
      twist[l] = 2.0 * uniform(8, l, 0) - 1.0;
      for (int h = 0; h < h_count; ++h) w[static_cast<std::size_t>(l) * h_count + h] = 2.0 * uniform(40 + l, h) - 1.0;
    }
    std::vector<double> reference(static_cast<std::size_t>(lanes) * h_count, 0.25);
    bool make_reference = true;
    for (Isa isa : {Isa::kBaseline, Isa::kAvx2, Isa::kAvx512}) {
      if (!isa_supported(isa)) continue;
      std::vector<double> x(lanes, 35.0), y(lanes, 35.0), step_score(lanes);
      RbfOutputs out(lanes, n);
      JoystickRbfArrays k = rbf_inputs(n, support, stream, position, twist, delta, kind, side, x, y, w);
      ASSERT_LT(k.window, n);
      k.twist_kind = nullptr;  // every lane uniform: β(p) = β₀ without the fields' arithmetic
      k.step_score = step_score.data();
      out.attach(&k);
      for (int l = 0; l < lanes; ++l) out.touched.clear(l);
      const double spacing = 70.0 / n;
      for (int step = 0; step < steps; ++step) {
        for (int l = 0; l < lanes; ++l) {
          const bool jump = uniform(95 + step, l, 3) < 0.1;
          const double dx = (2.0 * uniform(92 + step, l, 0) - 1.0) * 1.5 * spacing;
          const double dy = (2.0 * uniform(92 + step, l, 1) - 1.0) * 1.5 * spacing;
          x[l] = jump ? 70.0 * uniform(93 + step, l, 0) : std::clamp(x[l] + dx, 0.0, 70.0);
          y[l] = jump ? 70.0 * uniform(93 + step, l, 1) : std::clamp(y[l] + dy, 0.0, 70.0);
          step_score[l] = 2.0 * uniform(91 + step, l, 2) - 1.0;
        }
        if (step % 2 == 0) {
          joystick_rbf_prepare_kernel(isa, k, 0, lanes);
          joystick_rbf_score_kernel(isa, k, 0, lanes);
        } else {  // a range that starts inside a chunk of 8 lanes: single lanes up to its end
          for (auto [b, e] : {std::pair{0, 3}, std::pair{3, lanes}}) {
            joystick_rbf_prepare_kernel(isa, k, b, e);
            joystick_rbf_score_kernel(isa, k, b, e);
          }
        }
        if (step == steps / 2) joystick_rbf_flush_kernel(isa, k, 0, lanes);
        for (int l = 0; l < lanes; ++l) {
          const double* wl = w.data() + static_cast<std::size_t>(l) * h_count;
          ASSERT_EQ(out.psi[l], twist[l] - rbf_separable_field(wl, n, support, 70.0, {x[l], y[l]}))
              << isa_name(isa) << " n " << n << " step " << step << " lane " << l;
          if (!make_reference) continue;
          RbfWindows f;
          rbf_separable_features(n, support, 70.0, x[l], y[l], &f);
          rbf_add_score(reference.data() + static_cast<std::size_t>(l) * h_count, n, f.m, f.i0, f.j0, f.gx, f.gy,
                        step_score[l]);
        }
      }
      joystick_rbf_flush_kernel(isa, k, 0, lanes);
      ASSERT_EQ(std::memcmp(out.z.data(), reference.data(), out.z.size() * sizeof(double)), 0)
          << isa_name(isa) << " n " << n;
      for (int l = 0; l < lanes; ++l) {
        std::vector<char> inside(h_count, 0);
        out.touched.for_each_span(l, [&](int h0, int h1) { std::fill(inside.begin() + h0, inside.begin() + h1, 1); });
        int changed = 0;
        for (int h = 0; h < h_count; ++h)
          if (out.z[static_cast<std::size_t>(l) * h_count + h] != 0.25) {
            ++changed;
            ASSERT_TRUE(inside[h]) << "n " << n << " lane " << l << " entry " << h << " changed outside the touched rows";
          }
        EXPECT_GT(changed, k.window * k.window) << "the walk should move the window, n " << n << " lane " << l;
      }
      make_reference = false;
    }
  }
}

// ScoreRows: windows and merges mark exactly the union of their rows' column intervals, spans come
// in increasing order, clear and fill give nothing and everything.
TEST(RbfField, ScoreRowsMarkTheUnionOfTheWindows) {
  ScoreRows rows(3, 6, 6), other(3, 6, 6);
  for (int l = 0; l < 3; ++l) {
    rows.clear(l);
    other.clear(l);
  }
  EXPECT_EQ(rows.count(1), 0);
  rows.add_window(1, 0, 1, 3);  // rows 0–2, columns 1–3
  rows.add_window(1, 2, 3, 3);  // rows 2–4, columns 3–5
  other.add_window(1, 5, 0, 1); // row 5, column 0
  rows.merge(1, other);
  std::vector<std::pair<int, int>> spans;
  rows.for_each_span(1, [&](int h0, int h1) { spans.emplace_back(h0, h1); });
  const std::vector<std::pair<int, int>> want = {{1, 4}, {7, 10}, {13, 18}, {21, 24}, {27, 30}, {30, 31}};
  EXPECT_EQ(spans, want);
  EXPECT_EQ(rows.count(1), 3 + 3 + 5 + 3 + 3 + 1);
  EXPECT_EQ(rows.count(0), 0);  // other lanes untouched
  rows.fill(2);
  EXPECT_EQ(rows.count(2), 36);
  rows.clear(1);
  EXPECT_EQ(rows.count(1), 0);
}

// A study of rbf runs; `support` 0 = dense.
Study rbf_study(int grid, double support, int replicates, int max_updates, double twist_deg = 40.0) {
  CellOptions c = testing::joystick_cell(twist_deg, 0.0, grid);
  c.agents[0].rbf_support = support;
  joystick_options(c).start = StartMode::kRandom;
  joystick_options(c).human_noise_rad = 0.05;
  c.learning.n_min = 5;
  c.learning.n_max = 12;
  c.learning.max_updates = max_updates;
  return testing::single_cell_study(c, replicates, 3);
}

std::map<std::int64_t, RunRecord> run_with_path(const Study& study, const char* path) {
  if (path) setenv("HMCO_RBF_PATH", path, 1);
  auto out = run_all(study, 1, 64);
  unsetenv("HMCO_RBF_PATH");
  return out;
}

TEST(RbfRunner, CompactSupportBatchedEqualsSerial) {
  Study s = rbf_study(6, 1.5, 6, 6);
  check_batched_equals_serial(s);
}

// The largest grid (rbf_grid = kRbfMaxWindow, H = 4096) runs, compact and (briefly) dense, with the
// same bits at any lane count; the recurrence features too (their bits do not depend on the lanes).
TEST(RbfRunner, LargestGridAndRecurrenceBatchedEqualSerial) {
  check_batched_equals_serial(rbf_study(kRbfMaxWindow, 3.0, 3, 2));
  check_batched_equals_serial(rbf_study(kRbfMaxWindow, 0.0, 2, 1));
  for (double support : {0.0, 2.0}) {
    Study s = rbf_study(7, support, 6, 4);
    for (CellOptions& c : s.cells) c.agents[0].rbf_features = RbfFeatures::kRecurrence;
    check_batched_equals_serial(s);
    const auto recurrence = run_all(s, 1, 8);
    for (CellOptions& c : s.cells) c.agents[0].rbf_features = RbfFeatures::kExact;
    const auto exact = run_all(s, 1, 8);
    bool any_differ = false;  // a different evaluation of the same policy, so runs that stay close
    for (const auto& [run, a] : exact) any_differ = any_differ || !same_bits(a.theta, recurrence.at(run).theta);
    EXPECT_TRUE(any_differ) << "the recurrence did not run, R " << support;
  }
}

// Whole runs on the vector path against the scalar path it replaced (same streams): the per-step
// differences above (≲ 1e-15 relative) pass through the learning dynamics; over a short run the θ
// traces stay within 1e-9 relative (measured ≲ 1e-13; a run whose reach test or wall clamp flips
// would differ macroscopically, and none does here).
// rbf_grid = 1 is the rotation family: its one normalised feature is 1, so w0 plays θ bit for bit,
// on fast lanes (uniform twist, ψ cached per update) and on slow ones (human noise, a linear field).
TEST(RbfRunner, OneCentreIsTheRotationFamilyBitForBit) {
  for (bool slow : {false, true}) {
    CellOptions rotation = testing::joystick_cell(40.0, 5.0, 0);
    if (slow) {
      joystick_options(rotation).human_noise_rad = 0.05;
      joystick_options(rotation).twist_field = TwistField::kLinearX;
      joystick_options(rotation).twist_end_rad = testing::deg(80.0);
    }
    rotation.learning.n_min = 5;
    rotation.learning.n_max = 12;
    rotation.learning.max_updates = 8;
    CellOptions one_centre = rotation;
    one_centre.agents[0].policy = PolicyFamily::kRbf;
    one_centre.agents[0].rbf_grid = 1;
    const auto a = run_all(testing::single_cell_study(rotation, 20, 5), 1, 8);
    const auto b = run_all(testing::single_cell_study(one_centre, 20, 5), 1, 8);
    ASSERT_EQ(a.size(), b.size());
    for (const auto& [run, rec] : a) expect_identical(rec, b.at(run));
  }
}

TEST(RbfRunner, VectorPathFollowsTheScalarPathOverShortRuns) {
  for (int grid : {2, 4}) {
    const Study s = rbf_study(grid, 0.0, 24, 5);
    const auto ref = run_with_path(s, "reference");
    const auto vec = run_with_path(s, nullptr);
    double worst = 0;
    bool any_differ = false;
    for (const auto& [run, a] : ref) {
      const RunRecord& b = vec.at(run);
      ASSERT_EQ(a.n_steps, b.n_steps) << "run " << run;
      ASSERT_EQ(a.theta.size(), b.theta.size());
      for (std::size_t i = 0; i < a.theta.size(); ++i) {
        const double scale = std::max(1.0, std::fabs(a.theta[i]));
        worst = std::max(worst, std::fabs(a.theta[i] - b.theta[i]) / scale);
      }
      any_differ = any_differ || !same_bits(a.theta, b.theta);
    }
    std::printf("grid %d: largest θ trace difference %.3g (relative to max(1, |θ|))\n", grid, worst);
    EXPECT_LE(worst, 1e-9);
    EXPECT_TRUE(any_differ) << "the reference path did not run";
  }
}

// Over many longer runs, the final θ of the two paths agree far inside the runs' spread: the
// mean over runs differs by < 1% of its standard error.
TEST(RbfRunner, FinalThetaAgreesStatisticallyWithTheScalarPath) {
  const Study s = rbf_study(2, 0.0, 200, 25);
  const auto ref = run_with_path(s, "reference");
  const auto vec = run_with_path(s, nullptr);
  const int h_count = 4;
  for (int h = 0; h < h_count; ++h) {
    double mean_ref = 0, mean_vec = 0, sq = 0;
    for (const auto& [run, a] : ref) {
      mean_ref += a.theta_final[h];
      mean_vec += vec.at(run).theta_final[h];
      sq += a.theta_final[h] * a.theta_final[h];
    }
    const double count = static_cast<double>(ref.size());
    mean_ref /= count;
    mean_vec /= count;
    const double se = std::sqrt((sq / count - mean_ref * mean_ref) / (count - 1));
    EXPECT_LT(std::fabs(mean_vec - mean_ref), 0.01 * se) << "w" << h << " mean " << mean_ref;
  }
}

}  // namespace
}  // namespace hmco
