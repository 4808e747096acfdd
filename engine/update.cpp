#include "engine/update.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace hmco {

double step_size(const LearningOptions& options, int t) {
  switch (options.alpha_schedule) {
    case AlphaSchedule::kHarmonic: return options.alpha0 / t;
    case AlphaSchedule::kConstant: return options.alpha0;
    case AlphaSchedule::kPower: return options.alpha0 / std::pow(static_cast<double>(t), options.alpha_power);
  }
  return options.alpha0;
}

double lm_lambda(const LearningOptions& options, int t) {
  return options.lm_lambda0 * std::pow(options.lm_lambda_decay, t - 1);
}

Eigen::VectorXd update_step(const LearningOptions& options, int t, const Eigen::VectorXd& gradient,
                            const Eigen::MatrixXd& fisher) {
  const double alpha = step_size(options, t);
  switch (options.update) {
    case UpdateRule::kSga: return alpha * gradient;
    case UpdateRule::kLm: return (alpha + lm_lambda(options, t)) * gradient;  // Eq. 4.9, Λ = I
    case UpdateRule::kNatural: {
      Eigen::MatrixXd damped = fisher;
      damped.diagonal().array() += lm_lambda(options, t);
      return alpha * damped.ldlt().solve(gradient);
    }
  }
  return alpha * gradient;
}

void project_to_box(const double* lower, const double* upper, int count, double* theta) {
  for (int h = 0; h < count; ++h) theta[h] = std::clamp(theta[h], lower[h], upper[h]);
}

}  // namespace hmco
