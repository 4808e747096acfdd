#pragma once
// One joystick step for lanes [begin, end) with ψ given per lane (cos ψ, sin ψ): samples the
// action, moves the cursor with the walls' clamp, and writes the reward (Eq. 5.5), the squared
// distance left to the target and ∂ log π/∂θ of the step. Branch-free over raw arrays so that it
// vectorises; compiled per instruction-set level, all levels bit-identical (engine/isa.hpp).
#include <cstdint>

#include "engine/isa.hpp"

namespace hmco {

class ScoreRows;

// The kernel's arrays (MuJoCo style: meaning, units and shape per field). Every array is indexed by
// lane, (lanes) long; the kernel reads and writes lanes [begin, end) only. Inputs are const.
struct JoystickKernelArrays {
  std::uint64_t seed = 0;                    // study seed, the Philox key (engine/MODEL.md §2a)
  const std::uint64_t* stream = nullptr;     // Philox stream id of the lane's run (lanes)
  const std::uint64_t* position = nullptr;   // draw position = environment steps of the run so far (lanes)
  const double* cos_psi = nullptr;           // cos ψ, ψ = β(p) + η − θ(p) the net rotation of the command (lanes)
  const double* sin_psi = nullptr;           // sin ψ (lanes)
  const double* sigma_sqrt = nullptr;        // √Σ, the std of the exploration noise on the action (lanes)
  const double* dt = nullptr;                // Δt, the time step [s] (lanes)
  const double* screen = nullptr;            // L, side of the square screen; the cursor stays in [0, L]² (lanes)
  const double* target_x = nullptr;          // target q [units] (lanes)
  const double* target_y = nullptr;
  double* cursor_x = nullptr;                // in/out: cursor p, before → after the step [units] (lanes)
  double* cursor_y = nullptr;
  double* reward = nullptr;                  // out: r of the step (Eq. 5.5); 0 when the cursor is pinned (lanes)
  double* remaining2 = nullptr;              // out: ‖q − p'‖² after the step [units²], for the reach test (lanes)
  double* score = nullptr;                   // out: ∂ log π/∂θ of the step at the pre-step cursor (lanes)
};

void joystick_step_kernel(Isa isa, const JoystickKernelArrays& arrays, int begin, int end);

// After the step of lanes [begin, end): done = ‖q − p'‖² ≤ reach² and, when score is not null,
// z += ∂ log π/∂θ (the rotation family's one parameter; z has stride 1). Compiled per ISA level:
// a byte store from a compare stays scalar at the baseline level.
void joystick_finish_kernel(Isa isa, const double* remaining2, const double* reach2, std::uint8_t* done,
                            const double* step_score, double* score, int begin, int end);

// The rbf family's arrays (engine/policy/rbf_field.hpp): the separable features of the step, the
// field θ(p) = fxᵀ W fy and ψ, then the score's rank-1 update. Arrays are (lanes) long unless said;
// "(window × lanes)" arrays are row-major with row stride `stride`.
struct JoystickRbfArrays {
  int grid = 0;                              // n, the grid is n×n (H = n²)
  int window = 0;                            // m, centres per axis a step touches: n (dense) or min(⌊2R⌋ + 1, n)
  double support = 0.0;                      // R, support radius [grid spacings]; 0 = dense features
  int stride = 0;                            // row stride of gx, gy (≥ lanes)
  std::uint64_t seed = 0;                    // Philox key, for η (engine/MODEL.md §2a)
  const std::uint64_t* stream = nullptr;     // Philox stream id of the lane's run
  const std::uint64_t* position = nullptr;   // draw position of the step
  const double* human_noise = nullptr;       // η_max [rad]; nullptr = no lane has human noise (η = 0, no draw)
  const double* twist = nullptr;             // β₀ [rad] (β at x = 0 / at the centre)
  const double* twist_delta = nullptr;       // β₁ − β₀ [rad]
  const double* twist_kind = nullptr;        // 0 uniform, 1 linear_x, 2 vortex; nullptr = every lane uniform
  const double* screen = nullptr;            // L [units]
  const double* cursor_x = nullptr;          // pre-step cursor p [units]
  const double* cursor_y = nullptr;
  const double* weights = nullptr;           // W, row-major n×n per lane (lanes × H, row stride H = n²)
  double* spacing = nullptr;                 // scratch: L/n
  double* inv_two_width2 = nullptr;          // scratch: 1/(2 spacing²)
  double* radius2 = nullptr;                 // scratch: (R·spacing)², +inf when dense
  double* sum_x = nullptr;                   // scratch: Σ of the raw x features, then its inverse
  double* sum_y = nullptr;
  double* psi = nullptr;                     // scratch: β(p) + η, then ψ [rad]
  double* first_x = nullptr;                 // out: first centre index of the x window (a whole number)
  double* first_y = nullptr;
  double* gx = nullptr;                      // out: normalised x features of the window (window × lanes)
  double* gy = nullptr;
  double* cos_psi = nullptr;                 // out: cos ψ, ψ = β(p) + η − θ(p)
  double* sin_psi = nullptr;
  const double* step_score = nullptr;        // in (score pass): ∂ log π/∂θ(p) of the step
  double* score = nullptr;                   // in/out (score pass): z += step_score·φ(p) (lanes × H)
  // Dense features (window = grid > 1) buffer kRbfScoreBatch steps per lane (rbf_field.hpp) and add
  // them to z together: z is read and written once per batch, not once per step. nullptr otherwise.
  double* step_features = nullptr;           // the buffered steps' gx then gy (lanes × kRbfScoreBatch × 2n)
  double* step_scores = nullptr;             // their ∂ log π/∂θ(p) (lanes × kRbfScoreBatch)
  int* buffered = nullptr;                   // steps buffered, < kRbfScoreBatch between steps (lanes)
  // Compact features (window < grid): each lane's m×m window of W and of z packed across lanes
  // (rbf_field.hpp, rbf_window_values), so a step touches only them whatever H. z's window entries
  // live in window_z while the window stays; they are written back to z when it moves and by the
  // flush kernel (episode end). The window stays packed until W changes or z is cleared (the
  // scenario drops it, or zeroes window_z with z). nullptr otherwise.
  double* window_w = nullptr;                // W's window entries (rbf_packed_size(lanes, window²), rbf_packed_index)
  double* window_z = nullptr;                // z's window entries (the same layout)
  double* window_x = nullptr;                // first centre indices of the packed window; −1 = none packed (lanes)
  double* window_y = nullptr;
  double* window_scratch = nullptr;          // scratch: θ(p) (lanes)
  ScoreRows* touched = nullptr;              // out: z's entries the lane's windows touched (score_rows.hpp)
  // agents.<name>.rbf_features = "recurrence": the raw features by the product recurrence
  // (rbf_field.hpp, rbf_recurrence_features), not the same bits as one exponential per centre.
  double* recurrence = nullptr;              // scratch (2·kRbfRecurrenceRows × stride); nullptr = exact features
};

// Features, θ(p), ψ and cos/sin ψ of lanes [begin, end) (before joystick_step_kernel).
void joystick_rbf_prepare_kernel(Isa isa, const JoystickRbfArrays& arrays, int begin, int end);
// z += ∂ log π/∂θ(p)·φ(p) over each lane's window (after joystick_step_kernel); dense features
// buffer the step and add a full batch.
void joystick_rbf_score_kernel(Isa isa, const JoystickRbfArrays& arrays, int begin, int end);
// Adds the steps lanes [begin, end) have buffered to z (dense) or writes their packed windows back
// to z (compact): before anything reads z (episode end) or W changes.
void joystick_rbf_flush_kernel(Isa isa, const JoystickRbfArrays& arrays, int begin, int end);

// The same with the arrays as arguments, in the struct's order (cpsi = cos_psi, spsi = sin_psi,
// sd = sigma_sqrt, dts = dt, side = screen, tx/ty = target_x/y, cx/cy = cursor_x/y, score_out = score).
void joystick_step_kernel(Isa isa, int begin, int end, std::uint64_t seed, const std::uint64_t* stream,
                          const std::uint64_t* position, const double* cpsi, const double* spsi, const double* sd,
                          const double* dts, const double* side, const double* tx, const double* ty, double* cx,
                          double* cy, double* reward, double* remaining2, double* score_out);

}  // namespace hmco
