#include "studies/config/design_points.hpp"

#include "studies/config/design_sobol.hpp"

namespace hmco::config {

std::int64_t design_point_count(const DesignDraws& d) {
  switch (d.method) {
    case DesignMethod::kGrid: return 1;
    case DesignMethod::kSaltelli: return d.samples * (d.factors + 2);
    case DesignMethod::kMorris: return d.samples * (d.factors + 1);
    case DesignMethod::kSobol:
    case DesignMethod::kLhs:
    case DesignMethod::kRandom: return d.samples;
  }
  return 1;
}

namespace {

// Saltelli (2010): A, B, AB_1 … AB_d from base sample j = row j of the 2d-dimensional sequence.
std::vector<double> saltelli_points(const DesignDraws& d) {
  const int k = d.factors;
  const std::int64_t n = d.samples;
  const std::vector<double> base = sobol_points(2 * k, n, d.scramble, d.seed);
  std::vector<double> out(static_cast<std::size_t>(n * (k + 2) * k));
  const auto a = [&](std::int64_t j, int i) { return base[static_cast<std::size_t>(j * 2 * k + i)]; };
  const auto b = [&](std::int64_t j, int i) { return base[static_cast<std::size_t>(j * 2 * k + k + i)]; };
  for (int block = 0; block < k + 2; ++block)
    for (std::int64_t j = 0; j < n; ++j) {
      double* row = out.data() + static_cast<std::size_t>((block * n + j) * k);
      for (int i = 0; i < k; ++i) {
        const bool from_b = block == 1 || (block >= 2 && i == block - 2);
        row[i] = from_b ? b(j, i) : a(j, i);
      }
    }
  return out;
}

}  // namespace

std::vector<double> design_unit_points(const DesignDraws& d) {
  switch (d.method) {
    case DesignMethod::kGrid: return {};
    case DesignMethod::kSobol: return sobol_points(d.factors, d.samples, d.scramble, d.seed);
    case DesignMethod::kSaltelli: return saltelli_points(d);
    case DesignMethod::kLhs: return lhs_points(d.factors, d.samples, d.seed);
    case DesignMethod::kRandom: return random_points(d.factors, d.samples, d.seed);
    case DesignMethod::kMorris: return morris_points(d.factors, d.samples, d.levels, d.seed);
  }
  return {};
}

}  // namespace hmco::config
