// The sensitivity estimators (analysis/sensitivity): Sobol' indices of the Ishigami and g-functions
// against their analytic values (inside the bootstrap CIs, at the CIs' nominal coverage, widths
// ~1/√N), Morris effects of a linear function, degenerate inputs, and the design layer's sweep
// groups and refusals. The A/B matrices are plain Monte Carlo from Philox (engine/rng.hpp), so the
// test does not depend on the design code that writes Sobol' points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <functional>
#include <numbers>
#include <numeric>

#include "analysis/sensitivity/design_indices.hpp"
#include "analysis/sensitivity/morris.hpp"
#include "analysis/sensitivity/sobol_indices.hpp"
#include "engine/rng.hpp"

namespace hmco::sensitivity {
namespace {

using Point = std::vector<double>;
using Function = std::function<double(const Point&)>;

// Uniform (0, 1) number k of a stream.
double uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t k) {
  const Philox4x32Block w = philox4x32_10({static_cast<std::uint32_t>(k / 4), static_cast<std::uint32_t>(k >> 34),
                                           static_cast<std::uint32_t>(stream), 7u},
                                          {static_cast<std::uint32_t>(seed), 0x5e75u});
  return uniform_open(w[k % 4]);
}

// f at the Saltelli layout (A, B, AB_1..AB_d; sobol_indices.hpp) of N plain Monte-Carlo base rows in
// the unit cube, mapped to the function's domain by `to_domain`.
std::vector<double> saltelli_sample(const Function& f, int d, std::int64_t N, std::uint64_t seed,
                                    const std::function<double(double)>& to_domain) {
  std::vector<Point> A(static_cast<std::size_t>(N), Point(static_cast<std::size_t>(d))), B = A;
  for (std::int64_t j = 0; j < N; ++j)
    for (int i = 0; i < d; ++i) {
      A[j][i] = to_domain(uniform(seed, 0, static_cast<std::uint64_t>(j * d + i)));
      B[j][i] = to_domain(uniform(seed, 1, static_cast<std::uint64_t>(j * d + i)));
    }
  std::vector<double> y;
  for (const Point& a : A) y.push_back(f(a));
  for (const Point& b : B) y.push_back(f(b));
  for (int i = 0; i < d; ++i)
    for (std::int64_t j = 0; j < N; ++j) {
      Point ab = A[j];
      ab[i] = B[j][i];
      y.push_back(f(ab));
    }
  return y;
}

constexpr double kPi = std::numbers::pi;

double ishigami(const Point& x) {
  const double a = 7, b = 0.1;
  return std::sin(x[0]) + a * std::sin(x[1]) * std::sin(x[1]) + b * std::pow(x[2], 4) * std::sin(x[0]);
}
const std::vector<double> kIshigamiS1{0.3139, 0.4424, 0.0}, kIshigamiST{0.5576, 0.4424, 0.2437};

const std::vector<double> kGA{0, 1, 4.5, 9, 99, 99};
double g_function(const Point& x) {
  double p = 1;
  for (std::size_t i = 0; i < x.size(); ++i) p *= (std::fabs(4 * x[i] - 2) + kGA[i]) / (1 + kGA[i]);
  return p;
}
// Analytic: V_i = 1 / (3 (1 + a_i)²), V = Π (1 + V_i) − 1, S1_i = V_i / V, ST_i = V_i Π_{j≠i} (1 + V_j) / V.
void g_indices(std::vector<double>* s1, std::vector<double>* st) {
  std::vector<double> vi;
  double prod = 1;
  for (double a : kGA) vi.push_back(1 / (3 * (1 + a) * (1 + a))), prod *= 1 + vi.back();
  const double V = prod - 1;
  for (double v : vi) s1->push_back(v / V), st->push_back(v * prod / (1 + v) / V);
}

struct Case {
  std::string name;
  Function f;
  int d;
  std::function<double(double)> to_domain;
  std::vector<double> s1, st;
};

std::vector<Case> cases() {
  std::vector<double> gs1, gst;
  g_indices(&gs1, &gst);
  return {{"ishigami", ishigami, 3, [](double u) { return -kPi + 2 * kPi * u; }, kIshigamiS1, kIshigamiST},
          {"g-function", g_function, 6, [](double u) { return u; }, gs1, gst}};
}

// At a moderate N the analytic indices lie inside the intervals at about their nominal rate:
// 20 independent samples × every index, at least 88% covered (nominal 95%; a coverage of 80%, what
// a bootstrap too narrow by a quarter gives, fails).
TEST(SobolIndicesStatistical, AnalyticIndicesInsideBootstrapIntervals) {
  for (const Case& c : cases()) {
    int covered = 0, total = 0;
    for (std::uint64_t rep = 1; rep <= 20; ++rep) {
      const std::vector<double> y = saltelli_sample(c.f, c.d, 1024, rep, c.to_domain);
      const SobolResult r = saltelli_indices(y, c.d, {1000, 0.95, rep});
      ASSERT_TRUE(r.reason.empty()) << r.reason;
      for (int i = 0; i < c.d; ++i) {
        const SobolIndex& x = r.factors[i];
        covered += x.s1_low <= c.s1[i] && c.s1[i] <= x.s1_high;
        covered += x.st_low <= c.st[i] && c.st[i] <= x.st_high;
        total += 2;
      }
    }
    std::printf("%s: %d of %d intervals cover the analytic index\n", c.name.c_str(), covered, total);
    EXPECT_GE(covered, 0.88 * total) << c.name << ": " << covered << " of " << total << " intervals cover";
  }
}

// At a large N the point estimates are close and every interval of one sample covers its value.
TEST(SobolIndicesStatistical, LargeSampleEstimatesAreClose) {
  for (const Case& c : cases()) {
    const std::vector<double> y = saltelli_sample(c.f, c.d, 16384, 99, c.to_domain);
    const SobolResult r = saltelli_indices(y, c.d, {500, 0.95, 5});
    for (int i = 0; i < c.d; ++i) {
      EXPECT_NEAR(r.factors[i].s1, c.s1[i], 0.03) << c.name << " S1 of factor " << i;
      EXPECT_NEAR(r.factors[i].st, c.st[i], 0.03) << c.name << " ST of factor " << i;
      EXPECT_LE(r.factors[i].st_low, c.st[i]) << c.name << " " << i;
      EXPECT_GE(r.factors[i].st_high, c.st[i]) << c.name << " " << i;
    }
  }
}

// Four times the base rows halves the intervals (1/√N): the mean width over 10 samples, per index
// with a non-zero total effect, shrinks by a factor within [1.6, 2.5].
TEST(SobolIndicesStatistical, IntervalWidthsShrinkLikeOneOverSqrtN) {
  for (const Case& c : cases()) {
    std::vector<double> w256(2 * c.d, 0.0), w1024 = w256;
    for (std::uint64_t rep = 1; rep <= 10; ++rep)
      for (auto [N, w] : {std::pair{std::int64_t{256}, &w256}, std::pair{std::int64_t{1024}, &w1024}}) {
        const SobolResult r = saltelli_indices(saltelli_sample(c.f, c.d, N, 100 + rep, c.to_domain), c.d, {500, 0.95, rep});
        for (int i = 0; i < c.d; ++i) {
          (*w)[2 * i] += r.factors[i].s1_high - r.factors[i].s1_low;
          (*w)[2 * i + 1] += r.factors[i].st_high - r.factors[i].st_low;
        }
      }
    for (int k = 0; k < 2 * c.d; ++k) {
      if (c.st[k / 2] < 0.01) continue;  // the g-function's inert factors: widths ~0 at every N
      const double ratio = w256[k] / w1024[k];
      std::printf("%s %s%d: width(N=256) / width(N=1024) = %.3f\n", c.name.c_str(), k % 2 ? "ST" : "S1", k / 2, ratio);
      EXPECT_GT(ratio, 1.6) << c.name << (k % 2 ? " ST " : " S1 ") << k / 2;
      EXPECT_LT(ratio, 2.5) << c.name << (k % 2 ? " ST " : " S1 ") << k / 2;
    }
  }
}

TEST(SobolIndices, SameSeedSameIntervalsOtherSeedOthers) {
  const std::vector<double> y = saltelli_sample(ishigami, 3, 256, 3, [](double u) { return -kPi + 2 * kPi * u; });
  const SobolResult a = saltelli_indices(y, 3, {200, 0.95, 11}), b = saltelli_indices(y, 3, {200, 0.95, 11}),
                    c = saltelli_indices(y, 3, {200, 0.95, 12});
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.factors[i].s1_low, b.factors[i].s1_low);
    EXPECT_EQ(a.factors[i].st_high, b.factors[i].st_high);
    EXPECT_EQ(a.factors[i].s1, c.factors[i].s1);  // the point estimate has no randomness
    EXPECT_NE(a.factors[i].s1_low, c.factors[i].s1_low);
  }
}

