#pragma once
// The seesaw's physics and reward (engine/MODEL.md §6.2, thesis Eqs. 5.7–5.14), shared by the learning
// scenario and the deterministic `hmco simulate` rollout so both integrate the same equations.
#include <cmath>

namespace hmco {

// Damping ratio ζ = K_d / (2 √(K_p J)) of the summed gains (Eq. 5.13); K_p floored at 1e-9 (a
// select, not fmax, which GCC does not vectorise; both map NaN to the floor).
inline double seesaw_damping_ratio(double total_kp, double total_kd, double inertia) {
  const double kp = total_kp > 1e-9 ? total_kp : 1e-9;
  return total_kd / (2.0 * std::sqrt(kp * inertia));
}

// Semi-implicit Euler (Eq. 5.8): ω' = ω + Δt·u/J, then φ' = φ + Δt·ω'.
inline void seesaw_advance(double inertia, double dt, double torque, double* angle, double* rate) {
  *rate += dt * torque / inertia;
  *angle += dt * *rate;
}

// r = −(1 − ζ)² − e², e = φ' (Eq. 5.14).
inline double seesaw_reward(double zeta, double next_angle) {
  return -(1.0 - zeta) * (1.0 - zeta) - next_angle * next_angle;
}

// Critical damping with a fixed human: k_d* = 2 √((k_ph + k_pm) J) − k_dh (engine/MODEL.md §6.2).
inline double seesaw_critical_kd(double human_kp, double machine_kp, double human_kd, double inertia) {
  return 2.0 * std::sqrt((human_kp + machine_kp) * inertia) - human_kd;
}

}  // namespace hmco
