// libFuzzer target over the study-config layer: any text must either load into a Study or be
// rejected with a ConfigError. Any other exception, a crash or a sanitizer report is a bug.
// Built by .ci/reliability with clang -fsanitize=fuzzer,address,undefined (not part of the CMake build);
// seed corpus: studies/**/*.toml.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "studies/config/study_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hmco::Study study = hmco::config::load_study_text(text, {}, "fuzz");
    // A loaded study must be usable: sizes and the plan text are computed from it.
    (void)study.num_runs();
    (void)hmco::config::plan_text(study);
  } catch (const hmco::config::ConfigError&) {
    // the expected answer to bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_study_config: unexpected %s\n", e.what());
    std::abort();
  }
  return 0;
}