// Indices are shift-invariant, and so is their spread: S1 is estimated on the centred outcome, so a
// factor that alone sets an outcome with a large mean (y + 1000) keeps a narrow interval.
TEST(SobolIndices, ShiftedOutcomeGivesTheSameIndicesAndIntervals) {
  const auto to_domain = [](double u) { return -kPi + 2 * kPi * u; };
  const std::vector<double> y = saltelli_sample([](const Point& x) { return x[0]; }, 2, 64, 6, to_domain);
  std::vector<double> shifted = y;
  for (double& v : shifted) v += 1000;
  const SobolResult a = saltelli_indices(y, 2, {500, 0.95, 1}), b = saltelli_indices(shifted, 2, {500, 0.95, 1});
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(a.factors[i].s1, b.factors[i].s1, 1e-9);
    EXPECT_NEAR(a.factors[i].s1_low, b.factors[i].s1_low, 1e-9);
    EXPECT_NEAR(a.factors[i].s1_high, b.factors[i].s1_high, 1e-9);
  }
  EXPECT_NEAR(b.factors[0].s1, 1, 0.3);  // f = x0 alone
  EXPECT_LT(b.factors[0].s1_high - b.factors[0].s1_low, 1.0);  // uncentred: ~1000²/V ≈ 3e5 wide
}

