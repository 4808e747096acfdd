#include "analysis/sensitivity/sobol_indices.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "analysis/summary/statistics.hpp"
#include "engine/rng.hpp"

namespace hmco::sensitivity {
namespace {

// The estimates over the base rows `rows` (indices into the blocks, repeats allowed).
struct Estimate {
  double variance = kNaN;
  std::vector<double> s1, st;
};

Estimate estimate(std::span<const double> y, int d, std::int64_t N, const std::vector<std::int64_t>& rows) {
  const auto block = [&](int b, std::int64_t j) { return y[static_cast<std::size_t>(b * N + j)]; };
  const double n = static_cast<double>(rows.size());
  double sum = 0;
  for (std::int64_t j : rows) sum += block(0, j) + block(1, j);
  const double mean = sum / (2 * n);
  double ss = 0;
  for (std::int64_t j : rows) {
    const double a = block(0, j) - mean, b = block(1, j) - mean;
    ss += a * a + b * b;
  }
  Estimate e;
  e.variance = ss / (2 * n);
  e.s1.assign(static_cast<std::size_t>(d), kNaN);
  e.st.assign(static_cast<std::size_t>(d), kNaN);
  if (!(e.variance > 0)) return e;
  for (int i = 0; i < d; ++i) {
    double first = 0, total = 0;
    for (std::int64_t j : rows) {
      const double a = block(0, j), b = block(1, j), ab = block(2 + i, j);
      first += (b - mean) * (ab - a);
      total += (a - ab) * (a - ab);
    }
    e.s1[static_cast<std::size_t>(i)] = first / n / e.variance;
    e.st[static_cast<std::size_t>(i)] = total / (2 * n) / e.variance;
  }
  return e;
}

// The percentile interval of the finite values of `v` (header comment).
std::pair<double, double> percentile_interval(std::vector<double> v, double confidence) {
  std::erase_if(v, [](double x) { return !std::isfinite(x); });
  std::sort(v.begin(), v.end());
  return {summary::quantile_sorted(v, (1 - confidence) / 2), summary::quantile_sorted(v, (1 + confidence) / 2)};
}

}  // namespace

void validate(const BootstrapOptions& o) {
  if (o.resamples < kMinResamples || o.resamples > kMaxResamples)
    throw std::invalid_argument("bootstrap resamples = " + std::to_string(o.resamples) + ": must be in [" +
                                std::to_string(kMinResamples) + ", " + std::to_string(kMaxResamples) + "]");
  if (!(o.confidence > 0 && o.confidence < 1))
    throw std::invalid_argument("bootstrap confidence = " + std::to_string(o.confidence) + ": must be in (0, 1)");
}

std::int64_t bootstrap_row(std::uint64_t seed, std::uint64_t b, std::uint64_t k, std::int64_t n) {
  const std::uint64_t block = k / 4;
  const Philox4x32Block words = philox4x32_10(
      {static_cast<std::uint32_t>(block), static_cast<std::uint32_t>(block >> 32), static_cast<std::uint32_t>(b),
       static_cast<std::uint32_t>(b >> 32)},
      {static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)});
  return static_cast<std::int64_t>((static_cast<std::uint64_t>(words[k % 4]) * static_cast<std::uint64_t>(n)) >> 32);
}

SobolResult saltelli_indices(std::span<const double> y, int d, const BootstrapOptions& options) {
  validate(options);
  if (d < 1) throw std::invalid_argument("saltelli_indices: d = " + std::to_string(d) + " factors, need at least 1");
  const std::size_t width = static_cast<std::size_t>(d) + 2;
  if (y.size() % width != 0)
    throw std::invalid_argument("saltelli_indices: " + std::to_string(y.size()) + " values is not N (d + 2) with d = " +
                                std::to_string(d));
  const std::int64_t N = static_cast<std::int64_t>(y.size() / width);
  if (N < 2)
    throw std::invalid_argument("saltelli_indices: N = " + std::to_string(N) + " base samples, need at least 2");

  SobolResult out;
  out.base_rows = N;
  out.factors.assign(static_cast<std::size_t>(d), SobolIndex{});
  std::vector<std::int64_t> kept;
  for (std::int64_t j = 0; j < N; ++j) {
    bool finite = true;
    for (std::size_t b = 0; b < width; ++b) finite = finite && std::isfinite(y[b * static_cast<std::size_t>(N) + static_cast<std::size_t>(j)]);
    if (finite) kept.push_back(j);
  }
  out.used = static_cast<std::int64_t>(kept.size());
  out.dropped = N - out.used;
  if (out.used < 2) {
    out.reason = std::to_string(out.used) + " of " + std::to_string(N) +
                 " base rows have a finite value in every block; the indices need at least 2";
    return out;
  }
  const Estimate point = estimate(y, d, N, kept);
  out.variance = point.variance;
  if (!(point.variance > 0)) {
    out.reason = "the outcome does not vary over A and B (V = 0)";
    return out;
  }
  const std::size_t B = static_cast<std::size_t>(options.resamples);
  std::vector<std::vector<double>> s1(static_cast<std::size_t>(d), std::vector<double>(B)), st = s1;
  std::vector<std::int64_t> rows(kept.size());
  for (std::size_t b = 0; b < B; ++b) {
    for (std::size_t k = 0; k < rows.size(); ++k)
      rows[k] = kept[static_cast<std::size_t>(bootstrap_row(options.seed, b, k, out.used))];
    const Estimate e = estimate(y, d, N, rows);
    for (std::size_t i = 0; i < static_cast<std::size_t>(d); ++i) s1[i][b] = e.s1[i], st[i][b] = e.st[i];
  }
  for (std::size_t i = 0; i < static_cast<std::size_t>(d); ++i) {
    SobolIndex& x = out.factors[i];
    x.s1 = point.s1[i];
    x.st = point.st[i];
    std::tie(x.s1_low, x.s1_high) = percentile_interval(std::move(s1[i]), options.confidence);
    std::tie(x.st_low, x.st_high) = percentile_interval(std::move(st[i]), options.confidence);
  }
  return out;
}

}  // namespace hmco::sensitivity
