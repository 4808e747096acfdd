#include "studies/python/limits_module.hpp"

#include <cctype>

#include "engine/limits.hpp"

namespace hmco::python {

namespace {

// A Python string literal's body.
std::string escaped(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string limits_module_text() {
  std::string out =
      "\"\"\"The size limits of a study, its journal and its result file: engine/limits.hpp, as numbers.\n"
      "\n"
      "Generated from engine/limits.hpp (hmco._core.limits_module()); do not edit. After a change there, rebuild\n"
      "hmco_python and write this file again:\n"
      "    PYTHONPATH=analysis/python HMCO_CORE=$(ls build/release/python/hmco/_core*.so) /usr/bin/python3 -c \\\n"
      "        \"from hmco.study import _core; open('analysis/python/hmco/limits.py', 'w').write(_core().limits_module())\"\n"
      "tests/python/test_limits.py fails while this file differs from what the build's table generates.\n"
      "\"\"\"\n\n";
  std::string limits = "# Every limit by name: (max, the result-file dimension it bounds or \"\", meaning).\nLIMITS = {\n";
  std::string dimensions = "# The longest each result-file dimension may be.\nDIMENSION_MAX = {\n";
  for (const limits::Limit& l : limits::all()) {
    std::string constant = "MAX_";
    for (char c : l.name) constant += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const std::string max = std::to_string(l.max);
    out += constant + " = " + max + "  # " + std::string(l.meaning) + "\n";
    limits += "    \"" + std::string(l.name) + "\": (" + constant + ", \"" + std::string(l.dimension) + "\", \"" +
              escaped(l.meaning) + "\"),\n";
    if (!l.dimension.empty()) dimensions += "    \"" + std::string(l.dimension) + "\": " + constant + ",\n";
  }
  return out + "\n" + limits + "}\n\n" + dimensions + "}\n";
}

}  // namespace hmco::python