TEST(SobolIndices, ConstantOutcomeGivesNaNWithReason) {
  const std::vector<double> y(5 * 10, 3.5);
  const SobolResult r = saltelli_indices(y, 3);
  EXPECT_EQ(r.variance, 0);
  EXPECT_NE(r.reason.find("V = 0"), std::string::npos) << r.reason;
  for (const SobolIndex& x : r.factors) EXPECT_TRUE(std::isnan(x.s1) && std::isnan(x.st) && std::isnan(x.st_low));
}

TEST(SobolIndices, RejectsTooFewRowsAndBadShapes) {
  EXPECT_THROW(saltelli_indices(std::vector<double>(5, 1.0), 3), std::invalid_argument);      // N = 1
  EXPECT_THROW(saltelli_indices(std::vector<double>(11, 1.0), 3), std::invalid_argument);     // not N (d + 2)
  EXPECT_THROW(saltelli_indices(std::vector<double>(10, 1.0), 0), std::invalid_argument);     // d = 0
  EXPECT_THROW(saltelli_indices(std::vector<double>(10, 1.0), 3, {5, 0.95, 1}), std::invalid_argument);   // B < 10
  EXPECT_THROW(saltelli_indices(std::vector<double>(10, 1.0), 3, {100, 1.0, 1}), std::invalid_argument);  // c = 1
}

// A base row with a NaN in any block is left out; the rest give exactly the indices of the layout
// without that row (the same bootstrap rows too, since resampling is over the kept rows).
TEST(SobolIndices, NonFiniteRowsAreLeftOut) {
  const int d = 3;
  const std::int64_t N = 64;
  const std::vector<double> y = saltelli_sample(ishigami, d, N, 4, [](double u) { return -kPi + 2 * kPi * u; });
  std::vector<double> with_nan = y, without;
  with_nan[static_cast<std::size_t>(3 * N + 10)] = std::nan("");  // AB_2, row 10
  for (int b = 0; b < d + 2; ++b)
    for (std::int64_t j = 0; j < N; ++j)
      if (j != 10) without.push_back(y[static_cast<std::size_t>(b * N + j)]);
  const SobolResult r = saltelli_indices(with_nan, d, {100, 0.9, 2}), s = saltelli_indices(without, d, {100, 0.9, 2});
  EXPECT_EQ(r.used, N - 1);
  EXPECT_EQ(r.dropped, 1);
  for (int i = 0; i < d; ++i) {
    EXPECT_EQ(r.factors[i].s1, s.factors[i].s1);
    EXPECT_EQ(r.factors[i].st_high, s.factors[i].st_high);
  }
  std::vector<double> all_nan(y.size(), std::nan(""));
  EXPECT_FALSE(saltelli_indices(all_nan, d).reason.empty());
}

TEST(SobolIndices, BootstrapRowsCoverTheRange) {
  std::vector<int> hits(7, 0);
  for (std::uint64_t k = 0; k < 7000; ++k) {
    const std::int64_t j = bootstrap_row(9, 3, k, 7);
    ASSERT_GE(j, 0);
    ASSERT_LT(j, 7);
    ++hits[static_cast<std::size_t>(j)];
  }
  for (int h : hits) EXPECT_NEAR(h, 1000, 150);
}

