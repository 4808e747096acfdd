#pragma once
// The small statistics `hmco summarize` reports. analysis/python/hmco/intervals.py implements the same
// definitions with the same floating-point operations in the same order, so both give the same
// numbers (tests/python/test_stats_agree.py compares them to 1e-12 on every golden file):
// - quantile q of n sorted values x[0..n-1] (Hyndman–Fan type 7, NumPy's default "linear"):
//   h = q·(n − 1), j = ⌊h⌋, x[j] + (h − j)·(x[min(j + 1, n − 1)] − x[j]); the median is q = 0.5.
// - mean: the values summed one by one in ascending order, divided by n;
//   sample sd: √(Σ (x − mean)² / (n − 1)), the squares summed in the same order.
// - CI of a mean: Student-t interval mean ± t_{n−1}(0.5 + confidence/2)·sd/√n (n ≥ 2).
// - CI of a share k/n: Wilson's score interval, z = Φ⁻¹(0.5 + confidence/2),
//   centre = (k + z²/2)/(n + z²), half = z/(n + z²)·√(k(n − k)/n + z²/4), clipped to [0, 1];
//   exactly 0 as the lower end when k = 0 and exactly 1 as the upper end when k = n.
#include <cstdint>
#include <vector>

namespace hmco::summary {

// Location and spread of a sample. Every field is NaN when the sample has no data (n = 0); the
// t-interval needs n ≥ 2 (NaN otherwise), and a sample of identical values gives a zero-width CI.
struct Location {
  std::int64_t n = 0;               // sample size
  double mean = 0, median = 0;
  double q1 = 0, q3 = 0;            // 25 % and 75 % quantiles (type 7, header comment)
  double iqr = 0;                   // q3 − q1
  double ci_low = 0, ci_high = 0;   // t-interval for the mean at the requested confidence
};

// A share hits/n with its Wilson score interval; p, low, high are NaN when n = 0.
struct Share {
  std::int64_t hits = 0, n = 0;
  double p = 0, low = 0, high = 0;
};

// Quantile q ∈ [0, 1] of `sorted` (ascending, non-empty; NaN when empty): type 7 (header comment).
double quantile_sorted(const std::vector<double>& sorted, double q);
// Location of `values` (finite; the caller drops NaN); confidence ∈ (0, 1) for the t-interval.
Location locate(std::vector<double> values, double confidence);
// Wilson score interval for hits out of n at the given confidence.
Share wilson(std::int64_t hits, std::int64_t n, double confidence);

// Standard normal quantile Φ⁻¹(p), p ∈ (0, 1): Acklam's rational approximation refined by two
// Halley steps on Φ written without cancellation (erf near the centre, erfc in the tails):
// ~1e-16 relative, as scipy.stats.norm.ppf.
double normal_quantile(double p);
// Student-t quantile with `dof` > 0 degrees of freedom, p ∈ (0, 1): bisection to the last bit on
// the tail probability P(T > t) = I_{ν/(ν+t²)}(ν/2, 1/2)/2 (or, for p < 0.75, on P(0 < T < t) =
// I_{t²/(ν+t²)}(1/2, ν/2)/2), the regularised incomplete beta by Lentz's continued fraction:
// ~1e-15 relative. (scipy 1.10's stats.t.ppf is good to ~1e-9 only; hmco.stats polishes it.)
double student_t_quantile(double p, double dof);

}  // namespace hmco::summary
