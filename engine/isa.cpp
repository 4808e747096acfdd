#include "engine/isa.hpp"

#include <cstdlib>
#include <cstring>
#include <initializer_list>

namespace hmco {

bool isa_supported(Isa isa) {
  switch (isa) {
    case Isa::kBaseline: return true;
    case Isa::kAvx2: return __builtin_cpu_supports("avx2");
    case Isa::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
  }
  return false;
}

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::kBaseline: return "baseline";
    case Isa::kAvx2: return "avx2";
    case Isa::kAvx512: return "avx512";
  }
  return "unknown";
}

static Isa choose_isa() {
  Isa best = isa_supported(Isa::kAvx512) ? Isa::kAvx512 : isa_supported(Isa::kAvx2) ? Isa::kAvx2 : Isa::kBaseline;
  if (const char* forced = std::getenv("HMCO_ISA")) {
    for (Isa isa : {Isa::kBaseline, Isa::kAvx2, Isa::kAvx512})
      if (std::strcmp(forced, isa_name(isa)) == 0 && isa_supported(isa)) best = isa;
  }
  return best;
}

Isa active_isa() {
  static const Isa isa = choose_isa();
  return isa;
}

}  // namespace hmco
