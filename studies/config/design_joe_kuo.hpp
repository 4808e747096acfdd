#pragma once
// The Sobol' direction numbers of Joe and Kuo (new-joe-kuo-6.21201), for the first kSobolDims
// dimensions: enough for a Saltelli design (2d dimensions) of kMaxDesignFactors factors.
#include <array>
#include <cstdint>

namespace hmco::config {

inline constexpr int kSobolDims = 64;
inline constexpr int kMaxDesignFactors = kSobolDims / 2;  // Saltelli needs 2d dimensions

// One line of the file: dimension d (2, 3, …), degree s of its primitive polynomial, the
// polynomial's inner coefficients a (bits a_1 … a_{s-1}, a_1 most significant), and the initial
// direction integers m_1 … m_s.
struct JoeKuoLine {
  int d = 0;
  int s = 0;
  std::uint32_t a = 0;
  std::array<std::uint32_t, 9> m{};
};

extern const std::array<JoeKuoLine, kSobolDims - 1> kJoeKuo;

}  // namespace hmco::config
