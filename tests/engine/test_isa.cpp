// The vectorised kernels give the same bits at every instruction-set level the CPU has, and the
// branch-free math equals libm to an ulp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "engine/fast_math.hpp"
#include "engine/isa.hpp"
#include "engine/rng.hpp"
#include "engine/scenarios/joystick_kernel.hpp"

namespace hmco {
namespace {

TEST(FastMath, LogAndSincosWithinAnUlpOfLibm) {
  for (std::uint32_t i = 0; i < 200000; ++i) {
    const auto w = draw_block(5, 0, i, DrawPurpose::kStep0);
    const double u = uniform_open(w[0]);
    const double ref = std::log(u);
    ASSERT_LE(std::fabs(log_unit(u) - ref), 2 * 0x1p-52 * std::fabs(ref)) << u;
    const double t = static_cast<double>(w[1]) * 0x1p-32;
    double s, c;
    sincos_turns(t, &s, &c);
    // Reference in long double: 2πt rounded to double alone would err by ~1e-15.
    const long double angle = 2.0L * 3.141592653589793238462643383279502884L * t;
    ASSERT_LE(std::fabs(s - static_cast<double>(sinl(angle))), 2.3e-16) << t;
    ASSERT_LE(std::fabs(c - static_cast<double>(cosl(angle))), 2.3e-16) << t;
    sincos_radians(40.0 * (t - 0.5), &s, &c);
    ASSERT_LE(std::fabs(s - std::sin(40.0 * (t - 0.5))), 4e-14);
  }
  double s, c;
  sincos_radians(1e300, &s, &c);  // integer number of turns: defined, finite
  EXPECT_TRUE(std::isfinite(s) && std::isfinite(c));
}

TEST(Isa, JoystickKernelIsBitIdenticalAcrossLevels) {
  const int n = 1003;  // odd: vector bodies and scalar tails both run
  std::vector<std::uint64_t> stream(n), position(n);
  std::vector<double> cpsi(n), spsi(n), sd(n), dts(n, 1.0 / 60), side(n, 70.0), tx(n), ty(n), x0(n), y0(n);
  for (int i = 0; i < n; ++i) {
    const auto w = draw_block(9, i, 0, DrawPurpose::kRunStart);
    stream[i] = i * 7919u;
    position[i] = w[0];
    sincos_radians(6.0 * uniform_open(w[1]), &spsi[i], &cpsi[i]);
    sd[i] = std::sqrt(0.01 + uniform_open(w[2]));
    tx[i] = 70 * uniform_open(w[3]);
    ty[i] = i % 5 == 0 ? 0.0 : 35.0;
    x0[i] = i % 7 == 0 ? 0.0 : 70 * uniform_open(w[0] ^ w[1]);  // some on the wall
    y0[i] = i % 11 == 0 ? tx[i] : 20.0;
  }
  std::vector<std::vector<double>> outputs;
  std::vector<Isa> levels;
  for (Isa isa : {Isa::kBaseline, Isa::kAvx2, Isa::kAvx512}) {
    if (!isa_supported(isa)) continue;
    std::vector<double> cx = x0, cy = y0, reward(n), remaining(n), score(n);
    joystick_step_kernel(isa, 0, n, 42, stream.data(), position.data(), cpsi.data(), spsi.data(), sd.data(),
                         dts.data(), side.data(), tx.data(), ty.data(), cx.data(), cy.data(), reward.data(),
                         remaining.data(), score.data());
    std::vector<double> all;
    for (const auto* v : {&cx, &cy, &reward, &remaining, &score}) all.insert(all.end(), v->begin(), v->end());
    outputs.push_back(all);
    levels.push_back(isa);
  }
  for (std::size_t l = 1; l < outputs.size(); ++l)
    EXPECT_EQ(std::memcmp(outputs[0].data(), outputs[l].data(), outputs[0].size() * sizeof(double)), 0)
        << isa_name(levels[l]) << " differs from baseline";
  std::printf("compared levels: %zu (active: %s)\n", outputs.size(), isa_name(active_isa()));
}

}  // namespace
}  // namespace hmco