// ---- Morris ----

// r trajectories on a p-level grid (Δ = p / (2 (p − 1))), each factor moved once in a random order,
// in the direction that stays inside the unit cube; physical value lo + u (hi − lo).
struct MorrisSample {
  std::vector<Point> unit;          // r (d + 1) points
  std::vector<MorrisStep> steps;    // r d
};
MorrisSample morris_sample(int d, int r, int levels, std::uint64_t seed) {
  const double delta = morris_delta(levels);
  MorrisSample s;
  std::uint64_t k = 0;
  for (int t = 0; t < r; ++t) {
    Point u(static_cast<std::size_t>(d));
    for (double& x : u) x = std::floor(uniform(seed, 2, k++) * levels) / (levels - 1);
    std::vector<int> order(static_cast<std::size_t>(d));
    std::iota(order.begin(), order.end(), 0);
    for (int i = d - 1; i > 0; --i) std::swap(order[i], order[static_cast<int>(uniform(seed, 3, k++) * (i + 1))]);
    s.unit.push_back(u);
    for (int i : order) {
      const double step = u[i] + delta <= 1 + 1e-12 ? delta : -delta;
      u[i] += step;
      s.unit.push_back(u);
      s.steps.push_back({i, step});
    }
  }
  return s;
}

const std::vector<double> kCoef{3.0, -2.0, 0.0, 0.5}, kLow{0.0, 10.0, -1.0, 0.05}, kHigh{2.0, 30.0, 1.0, 0.15};
double physical(const Point& u, int i) { return kLow[i] + u[i] * (kHigh[i] - kLow[i]); }
double linear(const Point& u) {
  double f = 1.0;
  for (int i = 0; i < 4; ++i) f += kCoef[i] * physical(u, i);
  return f;
}

TEST(Morris, LinearFunctionEffectsAreCoefficientTimesRange) {
  const MorrisSample s = morris_sample(4, 12, 4, 1);
  std::vector<double> y;
  for (const Point& u : s.unit) y.push_back(linear(u));
  const MorrisResult r = morris_indices(y, 4, s.steps);
  ASSERT_EQ(r.trajectories, 12);
  for (int i = 0; i < 4; ++i) {
    const double expect = std::fabs(kCoef[i]) * (kHigh[i] - kLow[i]);
    EXPECT_NEAR(r.factors[i].mu_star, expect, 1e-9 * (1 + expect)) << i;
    EXPECT_NEAR(r.factors[i].mu, kCoef[i] * (kHigh[i] - kLow[i]), 1e-9 * (1 + expect)) << i;
    EXPECT_NEAR(r.factors[i].sigma, 0, 1e-9 * (1 + expect)) << i;
    EXPECT_EQ(r.factors[i].effects, 12);
  }
  EXPECT_EQ(r.factors[2].mu_star, 0);  // the inert factor
}

// An interaction x0·x1 gives both factors a spread of effects (σ > 0), the others none.
TEST(Morris, InteractionGivesSpread) {
  const MorrisSample s = morris_sample(3, 20, 4, 2);
  std::vector<double> y;
  for (const Point& u : s.unit) y.push_back(u[0] * u[1] + 0.0 * u[2]);
  const MorrisResult r = morris_indices(y, 3, s.steps);
  EXPECT_GT(r.factors[0].sigma, 0.1);
  EXPECT_GT(r.factors[1].sigma, 0.1);
  EXPECT_EQ(r.factors[2].mu_star, 0);
}

TEST(Morris, RejectsBadTrajectories) {
  const std::vector<double> y(2 * 3, 1.0);
  EXPECT_THROW(morris_indices(std::vector<double>(3, 1.0), 2, std::vector<MorrisStep>(2, {0, 0.5})), std::invalid_argument);  // r = 1
  EXPECT_THROW(morris_indices(y, 2, std::vector<MorrisStep>{{0, 0.5}, {0, 0.5}, {0, 0.5}, {1, 0.5}}), std::invalid_argument);  // twice
  EXPECT_THROW(morris_indices(y, 2, std::vector<MorrisStep>{{0, 0.5}, {1, 0.0}, {0, 0.5}, {1, 0.5}}), std::invalid_argument);  // Δ = 0
  EXPECT_THROW(morris_indices(y, 2, std::vector<MorrisStep>{{0, 0.5}, {1, 0.5}}), std::invalid_argument);  // steps ≠ r d
}

