#pragma once
// How the summary writes numbers: for a terminal table (%g, fixed decimals, intervals, shares) and
// for CSV (the shortest text that reads back as the same double). "n/a" where there is no value.
#include <string>

#include "analysis/summary/statistics.hpp"

namespace hmco::summary {

std::string number_text(double v, int significant = 4);
// Degrees and other display values: fixed decimals read better in a column than %g; never "-0.00".
std::string fixed_text(double v, int decimals);
// Angles with two decimals, everything else as number_text.
std::string value_text(double v, bool angle);
std::string interval_text(double lo, double hi, bool angle);  // "[lo, hi]"
std::string share_text(const Share& s);                       // "p% [low, high]"
std::string median_iqr_text(const Location& l);               // "median (IQR)"

std::string csv_number(double v);
std::string csv_field(const std::string& s);  // quoted when it holds ',', '"' or a newline

}  // namespace hmco::summary
