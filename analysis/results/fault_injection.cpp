#include "analysis/results/fault_injection.hpp"

#include <cerrno>
#include <cstdlib>
#include <mutex>
#include <system_error>

namespace hmco::results {
namespace {

// The one piece of process state in the results library, and only ever set by tests.
struct FaultPlan {
  std::mutex mutex;
  std::string point;
  long long wanted = 0, seen = 0;
};
FaultPlan& plan() {
  static FaultPlan p;
  return p;
}

}  // namespace

void configure_fault_injection(const std::string& spec) {
  FaultPlan& p = plan();
  const std::lock_guard lock(p.mutex);
  const std::size_t colon = spec.rfind(':');
  p.point = colon == std::string::npos ? std::string() : spec.substr(0, colon);
  p.wanted = colon == std::string::npos ? 0 : std::atoll(spec.c_str() + colon + 1);
  p.seen = 0;
}

void inject_fault(const char* point) {
  FaultPlan& p = plan();
  const std::lock_guard lock(p.mutex);
  if (p.point.empty() || p.point != point) return;
  if (++p.seen == p.wanted)
    throw std::system_error(ENOSPC, std::generic_category(),
                            std::string(point) + " (injected by HMCO_TEST_FAULT, a test-only setting)");
}

}  // namespace hmco::results
