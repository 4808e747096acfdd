#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "engine/update.hpp"

namespace hmco {
namespace {

TEST(StepSize, Schedules) {
  LearningOptions o;
  o.alpha0 = 0.9;
  o.alpha_schedule = AlphaSchedule::kHarmonic;
  EXPECT_DOUBLE_EQ(step_size(o, 1), 0.9);
  EXPECT_DOUBLE_EQ(step_size(o, 3), 0.3);
  o.alpha_schedule = AlphaSchedule::kConstant;
  EXPECT_DOUBLE_EQ(step_size(o, 7), 0.9);
  o.alpha_schedule = AlphaSchedule::kPower;
  o.alpha_power = 0.5;
  EXPECT_DOUBLE_EQ(step_size(o, 4), 0.45);
}

TEST(LmLambda, DecaysGeometrically) {
  LearningOptions o;
  o.lm_lambda0 = 0.5;
  o.lm_lambda_decay = 0.5;
  EXPECT_DOUBLE_EQ(lm_lambda(o, 1), 0.5);
  EXPECT_DOUBLE_EQ(lm_lambda(o, 3), 0.125);
}

TEST(UpdateStep, SgaLmAndNatural) {
  LearningOptions o;
  o.alpha0 = 0.8;
  o.alpha_schedule = AlphaSchedule::kHarmonic;
  o.lm_lambda0 = 0.2;
  o.lm_lambda_decay = 0.5;
  Eigen::VectorXd g(2);
  g << 1.0, -2.0;
  Eigen::MatrixXd f(2, 2);
  f << 2.0, 0.5, 0.5, 1.0;
  o.update = UpdateRule::kSga;
  EXPECT_TRUE(update_step(o, 2, g, f).isApprox(0.4 * g));
  o.update = UpdateRule::kLm;
  EXPECT_TRUE(update_step(o, 2, g, f).isApprox((0.4 + 0.1) * g));  // Eq. 4.9 with λ_2 = 0.1
  o.update = UpdateRule::kNatural;
  Eigen::MatrixXd damped = f;
  damped.diagonal().array() += 0.1;
  const Eigen::VectorXd want = 0.4 * damped.inverse() * g;
  EXPECT_TRUE(update_step(o, 2, g, f).isApprox(want, 1e-12));
}

TEST(Box, ProjectsEachComponent) {
  const double inf = std::numeric_limits<double>::infinity();
  double lo[3] = {1, -inf, 0}, hi[3] = {250, inf, 1};
  double theta[3] = {-5, -1e9, 0.5};
  project_to_box(lo, hi, 3, theta);
  EXPECT_EQ(theta[0], 1);
  EXPECT_EQ(theta[1], -1e9);
  EXPECT_EQ(theta[2], 0.5);
}

}  // namespace
}  // namespace hmco
