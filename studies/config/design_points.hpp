#pragma once
// The points of a study design in the unit cube [0, 1)^d, by method (analysis/results/FORMAT.md
// §4.3 gives the order; studies/config/design_config.hpp reads the [design] table). Each is a
// pure function of its arguments: the same points for any thread, lane, shard or rank.
#include <cstdint>
#include <string_view>
#include <vector>

namespace hmco::config {

enum class DesignMethod { kGrid, kSobol, kSaltelli, kLhs, kRandom, kMorris };
inline constexpr std::string_view kDesignMethodNames[] = {"grid", "sobol", "saltelli", "lhs", "random", "morris"};

struct DesignDraws {
  DesignMethod method = DesignMethod::kGrid;
  int factors = 0;             // d
  std::int64_t samples = 0;    // N
  std::uint64_t seed = 1;
  bool scramble = false;       // sobol, saltelli
  int levels = 4;              // morris: p (even)
};

// Points P of the design: N (sobol, lhs, random), N·(d + 2) (saltelli), N·(d + 1) (morris), 1 (grid).
std::int64_t design_point_count(const DesignDraws& d);

// P × d, row-major, in the design's order:
// - saltelli: from a 2d-dimensional Sobol' sequence of N points (A = its first d columns, B the
//   last d), the blocks A, B, AB_1 … AB_d of N rows each (AB_i = A with column i from B);
// - morris: N trajectories of d + 1 points, consecutive points differing in one factor by ±Δ,
//   Δ = p / (2 (p − 1)) (Morris 1991), each factor's start level uniform over the levels from
//   which +Δ stays in the cube, its direction and the factors' order uniform;
// - lhs: per factor, a uniform random permutation of the N strata and a uniform point in each;
// - random: independent uniforms.
std::vector<double> design_unit_points(const DesignDraws& d);

// Building blocks (design_sampling.cpp, design_morris.cpp).
std::vector<double> random_points(int d, std::int64_t n, std::uint64_t seed);
std::vector<double> lhs_points(int d, std::int64_t n, std::uint64_t seed);
std::vector<double> morris_points(int d, std::int64_t trajectories, int levels, std::uint64_t seed);

}  // namespace hmco::config
