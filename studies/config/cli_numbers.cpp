#include "studies/config/cli_numbers.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "studies/config/config_error.hpp"
#include "studies/config/key_schema.hpp"

namespace hmco::config {

namespace {

std::string problem(std::string_view option, std::string_view text, const char* what, const std::string& range) {
  return std::string(option) + " " + (text.empty() ? std::string("\"\"") : shown(text)) + " " + what +
         ": allowed " + range;
}

std::string integer_range(std::int64_t lo, std::int64_t hi) {
  return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

}  // namespace

std::string parse_int_arg(std::string_view option, std::string_view text, std::int64_t lo, std::int64_t hi,
                          std::int64_t* out, std::string_view range) {
  const std::string allowed = range.empty() ? integer_range(lo, hi) : std::string(range);
  std::int64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec == std::errc::result_out_of_range && ptr == end) return problem(option, text, "is out of range", allowed);
  if (ec != std::errc() || ptr != end) return problem(option, text, "is not an integer", allowed);
  if (v < lo || v > hi) return problem(option, text, "is out of range", allowed);
  *out = v;
  return "";
}

std::string parse_number_arg(std::string_view option, std::string_view text, double lo, double hi, bool lo_open,
                             bool hi_open, double* out, std::string_view range) {
  const std::string allowed = range.empty() ? interval_text(lo, hi, lo_open, hi_open) : std::string(range);
  double v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range && ptr == end) return problem(option, text, "is out of range", allowed);
  if (ec != std::errc() || ptr != end) return problem(option, text, "is not a number", allowed);
  if (!std::isfinite(v)) return problem(option, text, "is not a finite number", allowed);
  const bool lo_ok = lo_open ? v > lo : v >= lo, hi_ok = hi_open ? v < hi : v <= hi;
  if (!lo_ok || !hi_ok) return problem(option, text, "is out of range", allowed);
  *out = v;
  return "";
}

}  // namespace hmco::config
