#include "analysis/summary/summary_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace hmco::summary {

std::string number_text(double v, int significant) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string fixed_text(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  if (buf[0] == '-' && std::strtod(buf, nullptr) == 0) return buf + 1;  // no "-0.00"
  return buf;
}

std::string value_text(double v, bool angle) { return angle ? fixed_text(v, 2) : number_text(v); }

std::string interval_text(double lo, double hi, bool angle) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return "n/a";
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + a + ", " + b + "]".
  std::string out = "[";
  out += value_text(lo, angle);
  out += ", ";
  out += value_text(hi, angle);
  out += ']';
  return out;
}

std::string share_text(const Share& s) {
  if (s.n == 0) return "n/a";
  return fixed_text(100 * s.p, 1) + "% [" + fixed_text(100 * s.low, 1) + ", " + fixed_text(100 * s.high, 1) + "]";
}

std::string median_iqr_text(const Location& l) {
  if (l.n == 0) return "n/a";
  return number_text(l.median) + " (" + number_text(l.iqr) + ")";
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[48];
  const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

}  // namespace hmco::summary
