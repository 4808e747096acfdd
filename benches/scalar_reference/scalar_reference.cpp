#include "benches/scalar_reference/scalar_reference.hpp"
#include "engine/scenarios/joystick/joystick_options.hpp"
#include "engine/scenarios/seesaw/seesaw_options.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace hmco::scalar {
namespace {

// The co-adaptation loop's running sums for a one-parameter agent (engine/MODEL.md §3).
struct LoopSums {
  int n = 0;
  double z2g = 0, z2 = 0, zg = 0, z = 0, z2g2 = 0;
  double return_sum = 0;

  void add(double score, double ret) {
    n += 1;
    z2g += score * score * ret;
    z2 += score * score;
    zg += score * ret;
    z += score;
    z2g2 += score * score * ret * ret;
    return_sum += ret;
  }
  // g = (1/N) Σ z (G − b) with the optimal baseline b = Σz²G / Σz².
  double gradient() const {
    const double b = z2 > 0 ? z2g / z2 : 0.0;
    return (zg - b * z) / n;
  }
  double std_error() const {
    if (n < 2) return INFINITY;
    const double b = z2 > 0 ? z2g / z2 : 0.0;
    const double g = (zg - b * z) / n;
    const double sum_x2 = z2g2 - 2.0 * b * z2g + b * b * z2;
    return std::sqrt(std::max(0.0, (sum_x2 - n * g * g) / (n - 1)) / n);
  }
};

// The state of one learner across a run: θ, the update counter and the stop rule (engine/MODEL.md §4–§5).
struct Learner {
  const LearningOptions& opt;
  double lower, upper;
  double theta;
  int updates = 0;
  int calm = 0;
  int status = -1;                  // −1 while learning
  std::int64_t episodes = 0;
  LoopSums loop;

  // Folds one finished episode; applies the update when the loop ends. Returns false when the run ended.
  bool end_episode(double score, double ret) {
    episodes += 1;
    if (!std::isfinite(ret)) return finish(3);
    loop.add(score, ret);
    const bool converged =
        loop.n >= opt.n_min && loop.std_error() <= opt.grad_rel_tol * std::fabs(loop.gradient()) + opt.grad_abs_tol;
    if (converged || loop.n >= opt.n_max) {
      const double g = loop.gradient();
      if (!std::isfinite(g)) return finish(3);
      const int t = updates + 1;
      const double alpha = opt.alpha_schedule == AlphaSchedule::kHarmonic ? opt.alpha0 / t : opt.alpha0;
      const double lambda = opt.update == UpdateRule::kLm ? opt.lm_lambda0 * std::pow(opt.lm_lambda_decay, t - 1) : 0.0;
      const double next = std::clamp(theta + (alpha + lambda) * g, lower, upper);  // Eq. 4.9 / 3.18
      if (!std::isfinite(next) || std::fabs(next) > opt.theta_abs_max) return finish(3);
      calm = std::fabs(next - theta) <= opt.theta_tol ? calm + 1 : 0;
      theta = next;
      updates = t;
      loop = LoopSums{};
      if (calm >= opt.patience) return finish(0);
      if (t >= opt.max_updates) return finish(1);
    }
    if (episodes >= opt.max_episodes) return finish(2);
    return true;
  }
  bool finish(int s) {
    status = s;
    return false;
  }
};

void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("scalar reference does not support: ") + what);
}

void check_learning(const LearningOptions& l) {
  require(l.return_kind == ReturnKind::kDiscounted, "return = thesis");
  require(l.update != UpdateRule::kNatural, "update = natural");
  require(l.alpha_schedule != AlphaSchedule::kPower, "alpha_schedule = power");
  require(l.update_on_nmax, "update_on_nmax = false");
}

struct Cursor {
  double px, py, qx, qy;
};

}  // namespace

