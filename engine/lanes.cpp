#include "engine/lanes.hpp"

#include "engine/scenarios/registry.hpp"

namespace hmco {
namespace {

void allocate_agent(AgentLanes* a, int lanes, int params, int offset, bool fisher, int step_outputs) {
  a->params = params;
  a->offset = offset;
  a->fisher_needed = fisher;
  for (RowArray* m : {&a->theta, &a->score, &a->sum_z2g, &a->sum_z2, &a->sum_zg, &a->sum_z, &a->sum_z2g2})
    m->setZero(lanes, params);
  a->sum_zzt.setZero(lanes, fisher ? params * params : 0);
  for (Eigen::ArrayXd* v : {&a->loop_return_sum, &a->loop_length_sum}) v->setZero(lanes);
  a->loop_output_sum.assign(static_cast<std::size_t>(step_outputs), Eigen::ArrayXd::Zero(lanes));
  a->sigma.setOnes(lanes);
  a->sigma_sqrt.setOnes(lanes);
  a->loop_episodes.setZero(lanes);
  a->updates.setZero(lanes);
  a->calm_updates.setZero(lanes);
  a->status.assign(lanes, Status::kPending);
  a->loop_ready.setZero(lanes);
}

}  // namespace

Lanes make_lanes(const Study& study, int count) {
  const CellOptions& first = study.cells.at(0);
  Lanes lanes;
  lanes.count = count;
  lanes.seed = study.seed;
  lanes.cell.assign(count, &first);  // inactive lanes keep a valid cell so stepping them is harmless
  lanes.active.setZero(count);
  lanes.stream_id.setZero(count);
  lanes.run_steps.setZero(count);
  lanes.episode_steps.setZero(count);
  lanes.episode_return.setZero(count);
  lanes.discount.setOnes(count);
  lanes.gamma.setZero(count);
  lanes.horizon.setOnes(count);
  lanes.thesis_return.setZero(count);
  lanes.reward.setZero(count);
  lanes.done.setZero(count);
  const ScenarioRegistration* scenario = find_scenario(first.scenario);
  const int step_outputs = scenario != nullptr ? step_output_slots(scenario->outputs) : 0;
  lanes.step_outputs.assign(static_cast<std::size_t>(step_outputs), Eigen::ArrayXd::Zero(count));
  lanes.run_episodes.setZero(count);
  lanes.run_skipped.setZero(count);
  lanes.record.resize(count);

  bool natural = false;
  for (const CellOptions& c : study.cells) natural = natural || c.learning.update == UpdateRule::kNatural;
  int offset = 0;
  lanes.agents.resize(first.agents.size());
  for (std::size_t a = 0; a < first.agents.size(); ++a) {
    const int h = static_cast<int>(first.agents[a].init.size());
    allocate_agent(&lanes.agents[a], count, h, offset, natural, step_outputs);
    offset += h;
  }
  return lanes;
}

}  // namespace hmco
