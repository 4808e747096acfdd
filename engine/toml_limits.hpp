#pragma once
// Size and depth limits on TOML text, checked before the text reaches toml++. toml++ recurses once
// per dotted key part (and per nested value), so `a.b.c.….z = 1` with 50 000 parts overflows the
// stack; every path into the parser (study files, --set, the config stored in a result file) scans
// the text here first. The numbers are engine/limits.hpp's; the Python side (analysis/python/hmco/
// toml_limits.py) reads the same ones.
//
// The scanner is a single iterative pass, linear in the text: it knows strings (basic, literal,
// multi-line), comments, table headers, keys and values well enough to count dotted key parts and
// the nesting of arrays / inline tables. It validates nothing else; toml++ does that afterwards.
// No dependency on toml++ or the config layer, so any target that parses TOML can link it.
#include <cstddef>
#include <string>
#include <string_view>

#include "engine/limits.hpp"

namespace hmco {

inline constexpr std::size_t kMaxKeyParts = limits::kMaxKeyParts;   // dotted parts of one key
inline constexpr std::size_t kMaxNesting = limits::kMaxNesting;     // arrays / inline tables inside each other
inline constexpr std::size_t kMaxTomlBytes = limits::kMaxTextBytes;  // 16 MiB of text

struct TomlScan {
  std::string error;      // empty = within the limits, else e.g. "key has 50000 dotted parts, at most 16 allowed"
  std::size_t line = 0;   // 1-based line of the violation; 0 = the text as a whole (its size)
  std::size_t first_comment = std::string_view::npos;  // byte offset of the first comment's '#'
};

TomlScan scan_toml(std::string_view text);

// "SOURCE:LINE: ERROR" (or "SOURCE: ERROR" for the size); empty when the scan found nothing.
std::string toml_limit_message(const TomlScan& scan, std::string_view source);

}  // namespace hmco
