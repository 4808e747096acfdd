// The design sequences in the unit cube (studies/config/design_points.hpp, design_sobol.hpp):
// unscrambled Sobol' against scipy's points, the net property under scrambling, and the structure
// each method promises (Saltelli blocks, Morris steps, Latin strata).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "studies/config/design_joe_kuo.hpp"
#include "studies/config/design_points.hpp"
#include "studies/config/design_sobol.hpp"

namespace hmco::config {
namespace {

// scipy.stats.qmc.Sobol(d, scramble=False).random(n) · 2^30 (scipy 1.10; tests/python/test_design.py
// compares whole sequences when scipy is installed).
TEST(DesignSobol, UnscrambledIsScipysSequence) {
  const std::int64_t first8[8][3] = {{0, 0, 0},
                                     {536870912, 536870912, 536870912},
                                     {805306368, 268435456, 268435456},
                                     {268435456, 805306368, 805306368},
                                     {402653184, 402653184, 671088640},
                                     {939524096, 939524096, 134217728},
                                     {671088640, 134217728, 939524096},
                                     {134217728, 671088640, 402653184}};
  const std::vector<double> p = sobol_points(3, 8, false, 1);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(p[i * 3 + j] * 0x1p30, static_cast<double>(first8[i][j])) << i << "," << j;

  // Deep points of high dimensions exercise the direction-number recurrence and the table's last lines.
  const int dims[8] = {0, 1, 2, 9, 31, 47, 62, 63};
  const struct { int i; std::int64_t v[8]; } deep[] = {
      {777, {743440384, 1005584384, 175112192, 347078656, 965738496, 34603008, 147849216, 458227712}},
      {1000, {235929600, 103809024, 556793856, 74448896, 156237824, 986710016, 277872640, 479199232}},
      {1023, {1048576, 808452096, 657457152, 913309696, 659554304, 818937856, 848297984, 42991616}}};
  const std::vector<double> q = sobol_points(kSobolDims, 1024, false, 1);
  for (const auto& row : deep)
    for (int k = 0; k < 8; ++k)
      EXPECT_EQ(q[static_cast<std::size_t>(row.i * kSobolDims + dims[k])] * 0x1p30, static_cast<double>(row.v[k]))
          << "point " << row.i << " dimension " << dims[k];
}

TEST(DesignSobol, RejectsDimensionsBeyondTheTable) {
  EXPECT_THROW(sobol_points(kSobolDims + 1, 4, false, 1), std::invalid_argument);
  EXPECT_THROW(sobol_points(0, 4, false, 1), std::invalid_argument);
}

// Scrambling keeps the (0, m, 1)-net property of every one-dimensional projection: 2^m points, one
// in each interval [k/2^m, (k+1)/2^m); and the two-dimensional (t, m, 2) strata of dimensions 0, 1
// (t = 0 for the first two Sobol' dimensions: one point per 2^a × 2^(m−a) box).
TEST(DesignSobol, ScrambledPointsKeepTheNetProperty) {
  const int m = 8, n = 1 << m, d = 10;
  for (std::uint64_t seed : {1u, 2u, 12345u}) {
    const std::vector<double> p = sobol_points(d, n, true, seed);
    for (int j = 0; j < d; ++j) {
      std::set<int> bins;
      for (int i = 0; i < n; ++i) {
        const double x = p[i * d + j];
        ASSERT_GE(x, 0.0);
        ASSERT_LT(x, 1.0);
        bins.insert(static_cast<int>(x * n));
      }
      EXPECT_EQ(static_cast<int>(bins.size()), n) << "dimension " << j << " seed " << seed;
    }
    for (int a = 0; a <= m; ++a) {
      std::set<std::pair<int, int>> boxes;
      for (int i = 0; i < n; ++i)
        boxes.insert({static_cast<int>(p[i * d] * (1 << a)), static_cast<int>(p[i * d + 1] * (1 << (m - a)))});
      EXPECT_EQ(static_cast<int>(boxes.size()), n) << "2^" << a << " x 2^" << (m - a) << " boxes, seed " << seed;
    }
  }
}

TEST(DesignSobol, ScrambleIsAFunctionOfTheSeed) {
  const std::vector<double> a = sobol_points(5, 64, true, 7), b = sobol_points(5, 64, true, 7);
  const std::vector<double> c = sobol_points(5, 64, true, 8), plain = sobol_points(5, 64, false, 7);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_NE(a, plain);
  // A prefix of a longer design is the shorter design: points do not depend on N.
  const std::vector<double> longer = sobol_points(5, 128, true, 7);
  EXPECT_TRUE(std::equal(a.begin(), a.end(), longer.begin()));
}

TEST(DesignSaltelli, BlocksAreABAndABi) {
  DesignDraws d{DesignMethod::kSaltelli, 3, 16, 5, true, 4};
  const std::int64_t n = d.samples;
  ASSERT_EQ(design_point_count(d), n * 5);
  const std::vector<double> p = design_unit_points(d);
  const std::vector<double> base = sobol_points(6, n, true, 5);
  ASSERT_EQ(p.size(), static_cast<std::size_t>(n * 5 * 3));
  const auto at = [&](int block, std::int64_t j, int i) { return p[static_cast<std::size_t>((block * n + j) * 3 + i)]; };
  for (std::int64_t j = 0; j < n; ++j)
    for (int i = 0; i < 3; ++i) {
      const double a = base[static_cast<std::size_t>(j * 6 + i)], b = base[static_cast<std::size_t>(j * 6 + 3 + i)];
      EXPECT_EQ(at(0, j, i), a);
      EXPECT_EQ(at(1, j, i), b);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(at(2 + k, j, i), i == k ? b : a) << "AB_" << k + 1;
    }
}

TEST(DesignMorris, TrajectoriesStepOneFactorByDelta) {
  for (int p : {2, 4, 6}) {
    const int d = 5;
    const std::int64_t r = 40;
    DesignDraws draws{DesignMethod::kMorris, d, r, 3, false, p};
    ASSERT_EQ(design_point_count(draws), r * (d + 1));
    const std::vector<double> x = design_unit_points(draws);
    const double delta = p / (2.0 * (p - 1));
    std::set<double> starts;
    for (std::int64_t t = 0; t < r; ++t) {
      std::vector<int> moved(d, 0);
      for (int m = 0; m <= d; ++m)
        for (int j = 0; j < d; ++j) {
          const double v = x[static_cast<std::size_t>((t * (d + 1) + m) * d + j)];
          EXPECT_GE(v, 0.0);
          EXPECT_LE(v, 1.0);
          EXPECT_NEAR(v * (p - 1), std::round(v * (p - 1)), 1e-12) << "a grid level";
          if (m == 0) starts.insert(v);
        }
      for (int m = 1; m <= d; ++m) {
        int changed = 0;
        for (int j = 0; j < d; ++j) {
          const double step = x[static_cast<std::size_t>((t * (d + 1) + m) * d + j)] -
                              x[static_cast<std::size_t>((t * (d + 1) + m - 1) * d + j)];
          if (step != 0) {
            ++changed;
            ++moved[j];
            EXPECT_NEAR(std::abs(step), delta, 1e-12);
          }
        }
        EXPECT_EQ(changed, 1) << "trajectory " << t << " step " << m;
      }
      for (int j = 0; j < d; ++j) EXPECT_EQ(moved[j], 1) << "each factor moves once per trajectory";
    }
    EXPECT_GE(starts.size(), 2u) << "start levels vary";
  }
}

TEST(DesignLhs, OnePointInEveryStratumOfEveryFactor) {
  const int d = 4;
  const std::int64_t n = 97;
  const std::vector<double> x = lhs_points(d, n, 11);
  for (int j = 0; j < d; ++j) {
    std::set<std::int64_t> strata;
    for (std::int64_t i = 0; i < n; ++i) {
      const double v = x[static_cast<std::size_t>(i * d + j)];
      ASSERT_GE(v, 0.0);
      ASSERT_LT(v, 1.0);
      strata.insert(static_cast<std::int64_t>(v * static_cast<double>(n)));
    }
    EXPECT_EQ(static_cast<std::int64_t>(strata.size()), n);
  }
  EXPECT_EQ(x, lhs_points(d, n, 11));
  EXPECT_NE(x, lhs_points(d, n, 12));
}

TEST(DesignRandom, UniformInTheCubeAndAFunctionOfTheSeed) {
  const std::vector<double> x = random_points(3, 4000, 2);
  double mean = 0;
  for (double v : x) {
    ASSERT_GE(v, 0.0);
    ASSERT_LT(v, 1.0);
    mean += v;
  }
  mean /= static_cast<double>(x.size());
  EXPECT_NEAR(mean, 0.5, 4 * std::sqrt(1.0 / 12 / static_cast<double>(x.size())));  // 4 standard errors
  EXPECT_EQ(x, random_points(3, 4000, 2));
  EXPECT_NE(x, random_points(3, 4000, 3));
  const std::vector<double> prefix = random_points(3, 10, 2);
  EXPECT_TRUE(std::equal(prefix.begin(), prefix.end(), x.begin())) << "point i does not depend on N";
}

}  // namespace
}  // namespace hmco::config
