// The vectorised kernels give the same bits at every instruction-set level the CPU has, and the
// branch-free math equals libm to an ulp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "engine/fast_math.hpp"
#include "engine/isa.hpp"
#include "engine/rng.hpp"
#include "engine/scenarios/joystick/joystick_kernel.hpp"
#include "engine/scenarios/seesaw/seesaw_builders.hpp"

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

// sincos_turns picks the quadrant from k's bits: right at and beside every quarter turn (t = 1 a
// full turn), and a NaN turn gives NaN unchanged (no swap, no sign flip).
TEST(FastMath, SincosTurnsQuadrantsAtTheirBoundaries) {
  for (int q = 0; q <= 4; ++q) {
    double t = q * 0.25;
    for (int i = 0; i < 40; ++i) t = std::nextafter(t, -1.0);
    for (int i = 0; i < 80; ++i, t = std::nextafter(t, 2.0)) {
      if (t < 0.0 || t > 1.0) continue;
      double s, c;
      sincos_turns(t, &s, &c);
      const long double angle = 2.0L * 3.141592653589793238462643383279502884L * t;
      ASSERT_LE(std::fabs(s - static_cast<double>(sinl(angle))), 2.3e-16) << t;
      ASSERT_LE(std::fabs(c - static_cast<double>(cosl(angle))), 2.3e-16) << t;
    }
  }
  const double nan = std::nan("");
  double s, c;
  sincos_turns(nan, &s, &c);
  EXPECT_TRUE(std::isnan(s) && std::isnan(c));
  EXPECT_EQ(std::signbit(s), std::signbit(nan));
  EXPECT_EQ(std::signbit(c), std::signbit(nan));
  sincos_turns(-nan, &s, &c);
  EXPECT_EQ(std::signbit(s), std::signbit(-nan));
  EXPECT_EQ(std::signbit(c), std::signbit(-nan));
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

#include "engine/scenarios/seesaw/seesaw.hpp"
#include "study_fixtures.hpp"

namespace hmco {
namespace {

TEST(Isa, SeesawKernelIsBitIdenticalAcrossLevels) {
  // Two agents (kp by gain exploration, kd by action exploration), human noise, 203 lanes.
  CellOptions cell = testing::seesaw_cell();
  seesaw_options(cell).human_noise = 0.3;
  cell.agents.clear();
  cell.agents.push_back(testing::seesaw_agent("m1", {0, 1}, 1.5, 4.0, 2.0, Exploration::kGain));
  cell.agents.push_back(testing::seesaw_agent("m2", {1}, 0.7, 0.0, 3.0, Exploration::kAction));
  const Study study = testing::single_cell_study(cell, 1);
  std::vector<std::vector<double>> outputs;
  for (Isa isa : {Isa::kBaseline, Isa::kAvx2, Isa::kAvx512}) {
    if (!isa_supported(isa)) continue;
    const int n = 203;
    Lanes lanes = make_lanes(study, n);
    SeesawScenario seesaw(&lanes);
    seesaw.isa = isa;
    for (int lane = 0; lane < n; ++lane) {
      lanes.stream_id[lane] = lane;
      for (std::size_t a = 0; a < 2; ++a) {
        for (int h = 0; h < lanes.agents[a].params; ++h) lanes.agents[a].theta(lane, h) = cell.agents[a].init[h];
        lanes.agents[a].sigma_sqrt[lane] = std::sqrt(cell.agents[a].sigma);
      }
      seesaw.start_run(lane);
    }
    std::vector<double> all;
    for (int k = 0; k < 50; ++k) {
      seesaw.step(0, n);
      lanes.run_steps += 1;
      all.insert(all.end(), lanes.reward.data(), lanes.reward.data() + n);
      for (const Eigen::ArrayXd& out : lanes.step_outputs) all.insert(all.end(), out.data(), out.data() + n);
    }
    for (const AgentLanes& a : lanes.agents) all.insert(all.end(), a.score.data(), a.score.data() + a.score.size());
    all.insert(all.end(), seesaw.angle.data(), seesaw.angle.data() + n);
    outputs.push_back(all);
  }
  for (std::size_t l = 1; l < outputs.size(); ++l)
    EXPECT_EQ(std::memcmp(outputs[0].data(), outputs[l].data(), outputs[0].size() * sizeof(double)), 0) << "level " << l;
}

}  // namespace
}  // namespace hmco
