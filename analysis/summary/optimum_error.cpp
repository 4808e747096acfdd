#include "analysis/summary/optimum_error.hpp"

#include <cmath>
#include <limits>

namespace hmco::summary {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

OptimumError no_optimum() {
  OptimumError e;
  e.value = kNaN;
  e.tolerance = kNaN;
  return e;
}

// d − 180 is exact near the boundary (Sterbenz), so d = 180 gives k = 0 and the next double above it
// k = 1; hmco.stats.wind_deg is the same expression.
std::pair<std::int64_t, double> wind(double d_deg) {
  const double k = std::ceil((d_deg - 180.0) / 360.0);
  return {static_cast<std::int64_t>(k), d_deg - 360.0 * k};
}

}  // namespace hmco::summary