RunResult run_joystick(const CellOptions& cell, std::uint64_t seed) {
  const JoystickOptions& o = joystick_options(cell);
  const LearningOptions& l = cell.learning;
  const AgentOptions& agent = cell.agents.at(0);
  check_learning(l);
  require(agent.policy == PolicyFamily::kRotation && o.twist_field == TwistField::kUniform &&
              o.human_noise_rad == 0.0 && o.start != StartMode::kContinue,
          "joystick beyond rotation / uniform twist / fixed or random start");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, o.screen);
  const double sd = std::sqrt(agent.sigma);
  const double reach2 = o.reach_radius * o.reach_radius;
  Learner learner{l, agent.lower.at(0), agent.upper.at(0), agent.init.at(0), 0, 0, -1, 0, LoopSums{}};

  Cursor s{o.start_x, o.start_y, 0, 0};
  RunResult result;
  for (bool running = true; running;) {
    // Episode start (the first one of the run too).
    if (o.start == StartMode::kRandom) {
      s.px = uniform(rng);
      s.py = uniform(rng);
    } else {
      s.px = o.start_x;
      s.py = o.start_y;
    }
    s.qx = uniform(rng);
    s.qy = uniform(rng);
    // ψ = β − θ is constant within an episode (θ changes only between episodes).
    const double psi = o.twist_rad - learner.theta;
    const double c = std::cos(psi), sn = std::sin(psi);
    double ret = 0, discount = 1, score = 0;
    for (int k = 0; k < l.horizon; ++k) {
      const double dx = s.qx - s.px, dy = s.qy - s.py;
      const double dist = std::sqrt(dx * dx + dy * dy);
      const double ux = dist > 0 ? dx / dist : 0.0, uy = dist > 0 ? dy / dist : 0.0;  // Eq. 5.1
      const double mx = c * ux - sn * uy, my = sn * ux + c * uy;                       // μ = R(ψ)d, Eq. 5.3
      const double ex = normal(rng), ey = normal(rng);
      const double ax = mx + sd * ex, ay = my + sd * ey;
      const double nx = std::clamp(s.px + l.dt * ax, 0.0, o.screen);                   // Eq. 5.4
      const double ny = std::clamp(s.py + l.dt * ay, 0.0, o.screen);
      const double moved = std::sqrt((nx - s.px) * (nx - s.px) + (ny - s.py) * (ny - s.py));
      const double new_dist2 = (s.qx - nx) * (s.qx - nx) + (s.qy - ny) * (s.qy - ny);
      const double r = moved > 1e-12 ? 1.0 + (dist - std::sqrt(new_dist2)) / moved : 0.0;  // Eq. 5.5
      // ∂μ/∂θ = (s·ux + c·uy, −c·ux + s·uy); ∇ log π = (∂μ/∂θ)ᵀ ε/√Σ.
      score += ((sn * ux + c * uy) * ex + (-c * ux + sn * uy) * ey) / sd;
      ret += discount * r;
      discount *= l.gamma;
      s.px = nx;
      s.py = ny;
      result.steps += 1;
      if (new_dist2 <= reach2) break;
    }
    running = learner.end_episode(score, ret);
  }
  result.theta_final = learner.theta;
  result.episodes = learner.episodes;
  result.updates = learner.updates;
  result.status = learner.status;
  return result;
}

RunResult run_seesaw(const CellOptions& cell, std::uint64_t seed) {
  const SeesawOptions& o = seesaw_options(cell);
  const LearningOptions& l = cell.learning;
  check_learning(l);
  require(cell.agents.size() == 1 && cell.agents[0].learns == std::vector<int>{1} &&
              cell.agents[0].exploration == Exploration::kAction && o.human_noise == 0.0 && o.fall_angle == 0.0,
          "seesaw beyond one agent learning kd with action exploration");
  const AgentOptions& agent = cell.agents[0];
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-o.angle0_max, o.angle0_max);
  const double sd = std::sqrt(agent.sigma);
  Learner learner{l, agent.lower.at(0), agent.upper.at(0), agent.init.at(0), 0, 0, -1, 0, LoopSums{}};
  const double total_kp = o.human_kp + agent.fixed_kp;

  RunResult result;
  for (bool running = true; running;) {
    double phi = o.start == StartMode::kRandom ? uniform(rng) : o.angle0, omega = 0;
    const double kd = learner.theta;
    // ζ of the mean gains (Eq. 5.13): constant within an episode under action exploration.
    const double zeta = (o.human_kd + kd) / (2.0 * std::sqrt(std::max(total_kp, 1e-9) * o.inertia));
    double ret = 0, discount = 1, score = 0;
    for (int k = 0; k < l.horizon; ++k) {
      const double eps = normal(rng);
      // ∂μ/∂k_d = −ω at the state the action was taken in, so ∇ log π = −ω·ε/√Σ.
      score += -omega * eps / sd;
      const double torque = -o.human_kp * phi - o.human_kd * omega  // human, Eq. 5.10
                            - agent.fixed_kp * phi - kd * omega + sd * eps;  // machine, Eq. 5.11
      omega += l.dt * torque / o.inertia;  // semi-implicit Euler, Eq. 5.8
      phi += l.dt * omega;
      const double r = -(1.0 - zeta) * (1.0 - zeta) - phi * phi;  // Eq. 5.14
      ret += discount * r;
      discount *= l.gamma;
      result.steps += 1;
    }
    running = learner.end_episode(score, ret);
  }
  result.theta_final = learner.theta;
  result.episodes = learner.episodes;
  result.updates = learner.updates;
  result.status = learner.status;
  return result;
}

}  // namespace hmco::scalar
