#include "engine/block_runner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/estimator.hpp"
#include "engine/runner_kernels.hpp"
#include "engine/scenarios/registry.hpp"
#include "engine/update.hpp"

namespace hmco {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One episode's score z (P components) and return G into a lane's five sums (Algorithm 3 lines
// 18–23, exact form): a loop of its own over restrict pointers, so it vectorises along the
// components (a dense rbf policy has up to thousands); each sum gets the operations it had.
void fold_episode(int params, const double* __restrict z, double G, double* __restrict z2g, double* __restrict z2,
                  double* __restrict zg, double* __restrict zs, double* __restrict z2g2) {
  for (int h = 0; h < params; ++h) {
    const double zz = z[h] * z[h];
    z2g[h] += zz * G;
    z2[h] += zz;
    zg[h] += z[h] * G;
    zs[h] += z[h];
    z2g2[h] += zz * G * G;
  }
}

}  // namespace

BlockRunner::BlockRunner(const Study& study, int lanes) : study_(study), lanes_(make_lanes(study, lanes)) {
  params_ = study.num_params();
  trace_rows_ = study.max_trace_rows();
  const ScenarioKind kind = study.cells.at(0).scenario;
  scenario_ = make_scenario(kind, &lanes_);
  outputs_ = study_run_outputs(study);
  step_slots_ = static_cast<int>(lanes_.step_outputs.size());
  output_on_.assign(static_cast<std::size_t>(lanes_.count) * outputs_.size(), 0);
  step_means_.assign(static_cast<std::size_t>(step_slots_), kNaN);
  ended_scratch_.reserve(lanes_.agents.size());
  updated_scratch_.reserve(lanes_.agents.size());
  grad_scratch_.reserve(params_);
  ready_output_sum_.assign(static_cast<std::size_t>(lanes_.count) * lanes_.agents.size() * step_slots_, 0.0);
}

std::int64_t BlockRunner::run(RunQueue* queue, const std::function<void(RunRecord&&)>& sink,
                              const std::atomic<bool>* stop) {
  sink_ = &sink;
  const int n = lanes_.count;
  int active = 0;
  for (int lane = 0; lane < n; ++lane) active += assign_next_run(lane, queue, stop);
  std::int64_t steps = 0;
  StepBookkeeping bookkeeping;
  bookkeeping.lanes = n;
  bookkeeping.reward = lanes_.reward.data();
  bookkeeping.gamma = lanes_.gamma.data();
  bookkeeping.thesis_return = lanes_.thesis_return.data();
  bookkeeping.episode_return = lanes_.episode_return.data();
  bookkeeping.discount = lanes_.discount.data();
  bookkeeping.episode_steps = lanes_.episode_steps.data();
  bookkeeping.horizon = lanes_.horizon.data();
  bookkeeping.run_steps = lanes_.run_steps.data();
  bookkeeping.active = lanes_.active.data();
  bookkeeping.done = lanes_.done.data();
  ending_.assign(n, 0);
  bookkeeping.ending = ending_.data();
  ends_now_.assign(n, 0);
  bookkeeping.ends_now = ends_now_.data();
  while (active > 0) {
    if (stop && stop->load(std::memory_order_relaxed)) break;  // drop the runs in flight
    scenario_->step(0, n);
    const int ends = step_bookkeeping(isa_, bookkeeping);
    for (int s = 0; s < step_slots_; ++s)
      for (AgentLanes& agent : lanes_.agents) agent.loop_output_sum[s] += lanes_.step_outputs[s];
    steps += active;
    for (int e = 0; e < ends; ++e) {
      const int lane = ending_[e];
      end_episode(lane);
      if (!lanes_.active[lane]) active -= 1 - assign_next_run(lane, queue, stop);
    }
  }
  return steps;
}

bool BlockRunner::assign_next_run(int lane, RunQueue* queue, const std::atomic<bool>* stop) {
  std::int64_t run = 0;
  if ((stop && stop->load(std::memory_order_relaxed)) || !queue->pop(&run)) {
    lanes_.active[lane] = 0;
    return false;
  }
  const RunSpec spec = study_.run_spec(run);
  const CellOptions& cell = study_.cells.at(spec.cell);
  lanes_.cell[lane] = &cell;
  lanes_.active[lane] = 1;
  lanes_.stream_id[lane] = spec.stream_id;
  lanes_.run_steps[lane] = 0;
  lanes_.gamma[lane] = cell.learning.gamma;
  lanes_.horizon[lane] = cell.learning.horizon;
  lanes_.thesis_return[lane] = cell.learning.return_kind == ReturnKind::kThesis ? 1.0 : 0.0;
  lanes_.run_episodes[lane] = 0;
  lanes_.run_skipped[lane] = 0;
  lanes_.done[lane] = 0;
  for (Eigen::ArrayXd& out : lanes_.step_outputs) out[lane] = 0.0;
  for (std::size_t a = 0; a < lanes_.agents.size(); ++a) {
    AgentLanes& agent = lanes_.agents[a];
    const AgentOptions& options = cell.agents[a];
    for (int h = 0; h < agent.params; ++h) agent.theta(lane, h) = options.init[h];
    agent.sigma[lane] = options.sigma;
    agent.sigma_sqrt[lane] = std::sqrt(options.sigma);
    agent.updates[lane] = 0;
    agent.calm_updates[lane] = 0;
    agent.status[lane] = Status::kPending;
    agent.loop_ready[lane] = 0;
    clear_loop(agent, lane);
  }
  clear_episode(lane);

  // The record grows in place: reserve the largest trace now, outside the step loop.
  RunRecord& rec = lanes_.record[lane];
  rec = RunRecord{};
  rec.spec = spec;
  const std::size_t rows = static_cast<std::size_t>(trace_rows_);
  rec.theta.reserve(rows * params_);
  rec.grad.reserve(rows * params_);
  rec.return_mean.reserve(rows);
  rec.loop_episodes.reserve(rows);
  rec.sigma.reserve(rows * lanes_.agents.size());
  rec.outputs.resize(outputs_.size());
  for (std::size_t o = 0; o < outputs_.size(); ++o) {  // a cell without the output leaves it empty (NaN)
    const bool on = outputs_[o]->present == nullptr || outputs_[o]->present(cell);
    output_on_[static_cast<std::size_t>(lane) * outputs_.size() + o] = on;
    if (on) rec.outputs[o].reserve(outputs_[o]->shape == OutputShape::kUpdate ? rows : 1);
  }
  append_trace_row(lane, {}, {}, kNaN, 0, nullptr);  // row 0: the initial policy
  scenario_->start_run(lane);
  for (std::size_t o = 0; o < outputs_.size(); ++o)  // row 0 of a sampled state: after start_run drew it
    if (output_on_[static_cast<std::size_t>(lane) * outputs_.size() + o] && outputs_[o]->shape == OutputShape::kUpdate &&
        outputs_[o]->source == OutputSource::kState)
      rec.outputs[o].push_back(scenario_->output_state(outputs_[o]->slot, lane));
  return true;
}

ScoreRows& BlockRunner::loop_rows(int agent, const ScoreRows& episode) {
  if (loop_rows_.size() < lanes_.agents.size()) loop_rows_.resize(lanes_.agents.size());
  ScoreRows& loop = loop_rows_[agent];
  if (loop.size() == 0) {  // first use: every lane's sums may be non-zero until its next clear_loop
    loop = ScoreRows(lanes_.count, episode.rows(), episode.cols());
    for (int lane = 0; lane < lanes_.count; ++lane) loop.fill(lane);
  }
  return loop;
}

void BlockRunner::clear_loop(AgentLanes& agent, int lane) {
  const std::size_t a = static_cast<std::size_t>(&agent - lanes_.agents.data());
  for (RowArray* m : {&agent.sum_z2g, &agent.sum_z2, &agent.sum_zg, &agent.sum_z, &agent.sum_z2g2}) {
    if (a < loop_rows_.size() && loop_rows_[a].size() > 0)  // only where the loop's episodes touched z
      loop_rows_[a].for_each_span(lane, [&](int h0, int h1) { m->row(lane).segment(h0, h1 - h0).setZero(); });
    else
      m->row(lane).setZero();
  }
  if (a < loop_rows_.size() && loop_rows_[a].size() > 0) loop_rows_[a].clear(lane);
  if (agent.fisher_needed) agent.sum_zzt.row(lane).setZero();
  agent.loop_episodes[lane] = 0;
  agent.loop_return_sum[lane] = 0.0;
  agent.loop_length_sum[lane] = 0.0;
  for (Eigen::ArrayXd& sum : agent.loop_output_sum) sum[lane] = 0.0;
  agent.loop_ready[lane] = 0;
}

void BlockRunner::clear_episode(int lane) {
  lanes_.episode_steps[lane] = 0;
  lanes_.episode_return[lane] = 0.0;
  lanes_.discount[lane] = 1.0;
  for (std::size_t a = 0; a < lanes_.agents.size(); ++a) {
    RowArray& z = lanes_.agents[a].score;
    if (const ScoreRows* rows = scenario_->score_rows(static_cast<int>(a)))  // only where the episode touched z
      rows->for_each_span(lane, [&](int h0, int h1) { z.row(lane).segment(h0, h1 - h0).setZero(); });
    else
      z.row(lane).setZero();
  }
}

void BlockRunner::end_episode(int lane) {
  const CellOptions& cell = *lanes_.cell[lane];
  const LearningOptions& learning = cell.learning;
  scenario_->end_episode(lane);  // an adapting human learns from the episode (engine/MODEL.md §6.4)
  const double G = lanes_.episode_return[lane];
  RunRecord& rec = lanes_.record[lane];
  if (cell.record_episodes) rec.episode_returns.push_back(G);
  lanes_.run_episodes[lane] += 1;
  if (!std::isfinite(G)) return finish_run(lane, Status::kDiverged);

  // Fold the episode into every learning agent's sums (Algorithm 3 lines 18–23, exact form).
  std::vector<int>& ended = ended_scratch_;  // reserved: no allocation per episode
  ended.clear();
  bool all_ready = true;
  for (int a = 0; a < static_cast<int>(lanes_.agents.size()); ++a) {
    AgentLanes& agent = lanes_.agents[a];
    if (agent.status[lane] != Status::kPending) continue;
    // sync: a loop that has ended waits with the sums it had (engine/MODEL.md §6.3); never set here without sync.
    if (agent.loop_ready[lane]) continue;
    const double* z = agent.score.row(lane).data();
    const int n = agent.loop_episodes[lane] + 1;
    const auto fold = [&](int h0, int h1) {
      fold_episode(h1 - h0, z + h0, G, agent.sum_z2g.row(lane).data() + h0, agent.sum_z2.row(lane).data() + h0,
                   agent.sum_zg.row(lane).data() + h0, agent.sum_z.row(lane).data() + h0,
                   agent.sum_z2g2.row(lane).data() + h0);
    };
    const auto test = [&](int h) {
      const ComponentSums s{agent.sum_z2g(lane, h), agent.sum_z2(lane, h), agent.sum_zg(lane, h),
                            agent.sum_z(lane, h), agent.sum_z2g2(lane, h)};
      return component_converged(n, learning.n_min, estimate_component(n, s), learning.grad_rel_tol,
                                 learning.grad_abs_tol);
    };
    bool converged = true;  // every component's SE test, up to the first that fails
    if (const ScoreRows* rows = scenario_->score_rows(a)) {
      // Only where z may be non-zero (engine/policy/score_rows.hpp); the loop's other sums are all
      // +0, so one verdict, that of all-zero sums, stands for every one of them.
      rows->for_each_span(lane, fold);
      ScoreRows& loop = loop_rows(a, *rows);
      loop.merge(lane, *rows);
      if (n >= learning.n_min) {
        if (loop.count(lane) < agent.params)
          converged = component_converged(n, learning.n_min, estimate_component(n, ComponentSums{}),
                                          learning.grad_rel_tol, learning.grad_abs_tol);
        loop.for_each_span(lane, [&](int h0, int h1) {
          for (int h = h0; converged && h < h1; ++h) converged = test(h);
        });
      }
    } else {
      fold(0, agent.params);
      for (int h = 0; converged && n >= learning.n_min && h < agent.params; ++h) converged = test(h);
    }
    if (agent.fisher_needed) {
      double* f = agent.sum_zzt.row(lane).data();
      for (int i = 0; i < agent.params; ++i)
        for (int j = 0; j < agent.params; ++j) f[i * agent.params + j] += z[i] * z[j];
    }
    agent.loop_episodes[lane] = n;
    agent.loop_return_sum[lane] += G;
    agent.loop_length_sum[lane] += lanes_.episode_steps[lane];
    if ((n >= learning.n_min && converged) || n >= learning.n_max) {
      agent.loop_ready[lane] = 1;
      for (int s = 0; s < step_slots_; ++s)
        ready_output_sum_[(static_cast<std::size_t>(lane) * lanes_.agents.size() + a) * step_slots_ + s] =
            agent.loop_output_sum[s][lane];
      ended.push_back(a);
    }
    all_ready = all_ready && agent.loop_ready[lane];
  }
  if (learning.sync) {
    if (all_ready) {
      ended.clear();
      for (int a = 0; a < static_cast<int>(lanes_.agents.size()); ++a)
        if (lanes_.agents[a].status[lane] == Status::kPending) ended.push_back(a);
      end_loop(lane, ended);
    }
  } else if (!ended.empty()) {
    end_loop(lane, ended);
  }
  if (!lanes_.active[lane]) return;
  if (lanes_.run_episodes[lane] >= learning.max_episodes) return finish_run(lane, Status::kBudget);
  clear_episode(lane);
  scenario_->start_episode(lane);
}

void BlockRunner::end_loop(int lane, const std::vector<int>& agents) {
  const CellOptions& cell = *lanes_.cell[lane];
  const LearningOptions& learning = cell.learning;
  // The agent lists and grads are reserved per block and allocate nothing here. g, Δθ and θ' below
  // are three O(H) heap vectors per updating agent (measured: 3 mallocs per loop end, lm/sga),
  // against the N·K ≥ n_min·K steps of the loop; the step loop itself allocates nothing.
  std::vector<int>& updated = updated_scratch_;
  updated.clear();
  std::vector<double>& grads = grad_scratch_;
  grads.assign(params_, kNaN);
  double return_mean = kNaN;
  std::fill(step_means_.begin(), step_means_.end(), kNaN);
  int loop_episodes = 0;
  for (int a : agents) {
    AgentLanes& agent = lanes_.agents[a];
    const AgentOptions& options = cell.agents[a];
    const int n = agent.loop_episodes[lane];
    const int h_count = agent.params;
    Eigen::VectorXd g(h_count);
    bool converged = n >= learning.n_min;
    const auto estimate = [&](int h0, int h1) {
      for (int h = h0; h < h1; ++h) {
        const ComponentSums s{agent.sum_z2g(lane, h), agent.sum_z2(lane, h), agent.sum_zg(lane, h),
                              agent.sum_z(lane, h), agent.sum_z2g2(lane, h)};
        const ComponentEstimate e = estimate_component(n, s);
        g[h] = e.gradient;
        converged = converged && component_converged(n, learning.n_min, e, learning.grad_rel_tol, learning.grad_abs_tol);
      }
    };
    if (a < static_cast<int>(loop_rows_.size()) && loop_rows_[a].size() > 0) {
      // Outside the loop's spans every sum is +0 (engine/policy/score_rows.hpp): one estimate, that
      // of all-zero sums, is every such component's, so a loop costs its windows, not O(H) estimates.
      const ComponentEstimate zero = estimate_component(n, ComponentSums{});
      g.setConstant(zero.gradient);
      if (loop_rows_[a].count(lane) < h_count)
        converged = converged && component_converged(n, learning.n_min, zero, learning.grad_rel_tol, learning.grad_abs_tol);
      loop_rows_[a].for_each_span(lane, estimate);
    } else {
      estimate(0, h_count);
    }
    if (updated.empty()) {  // the row's loop statistics come from the first agent that updates
      return_mean = agent.loop_return_sum[lane] / n;
      loop_episodes = n;
      // The loop's own steps: the step loop keeps adding step outputs while a sync loop waits.
      for (int s = 0; s < step_slots_; ++s)
        step_means_[s] = ready_output_sum_[(static_cast<std::size_t>(lane) * lanes_.agents.size() + a) * step_slots_ + s] /
                         agent.loop_length_sum[lane];
    }
    if (!converged && !learning.update_on_nmax) {  // thesis-literal: discard the loop, keep θ
      lanes_.run_skipped[lane] += 1;
      clear_loop(agent, lane);
      continue;
    }
    if (!g.allFinite()) return finish_run(lane, Status::kDiverged);

    const int t = agent.updates[lane] + 1;
    Eigen::MatrixXd fisher;
    if (learning.update == UpdateRule::kNatural) {
      // Per-step Fisher F̄ = (1/N) Σ z zᵀ / K̄ (engine/MODEL.md §4), K̄ the loop's mean episode length.
      const double mean_length = agent.loop_length_sum[lane] / n;
      fisher = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
                   agent.sum_zzt.row(lane).data(), h_count, h_count) /
               (n * mean_length);
    }
    const Eigen::VectorXd delta = update_step(learning, t, g, fisher);
    Eigen::VectorXd next = agent.theta.row(lane).transpose().matrix() + delta;
    project_to_box(options.lower.data(), options.upper.data(), h_count, next.data());
    if (!next.allFinite() || next.cwiseAbs().maxCoeff() > learning.theta_abs_max)
      return finish_run(lane, Status::kDiverged);  // the trace keeps its last finite row

    const double largest_step = (next - agent.theta.row(lane).transpose().matrix()).cwiseAbs().maxCoeff();
    agent.calm_updates[lane] = largest_step <= learning.theta_tol ? agent.calm_updates[lane] + 1 : 0;
    agent.theta.row(lane) = next.transpose().array();
    agent.updates[lane] = t;
    agent.sigma[lane] = std::max(options.sigma_min, agent.sigma[lane] * options.sigma_decay);  // §4.4.1
    agent.sigma_sqrt[lane] = std::sqrt(agent.sigma[lane]);
    scenario_->policy_changed(lane);
    // A run converges only on a task that has stopped changing (engine/MODEL.md §6.5).
    if (agent.calm_updates[lane] >= learning.patience && t >= scenario_->task_settled_update(lane))
      agent.status[lane] = Status::kConverged;
    else if (t >= learning.max_updates) agent.status[lane] = Status::kMaxUpdates;
    for (int h = 0; h < h_count; ++h) grads[agent.offset + h] = g[h];
    updated.push_back(a);
    clear_loop(agent, lane);
  }
  if (!updated.empty()) append_trace_row(lane, updated, grads, return_mean, loop_episodes, step_means_.data());

