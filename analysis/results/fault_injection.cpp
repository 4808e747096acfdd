#include "analysis/results/fault_injection.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <system_error>

namespace hmco::results {

void inject_fault(const char* point) {
  static const std::string setting = [] {
    const char* text = std::getenv("HMCO_TEST_FAULT");
    return std::string(text != nullptr ? text : "");
  }();
  if (setting.empty()) return;
  const std::size_t colon = setting.rfind(':');
  if (colon == std::string::npos || setting.compare(0, colon, point) != 0) return;
  static std::mutex mutex;
  static long long seen = 0;
  const long long wanted = std::atoll(setting.c_str() + colon + 1);
  const std::lock_guard lock(mutex);
  if (++seen == wanted)
    throw std::system_error(ENOSPC, std::generic_category(),
                            std::string(point) + " (injected by HMCO_TEST_FAULT, a test-only setting)");
}

}  // namespace hmco::results
