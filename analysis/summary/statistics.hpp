#pragma once
// The small statistics `hmco summarize` reports, written so a NumPy/SciPy colleague gets the same
// numbers: quantiles are NumPy's default (linear interpolation, Hyndman–Fan type 7), the CI of a
// mean is the Student-t interval, the CI of a share is Wilson's score interval.
#include <cstdint>
#include <vector>

namespace hmco::summary {

// Location and spread of a sample. Every field is NaN when the sample has no data (n = 0); the
// t-interval needs n ≥ 2 (NaN otherwise), and a sample of identical values gives a zero-width CI.
struct Location {
  std::int64_t n = 0;               // sample size
  double mean = 0, median = 0;
  double q1 = 0, q3 = 0;            // 25 % and 75 % quantiles (linear interpolation)
  double iqr = 0;                   // q3 − q1
  double ci_low = 0, ci_high = 0;   // t-interval for the mean at the requested confidence
};

// A share hits/n with its Wilson score interval; p, low, high are NaN when n = 0.
struct Share {
  std::int64_t hits = 0, n = 0;
  double p = 0, low = 0, high = 0;
};

// Quantile q ∈ [0, 1] of `sorted` (ascending, non-empty): NumPy's default "linear" method.
double quantile_sorted(const std::vector<double>& sorted, double q);
// Location of `values` (finite; the caller drops NaN); confidence ∈ (0, 1) for the t-interval.
Location locate(std::vector<double> values, double confidence);
// Wilson score interval for hits out of n at the given confidence.
Share wilson(std::int64_t hits, std::int64_t n, double confidence);

// Standard normal quantile Φ⁻¹(p), p ∈ (0, 1) (Acklam's rational approximation refined by one
// Halley step: |error| < 1e-13).
double normal_quantile(double p);
// Student-t quantile with `dof` > 0 degrees of freedom, p ∈ (0, 1): inverts the CDF (regularised
// incomplete beta, Lentz continued fraction) by bisection to 1e-12 relative.
double student_t_quantile(double p, double dof);

}  // namespace hmco::summary