// ---- the design layer ----

Design saltelli_design(int d, std::int64_t N, std::int64_t groups) {
  Design design;
  design.method = "saltelli";
  for (int i = 0; i < d; ++i) design.factors.push_back("x" + std::to_string(i));
  design.samples = N;
  const std::int64_t P = N * (d + 2);
  for (std::int64_t c = 0; c < groups * P; ++c) design.point.push_back(static_cast<std::int32_t>(c % P));
  return design;
}

// Cell = sweep_cell · P + point: each sweep group gets the indices of its own P cells.
TEST(DesignIndices, SweepGroupsGetTheirOwnIndices) {
  const std::vector<double> y = saltelli_sample(ishigami, 3, 128, 8, [](double u) { return -kPi + 2 * kPi * u; });
  std::vector<double> metric = y;
  for (double v : y) metric.push_back(v * v);  // group 1: another outcome of the same points
  const std::vector<GroupIndices> g = design_indices(metric, saltelli_design(3, 128, 2), {100, 0.95, 3});
  ASSERT_EQ(g.size(), 2u);
  std::vector<double> squared;
  for (double v : y) squared.push_back(v * v);
  const SobolResult r0 = saltelli_indices(y, 3, {100, 0.95, 3}), r1 = saltelli_indices(squared, 3, {100, 0.95, 3});
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(g[0].sobol.factors[i].s1, r0.factors[i].s1);
    EXPECT_EQ(g[0].sobol.factors[i].st_low, r0.factors[i].st_low);
    EXPECT_EQ(g[1].sobol.factors[i].st, r1.factors[i].st);
    EXPECT_NE(g[0].sobol.factors[i].st, g[1].sobol.factors[i].st);
  }
  EXPECT_EQ(g[1].sweep_cell, 1);
}

TEST(DesignIndices, MorrisStepsComeFromTheStoredValues) {
  const MorrisSample s = morris_sample(4, 6, 4, 3);
  Design design;
  design.method = "morris";
  design.factors = {"a", "b", "c", "d"};
  design.samples = 6;
  design.levels = 4;
  design.values.assign(4, {});
  std::vector<double> y;
  for (std::size_t c = 0; c < s.unit.size(); ++c) {
    design.point.push_back(static_cast<std::int32_t>(c));
    for (int i = 0; i < 4; ++i) design.values[i].push_back(physical(s.unit[c], i));
    y.push_back(linear(s.unit[c]));
  }
  const std::vector<GroupIndices> g = design_indices(y, design);
  ASSERT_EQ(g.size(), 1u);
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(g[0].morris.factors[i].mu, kCoef[i] * (kHigh[i] - kLow[i]), 1e-9) << design.factors[i];
  design.values[1][1] = design.values[1][0] + 1;  // step 0 of trajectory 0 now moves two factors (or b twice)
  EXPECT_THROW(design_indices(y, design), DesignError);
}

TEST(DesignIndices, RefusesDesignsWithoutIndices) {
  for (const char* method : {"sobol", "lhs", "random", "grid", "latin"}) {
    Design d = saltelli_design(2, 4, 1);
    d.method = method;
    try {
      design_indices(std::vector<double>(d.point.size(), 1.0), d);
      ADD_FAILURE() << method << " accepted";
    } catch (const DesignError& e) {
      EXPECT_NE(std::string(e.what()).find("\"saltelli\""), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("\"morris\""), std::string::npos) << e.what();
    }
  }
  Design one = saltelli_design(2, 1, 1);
  EXPECT_THROW(design_indices(std::vector<double>(one.point.size(), 1.0), one), DesignError);  // N < 2
  Design d = saltelli_design(2, 4, 1);
  EXPECT_THROW(design_indices(std::vector<double>(d.point.size() - 1, 1.0), d), DesignError);  // cells ≠ point count
  d.point.pop_back();
  EXPECT_THROW(design_indices(std::vector<double>(d.point.size(), 1.0), d), DesignError);  // not a whole design
  d = saltelli_design(2, 4, 1);
  std::swap(d.point[0], d.point[1]);
  EXPECT_THROW(design_indices(std::vector<double>(d.point.size(), 1.0), d), DesignError);  // point ≠ cell mod P
  d = saltelli_design(2, 4, 1);
  d.method = "morris";
  d.levels = 1;
  EXPECT_THROW(design_indices(std::vector<double>(12, 1.0), d), DesignError);  // p < 2
}

}  // namespace
}  // namespace hmco::sensitivity