  Status worst = Status::kConverged;
  for (const AgentLanes& agent : lanes_.agents) {
    if (agent.status[lane] == Status::kPending) return;  // someone is still learning
    worst = std::max(worst, agent.status[lane]);
  }
  finish_run(lane, worst);
}

void BlockRunner::append_trace_row(int lane, const std::vector<int>& updated, const std::vector<double>& grads,
                                   double return_mean, int loop_episodes, const double* step_means) {
  RunRecord& rec = lanes_.record[lane];
  for (const AgentLanes& agent : lanes_.agents)  // θ's row is contiguous (row-major): one copy, not H push_backs
    rec.theta.insert(rec.theta.end(), agent.theta.row(lane).data(), agent.theta.row(lane).data() + agent.params);
  if (updated.empty()) rec.grad.insert(rec.grad.end(), params_, kNaN);
  else rec.grad.insert(rec.grad.end(), grads.begin(), grads.end());
  rec.return_mean.push_back(return_mean);
  rec.loop_episodes.push_back(loop_episodes);
  for (const AgentLanes& agent : lanes_.agents) rec.sigma.push_back(agent.sigma[lane]);
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    const RunOutput& out = *outputs_[o];
    if (!output_on_[static_cast<std::size_t>(lane) * outputs_.size() + o] || out.shape != OutputShape::kUpdate) continue;
    if (out.source == OutputSource::kStepMean) rec.outputs[o].push_back(step_means ? step_means[out.slot] : kNaN);
    else if (rec.rows > 0) rec.outputs[o].push_back(scenario_->output_state(out.slot, lane));  // row 0: assign_next_run
  }
  rec.rows += 1;
}

void BlockRunner::finish_run(int lane, Status status) {
  RunRecord& rec = lanes_.record[lane];
  rec.status = status;
  rec.n_updates = rec.rows - 1;
  rec.n_episodes = lanes_.run_episodes[lane];
  rec.n_steps = static_cast<std::int64_t>(lanes_.run_steps[lane]);
  rec.n_skipped = lanes_.run_skipped[lane];
  rec.theta_final.assign(rec.theta.end() - params_, rec.theta.end());
  for (std::size_t o = 0; o < outputs_.size(); ++o)
    if (output_on_[static_cast<std::size_t>(lane) * outputs_.size() + o] && outputs_[o]->shape == OutputShape::kRun)
      rec.outputs[o].assign(1, scenario_->output_state(outputs_[o]->slot, lane));
  lanes_.active[lane] = 0;
  (*sink_)(std::move(rec));
  rec = RunRecord{};
}

}  // namespace hmco
