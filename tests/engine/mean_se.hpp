#pragma once
// Sample mean and its standard error, for tolerances derived from standard errors.
#include <cmath>
#include <vector>

namespace hmco::testing {

struct MeanSe {
  double mean = 0, se = 0;
};

inline MeanSe mean_se(const std::vector<double>& x) {
  MeanSe m;
  for (double v : x) m.mean += v / x.size();
  double ss = 0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  m.se = std::sqrt(ss / (x.size() - 1) / x.size());
  return m;
}

}  // namespace hmco::testing
