#pragma once
// Branch-free elementary functions for the sampling hot loop. They use only +, −, ×, ÷, sqrt and
// integer bit operations, so (with -ffp-contract=off) every ISA, vector width and scalar tail
// computes the same bits — which libm does not promise (glibc picks FMA or non-FMA kernels by
// CPU) — and the compiler can vectorise the loops that call them across lanes.
#include <bit>
#include <cstdint>
#include <numbers>

namespace hmco {

// An integer 0 ≤ n < 2⁵² as a double without an int→double conversion instruction (SSE2 has
// none for 64-bit or unsigned integers): place n in the mantissa of 2⁵² and subtract 2⁵².
inline double small_uint_to_double(std::uint64_t n) {
  return std::bit_cast<double>(0x4330000000000000ULL | n) - 0x1p52;
}

// Natural log of x in (0, 1] (as from uniform_open). x = m·2^e with m in [√½, √2); then
// log m = 2 atanh(s), s = (m − 1)/(m + 1) ∈ [−0.172, 0.172], summed to s²¹ (truncation < 1e-17
// relative); e·ln 2 is added in two parts for accuracy. Max error ≈ 1 ulp. Only 64-bit integer
// and/or/shift and floating-point operations, so it vectorises even on SSE2.
inline double log_unit(double x) {
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  double exponent = small_uint_to_double((bits >> 52) & 0x7ff) - 1023.0;
  double m = std::bit_cast<double>((bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL);  // [1, 2)
  const bool big = m > 1.41421356237309504880;  // move [√2, 2) to [√½, 1): exact halving
  m = big ? 0.5 * m : m;
  exponent = big ? exponent + 1.0 : exponent;
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double p = 1.0 / 21;
  p = p * s2 + 1.0 / 19;
  p = p * s2 + 1.0 / 17;
  p = p * s2 + 1.0 / 15;
  p = p * s2 + 1.0 / 13;
  p = p * s2 + 1.0 / 11;
  p = p * s2 + 1.0 / 9;
  p = p * s2 + 1.0 / 7;
  p = p * s2 + 1.0 / 5;
  p = p * s2 + 1.0 / 3;
  const double log_m = 2.0 * s + 2.0 * s * s2 * p;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 split: hi has 32 significant bits
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  return exponent * kLn2Hi + (log_m + exponent * kLn2Lo);
}

// e^x, with x clamped to [−708, 709] (so 2^k stays a normal number; e^−708 ≈ 3e-308, and below it
// the true value differs from the clamped one by < 3e-308 absolutely; NaN stays NaN). x = k·ln 2 + r
// with k the nearest integer to x/ln 2 (the 1.5·2⁵² rounding trick, whose bits also hold k) and
// |r| ≤ ln 2/2 (Cody–Waite: k·ln2_hi is exact), e^r by its Taylor series to r¹³ (truncation
// < 5e-18 relative), then ×2^k built from k's bits. Max error ≈ 1 ulp. Only 64-bit integer
// add/shift and floating-point +, −, ×, so it vectorises even on SSE2 and every ISA gives the same bits.
inline double exp_bounded(double x) {
  x = x < -708.0 ? -708.0 : x;
  x = x > 709.0 ? 709.0 : x;
  constexpr double kInvLn2 = 1.44269504088896338700e+00;
  constexpr double kShift = 0x1.8p52;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // ln 2 split as in log_unit: hi has 32 bits
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double shifted = x * kInvLn2 + kShift;  // k + 1.5·2⁵², k = nearest integer to x/ln 2
  const double k = shifted - kShift;
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  const double er = 1.0 + (r + r * r * p);
  // The low bits of `shifted` are k in two's complement; 2^k = (k + 1023) << 52, −1021 ≤ k ≤ 1023.
  const std::uint64_t k_bits = std::bit_cast<std::uint64_t>(shifted) - std::bit_cast<std::uint64_t>(kShift);
  const double scale = std::bit_cast<double>((k_bits + 1023) << 52);
  return er * scale;
}

// sin and cos of 2π·t for t in [0, 1): reduced exactly to the nearest quarter turn (t·4 and its
// rounding by the 2⁵² trick are exact), then Taylor series to x¹⁵ / x¹⁶ on |x| ≤ π/4
// (truncation < 2e-17), and the quadrant's swap and signs chosen by floating-point compares.
// Max error ≈ 1 ulp.
inline void sincos_turns(double t, double* sine, double* cosine) {
  const double quarters = t * 4.0;                           // exact: power of two
  const double rounded = quarters + 0x1p52;                  // k in the low mantissa bits
  const double k = rounded - 0x1p52;                         // nearest integer 0..4 (ties to even)
  const double x = (quarters - k) * (std::numbers::pi / 2);  // |x| ≤ π/4
  const double x2 = x * x;
  double sp = -1.0 / 1307674368000.0;  // −1/15!
  sp = sp * x2 + 1.0 / 6227020800.0;   // 1/13!
  sp = sp * x2 - 1.0 / 39916800.0;
  sp = sp * x2 + 1.0 / 362880.0;
  sp = sp * x2 - 1.0 / 5040.0;
  sp = sp * x2 + 1.0 / 120.0;
  sp = sp * x2 - 1.0 / 6.0;
  const double s = x + x * x2 * sp;
  double cp = 1.0 / 20922789888000.0;  // 1/16!
  cp = cp * x2 - 1.0 / 87178291200.0;
  cp = cp * x2 + 1.0 / 479001600.0;
  cp = cp * x2 - 1.0 / 3628800.0;
  cp = cp * x2 + 1.0 / 40320.0;
  cp = cp * x2 - 1.0 / 720.0;
  cp = cp * x2 + 1.0 / 24.0;
  cp = cp * x2 - 0.5;
  const double c = 1.0 + x2 * cp;
  // Angle = k·π/2 + x; k = 4 is a full turn. The quadrant q = k mod 4 from k's bits: odd q swaps
  // sine and cosine, q = 2, 3 negate the sine and q = 1, 2 the cosine, by flipping the sign bit
  // (what unary minus does). A NaN t leaves q = 0: no swap, no sign change.
  // All in 64-bit and/or/xor/shift (no 64-bit integer compare, which SSE2 lacks), so it vectorises there too.
  const std::uint64_t q = std::bit_cast<std::uint64_t>(k == k ? rounded : 0x1p52) & 3;
  const std::uint64_t swap = 0 - (q & 1);  // all ones for odd q
  const std::uint64_t sb = std::bit_cast<std::uint64_t>(s), cb = std::bit_cast<std::uint64_t>(c);
  const std::uint64_t flip = (sb ^ cb) & swap;  // swapping = xor-ing both with their difference
  const std::uint64_t sin_abs = sb ^ flip, cos_abs = cb ^ flip;
  *sine = std::bit_cast<double>(sin_abs ^ ((q & 2) << 62));
  *cosine = std::bit_cast<double>(cos_abs ^ (((q + 1) & 2) << 62));
}

// sin and cos of an angle in radians: reduced to turns in [0, 1) first (one rounding of the
// angle's fraction of 2π, ~1e-16 relative), then sincos_turns. For policy means, not for angles
// that must keep full relative precision near multiples of 2π.
inline void sincos_radians(double angle, double* sine, double* cosine) {
  // |turns| ≥ 2⁵² is an integer (fraction 0); clamped (std::clamp's comparisons, as selects).
  const double t = angle * (0.5 / std::numbers::pi);
  double turns = t < -0x1p52 ? -0x1p52 : (0x1p52 < t ? 0x1p52 : t);
  // The whole part of |turns| ≤ 2⁵², exactly: round to an integer by the 2⁵² trick (|turns| + 2⁵²
  // < 2⁵³ + 1 has ulp 1), step down where that rounded up. The value of the integer cast it
  // replaces, sign of zero included in the difference below, but with no double→int64 conversion
  // (SSE2 and AVX2 have no packed one), so the loops calling it vectorise at every level.
  const double magnitude = turns < 0.0 ? -turns : turns;
  const double rounded = (magnitude + 0x1p52) - 0x1p52;
  const double whole = rounded > magnitude ? rounded - 1.0 : rounded;
  turns -= turns < 0.0 ? -whole : whole;                            // (−1, 1)
  turns += turns < 0.0 ? 1.0 : 0.0;                                 // [0, 1]
  // turns = 1 (a tiny negative fraction plus 1) gives sincos_turns(0)'s bits: k = 4 is a full turn.
  sincos_turns(turns, sine, cosine);
}

}  // namespace hmco
