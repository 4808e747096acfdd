#pragma once
// Policy updates of engine/MODEL.md §4: step-size schedules, the SGA (Eq. 3.18), "Levenberg–Marquardt"
// (Eq. 4.9) and damped natural-gradient rules, and the box projection. `t` counts updates from 1.
#include <Eigen/Core>

#include "engine/options.hpp"

namespace hmco {

// α_t: harmonic α_0/t (thesis "α_t = 1/t"), constant α_0, or power α_0/t^κ.
double step_size(const LearningOptions& options, int t);

// λ_t = λ_1 · decay^(t−1): the LM term of Eq. 4.9 and the natural-gradient damping.
double lm_lambda(const LearningOptions& options, int t);

// The step Δθ for update t from gradient g (H). `fisher` is the per-step Fisher F̄ (H×H), read only
// by the natural rule. Δθ = α g (sga), (α + λ) g (lm, Λ = I), α (F̄ + λI)⁻¹ g (natural, LDLT).
Eigen::VectorXd update_step(const LearningOptions& options, int t, const Eigen::VectorXd& gradient,
                            const Eigen::MatrixXd& fisher);

// θ ← clamp(θ, lower, upper), componentwise.
void project_to_box(const double* lower, const double* upper, int count, double* theta);

}  // namespace hmco
