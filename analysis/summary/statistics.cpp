#include "analysis/summary/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace hmco::summary {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Continued fraction of the incomplete beta function (modified Lentz), converges for x < (a+1)/(a+b+2).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-15;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < kEps) break;
  }
  return h;
}

// log(Γ(a + b) / (Γ(a) Γ(b))) without the cancellation of three large lgamma values: for
// max(a, b) ≥ 10 the difference log Γ(A + s) − log Γ(A) (A = max, s = min) comes from Stirling's
// series, whose 8 terms leave < 1e-16 at A ≥ 10.
double log_inverse_beta(double a, double b) {
  const double big = std::max(a, b), small = std::min(a, b);
  if (big < 10) return std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b);
  auto series = [](double x) {  // Σ B_2k / (2k (2k − 1) x^(2k−1)), k = 1..8
    const double r = 1 / (x * x);
    return (1.0 / 12 + r * (-1.0 / 360 + r * (1.0 / 1260 + r * (-1.0 / 1680 + r * (1.0 / 1188 +
           r * (-691.0 / 360360 + r * (1.0 / 156 + r * (-3617.0 / 122400)))))))) / x;
  };
  const double ratio = (big - 0.5) * std::log1p(small / big) + small * std::log(big + small) - small +
                       (series(big + small) - series(big));
  return ratio - std::lgamma(small);
}

// Regularised incomplete beta I_x(a, b), given x and y = 1 − x each to full relative accuracy (so
// x near 1 keeps the digits of y).
double incomplete_beta(double a, double b, double x, double y) {
  if (x <= 0) return 0;
  if (y <= 0) return 1;
  const double log_x = x < 0.5 ? std::log(x) : std::log1p(-y);
  const double log_y = y < 0.5 ? std::log(y) : std::log1p(-x);
  const double front = std::exp(log_inverse_beta(a, b) + a * log_x + b * log_y);
  if (x < (a + 1) / (a + b + 2)) return front * beta_continued_fraction(a, b, x) / a;
  return 1 - front * beta_continued_fraction(b, a, y) / b;
}

// Student-t probabilities for t ≥ 0, each written so that it keeps its relative accuracy where the
// quantile search needs it: the upper tail P(T > t) and the centre P(0 < T < t).
double student_t_tail(double t, double dof) {
  const double t2 = t * t;
  return 0.5 * incomplete_beta(dof / 2, 0.5, dof / (dof + t2), t2 / (dof + t2));
}
double student_t_centre(double t, double dof) {
  const double t2 = t * t;
  return 0.5 * incomplete_beta(0.5, dof / 2, t2 / (dof + t2), dof / (dof + t2));
}

}  // namespace

double quantile_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  return sorted[lo] + frac * (sorted[hi] - sorted[lo]);
}

Location locate(std::vector<double> values, double confidence) {
  Location out;
  out.n = static_cast<std::int64_t>(values.size());
  if (values.empty()) {
    out.mean = out.median = out.q1 = out.q3 = out.iqr = out.ci_low = out.ci_high = kNaN;
    return out;
  }
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double v : values) sum += v;  // ascending order, one by one (hmco.stats does the same)
  out.mean = sum / static_cast<double>(out.n);
  out.median = quantile_sorted(values, 0.5);
  out.q1 = quantile_sorted(values, 0.25);
  out.q3 = quantile_sorted(values, 0.75);
  out.iqr = out.q3 - out.q1;
  if (out.n < 2) {
    out.ci_low = out.ci_high = kNaN;
    return out;
  }
  double ss = 0;
  for (double v : values) ss += (v - out.mean) * (v - out.mean);
  const double sd = std::sqrt(ss / static_cast<double>(out.n - 1));
  const double t = student_t_quantile(0.5 + confidence / 2, static_cast<double>(out.n - 1));
  const double half = t * sd / std::sqrt(static_cast<double>(out.n));
  out.ci_low = out.mean - half;
  out.ci_high = out.mean + half;
  return out;
}

Share wilson(std::int64_t hits, std::int64_t n, double confidence) {
  Share s;
  s.hits = hits;
  s.n = n;
  if (n <= 0) {
    s.p = s.low = s.high = kNaN;
    return s;
  }
  const double z = normal_quantile(0.5 + confidence / 2);
  const double k = static_cast<double>(hits), nn = static_cast<double>(n);
  const double z2 = z * z;
  const double centre = (k + z2 / 2) / (nn + z2);
  const double half = z / (nn + z2) * std::sqrt(k * (nn - k) / nn + z2 / 4);
  s.p = k / nn;
  s.low = hits == 0 ? 0.0 : std::max(0.0, centre - half);
  s.high = hits == n ? 1.0 : std::min(1.0, centre + half);
  return s;
}

double normal_quantile(double p) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("normal_quantile: p must lie in (0, 1)");
  // Acklam's coefficients.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01, -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x;
  if (p < p_low) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p <= 1 - p_low) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  } else {
    const double q = std::sqrt(-2 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  }
  // Halley steps on e = Φ(x) − p, e computed without cancellation: p − 1/2 and 1 − p are exact for
  // p in [1/4, 1] (Sterbenz), and so is p itself below 1/4.
  for (int step = 0; step < 2; ++step) {
    double e;
    if (p < 0.25) e = 0.5 * std::erfc(-x / std::numbers::sqrt2) - p;
    else if (p <= 0.75) e = 0.5 * std::erf(x / std::numbers::sqrt2) - (p - 0.5);
    else e = (1 - p) - 0.5 * std::erfc(x / std::numbers::sqrt2);
    const double u = e * std::sqrt(2 * std::numbers::pi) * std::exp(x * x / 2);
    x = x - u / (1 + x * u / 2);
  }
  return x;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("student_t_quantile: p must lie in (0, 1)");
  if (!(dof > 0)) throw std::invalid_argument("student_t_quantile: dof must be > 0");
  if (p == 0.5) return 0;
  if (p < 0.5) return -student_t_quantile(1 - p, dof);
  // below(t): the root lies above t. Tail form for p ≥ 3/4 (1 − p exact), centre form below
  // (p − 1/2 exact); both keep their relative accuracy there.
  const bool tail = p >= 0.75;
  const double target = tail ? 1 - p : p - 0.5;
  auto below = [&](double t) {
    return tail ? student_t_tail(t, dof) > target : student_t_centre(t, dof) < target;
  };
  double lo = 0, hi = 1;
  while (below(hi)) {
    lo = hi;
    hi *= 2;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  // Bisection to the last bit: stops when no double lies strictly between lo and hi.
  for (int i = 0; i < 2200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    (below(mid) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace hmco::summary
