#pragma once
// First-order and total Sobol' indices from the Saltelli 2010 sample layout, with percentile
// bootstrap confidence intervals. The definitions (analysis/sensitivity/README.md):
// - y holds f at N (d + 2) points in blocks A (N rows), B (N rows), AB_1 ... AB_d (N rows each);
//   row j of every block uses base sample j; AB_i is A with column i taken from B.
// - V = (1/2N) Σ (y − ȳ)² over the 2N values of f_A and f_B (ȳ their mean; population variance).
// - S1_i = (1/N) Σ_j (f_B,j − ȳ) (f_ABi,j − f_A,j) / V        (Saltelli et al. 2010, table 2 (b))
//   of the outcome centred on ȳ: the same expectation (E[f_ABi − f_A] = 0), but a spread that does
//   not grow with the outcome's mean (uncentred, n_updates in [10, 60] with N = 64 gave the CI
//   [0.02, 1.90] for a factor with S1 = 1; centred [0.71, 1.29]).
// - ST_i = (1/2N) Σ_j (f_A,j − f_ABi,j)² / V                  (Jansen 1999)
// - A base row j with a non-finite value in any block is left out (counted in `dropped`): the rows
//   are independent samples, so the others still estimate the same indices.
// - CI: B bootstrap resamples of the n kept base rows (drawn with replacement, the same rows for
//   every block and every factor); each resample recomputes V, S1 and ST; the interval is the
//   (1 − c)/2 and (1 + c)/2 quantiles (type 7, analysis/summary/statistics.hpp) of the finite
//   resampled values. Resample b draws its row k from Philox4x32-10 (engine/rng.hpp) keyed by
//   `seed`, counter (⌊k/4⌋, b), word k mod 4, mapped to [0, n) as ⌊word·n / 2³²⌋ (bias < n/2³²):
//   the same seed gives the same intervals on every machine.
// - V = 0 (the outcome does not vary over A and B) leaves every index NaN and says so in `reason`.
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace hmco::sensitivity {

inline constexpr int kDefaultResamples = 1000;
inline constexpr int kMinResamples = 10;       // fewer gives no quantile worth the name
inline constexpr int kMaxResamples = 1000000;
inline constexpr std::uint64_t kDefaultBootstrapSeed = 1;

struct BootstrapOptions {
  int resamples = kDefaultResamples;   // B, in [kMinResamples, kMaxResamples]
  double confidence = 0.95;            // of every interval, in (0, 1)
  std::uint64_t seed = kDefaultBootstrapSeed;
};
// Throws std::invalid_argument naming the field, its value and the allowed range.
void validate(const BootstrapOptions& options);

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct SobolIndex {
  double s1 = kNaN, s1_low = kNaN, s1_high = kNaN;
  double st = kNaN, st_low = kNaN, st_high = kNaN;
};

struct SobolResult {
  std::int64_t base_rows = 0;        // N of the layout
  std::int64_t used = 0;             // base rows with every value finite (the estimate's n)
  std::int64_t dropped = 0;          // base rows left out for a non-finite value
  double variance = kNaN;            // V over f_A ∪ f_B of the used rows
  std::vector<SobolIndex> factors;   // d, factor order
  std::string reason;                // why the indices are NaN; "" when they are not
};

// `y` in the layout above; d ≥ 1, N = y.size() / (d + 2) ≥ 2. Throws std::invalid_argument when the
// length is not N (d + 2), N < 2, d < 1 or the options are invalid.
SobolResult saltelli_indices(std::span<const double> y, int d, const BootstrapOptions& options = {});

// Row k of bootstrap resample b over n rows (the mapping above); exposed for the tests.
std::int64_t bootstrap_row(std::uint64_t seed, std::uint64_t b, std::uint64_t k, std::int64_t n);

}  // namespace hmco::sensitivity
