#pragma once
// Runtime choice of the instruction set for the vectorised hot kernels. Every kernel is compiled
// for each level from one source; the arithmetic is IEEE +, −, ×, ÷, sqrt only, with FMA
// contraction off (-ffp-contract=off), so all levels give the same bits — tests compare them.
// HMCO_ISA=baseline|avx2|avx512 in the environment forces a level (benchmarks, tests); a level
// the CPU lacks falls back to the best it has.
namespace hmco {

enum class Isa { kBaseline = 0, kAvx2 = 1, kAvx512 = 2 };  // baseline = x86-64 SSE2

bool isa_supported(Isa isa);
// Chosen on the first call and fixed for the process (a function-local static: the one piece of
// engine state not passed in, because every kernel call site would otherwise carry it). Scenarios
// and the block runner hold it in a member initialised from here, which tests may set.
Isa active_isa();
const char* isa_name(Isa isa);

}  // namespace hmco
