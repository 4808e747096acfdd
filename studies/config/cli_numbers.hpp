#pragma once
// Strict parsing of the numbers given on the command line (--seed, --threads, --steps, --param, …).
// CLI11's own conversion saturated (--seed 99999999999999999999 ran with 2^63−1), accepted NaN and
// inf, and printed DBL_MAX's 309 digits as a bound; these parse the text exactly (std::from_chars:
// no locale, no leading space or '+', no hex, nothing after the number) and say what is allowed in
// the notation of the key table ("[0, 1e6]", "(0, inf)").
#include <cstdint>
#include <string>
#include <string_view>

namespace hmco::config {

// An integer in [lo, hi]. Returns "" and sets *out, or the message, e.g.
// "--seed 99999999999999999999 is out of range: allowed [0, 2^63-1]"; `range` replaces the
// interval text in the message when given (e.g. "[0, 2^63-1]", "[0, cells - 1]").
std::string parse_int_arg(std::string_view option, std::string_view text, std::int64_t lo, std::int64_t hi,
                          std::int64_t* out, std::string_view range = {});

// A finite number in the interval (open ends per flag). NaN and ±inf are refused.
std::string parse_number_arg(std::string_view option, std::string_view text, double lo, double hi, bool lo_open,
                             bool hi_open, double* out, std::string_view range = {});

}  // namespace hmco::config
