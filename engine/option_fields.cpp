// The descriptions of the shared options structs (engine/fields.hpp): one line per study-file key.
// A key's default is its member's initialiser (engine/options.hpp, engine/study.hpp); ranges follow
// the user contract (DESIGN.md "Study config", engine/MODEL.md §8). A scenario describes its own
// structs in its registration (engine/scenarios/<name>_registration.cpp).
#include <span>

#include "engine/limits.hpp"
#include "engine/options.hpp"
#include "engine/scenarios/registry.hpp"
#include "engine/study.hpp"

namespace hmco {

namespace {

// scenario.kind's meaning: every registered scenario and where its model is written down.
std::string_view kind_meaning() {
  std::string out = "scenario: ";
  const std::span<const ScenarioRegistration> all = scenarios();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i > 0) out += i + 1 == all.size() ? " or " : ", ";
    out += std::string(all[i].name) + " (" + std::string(all[i].reference) + ")";
  }
  return intern(std::move(out));
}

}  // namespace

// GCC 12 warns about designated initializers that leave defaulted members out; leaving them out is
// the point of the defaults, so the warning is off for the descriptions only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

const FieldList<Study>& study_fields() {
  static const FieldList<Study> fields = {
      field<&Study::name>({.key = "study.name", .default_doc = "file stem", .sweepable = false,
                           .text = FieldType::kFileName,
                           .meaning = "study name, stored in the result file; hmco run writes <name>.h5 unless -o is "
                                      "given (the default from the file stem has other characters replaced by _)"}),
      field<&Study::description>({.key = "study.description", .default_doc = "none", .optional = true,
                                  .sweepable = false, .meaning = "free text, kept in the resolved config"}),
      field<&Study::replicates>({.key = "study.replicates", .range = closed(1, double(limits::kMaxReplicates)),
                                 .sweepable = false,
                                 .meaning = "runs per cell (thesis: 100); with [study.precision] it is "
                                            "study.precision.max_replicates, the stride of the runs"}),
      field<&Study::seed>({.key = "study.seed", .range = closed(0, 9223372036854775807.0), .range_doc = "[0, 2^63-1]",
                           .sweepable = false, .meaning = "study seed of the Philox streams (engine/MODEL.md §2a)"}),
      field<&Study::streams>({.key = "study.streams", .sweepable = false,
                              .meaning = "random stream per run, or per replicate shared by all cells (common random "
                                         "numbers, engine/MODEL.md §2a)"}),
      // [study.precision]: absent, the study is fixed (study.replicates per cell); present, its keys
      // are filled in by studies/config/precision_config.cpp, which also checks the rules between them.
      field<&Study::precision_metric>({.key = "study.precision.metric", .default_doc = "{default} (with [study.precision])", .optional = true,
                                       .sweepable = false,
                                       .meaning = "metric whose 95% CI per cell must reach half_width: the share of "
                                                  "the kept runs within the optimum's band, as hmco summarize's "
                                                  "`within` (Wilson interval, analysis/summary/statistics.hpp)"}),
      field<&Study::precision_half_width>({.key = "study.precision.half_width", .range = open_lo(0, 0.5),
                                           .default_doc = "required with [study.precision]", .optional = true, .sweepable = false,
                                           .meaning = "target half-width of the metric's 95% CI; a cell stops at the "
                                                      "first batch that reaches it"}),
      field<&Study::precision_max_replicates>(
          {.key = "study.precision.max_replicates", .range = closed(1, double(limits::kMaxReplicates)),
           .default_doc = "required with [study.precision]", .optional = true, .sweepable = false,
           .meaning = "replicates per cell at most; also the stride of the run indices and random streams (the run "
                      "of (cell, replicate) equals that of a study with study.replicates = max_replicates)"}),
      field<&Study::precision_batch>({.key = "study.precision.batch", .range = closed(1, double(limits::kMaxReplicates)),
                                      .range_doc = "[{lo}, study.precision.max_replicates]",
                                      .default_doc = "{default} (with [study.precision])", .optional = true, .sweepable = false,
                                      .meaning = "replicates a cell gets at a time; the CI is checked after each batch"}),
  };
  return fields;
}

const FieldList<CellOptions>& cell_fields() {
  static const FieldList<CellOptions> fields = {
      field<&CellOptions::scenario>(
          {.key = "scenario.kind", .default_doc = "required", .sweepable = false, .meaning = kind_meaning()}),
      field<&CellOptions::record_episodes>(
          {.key = "record.episodes", .sweepable = false, .meaning = "keep every episode's return (large)"}),
  };
  return fields;
}

// Algorithm 3 and the update rule (engine/MODEL.md §3–§5); the episode's length and step are
// [scenario] keys, but every scenario has them.
const FieldList<LearningOptions>& learning_fields() {
  using L = LearningOptions;
  static const FieldList<L> fields = {
      field<&L::horizon>({.key = "scenario.horizon", .range = closed(1, 1e6),
                          .meaning = "K, steps per episode; chosen here, not in the thesis"}),
      field<&L::dt>({.key = "scenario.dt", .unit = "s", .range = open_lo(0, 1),
                     .meaning = "time step Δt; thesis §5.1.2 (1/60)"}),
      field<&L::gamma>({.key = "learning.gamma", .range = open_hi(0, 1),
                        .meaning = "discount γ; thesis §5.1.2 (0.85), §5.2.2 (0.95)"}),
      field<&L::return_kind>({.key = "learning.return",
                              .meaning = "return G: discounted from step 0, or the thesis' line-8 recursion "
                                         "(engine/MODEL.md §2)"}),
      field<&L::alpha0>({.key = "learning.alpha0", .range = open_lo(0, 1e12), .meaning = "step size α_0; thesis §5.1.2"}),
      field<&L::alpha_schedule>({.key = "learning.alpha_schedule", .meaning = "α_t = α_0/t (thesis), α_0, or α_0/t^κ"}),
      field<&L::alpha_power>({.key = "learning.alpha_power", .range = open_lo(0, 10),
                              .meaning = "κ of the power schedule; chosen here"}),
      field<&L::update>({.key = "learning.update",
                         .meaning = "update rule: Eq. 3.18, Eq. 4.9 (thesis), damped natural gradient "
                                    "(engine/MODEL.md §4)"}),
      field<&L::lm_lambda0>({.key = "learning.lm_lambda0", .range = closed(0, 1e12),
                             .meaning = "λ_1 of the LM rule; chosen here"}),
      field<&L::lm_lambda_decay>({.key = "learning.lm_lambda_decay", .range = open_lo(0, 1),
                                  .meaning = "λ_t = λ_1·decay^(t−1); chosen here"}),
      field<&L::n_min>({.key = "learning.n_min", .range = closed(2, 1e7), .range_doc = "[{lo}, n_max]",
                        .meaning = "episodes before the gradient may count as converged; chosen here"}),
      field<&L::n_max>({.key = "learning.n_max", .range = closed(2, 1e7), .range_doc = "[n_min, {hi}]",
                        .meaning = "episodes per co-adaptation loop at most; chosen here"}),
      field<&L::grad_rel_tol>({.key = "learning.grad_rel_tol", .range = closed(0, 1e6),
                               .meaning = "gradient converged when se_h ≤ rel·|g_h| + abs; chosen here"}),
      field<&L::grad_abs_tol>({.key = "learning.grad_abs_tol", .range = closed(0, 1e12), .meaning = "see grad_rel_tol"}),
      field<&L::update_on_nmax>({.key = "learning.update_on_nmax",
                                 .meaning = "update with the n_max estimate (false = thesis-literal skip, "
                                            "engine/MODEL.md §7)"}),
      field<&L::max_updates>({.key = "learning.max_updates", .range = closed(1, double(limits::kMaxUpdates)),
                              .meaning = "M, updates per run at most; chosen here"}),
      field<&L::max_episodes>({.key = "learning.max_episodes", .range = closed(1, double(limits::kMaxEpisodes)),
                               .meaning = "episode budget per run; chosen here"}),
      field<&L::theta_tol>({.key = "learning.theta_tol", .range = open_lo(0, 1e12),
                            .meaning = "θ converged when max|Δθ| ≤ tol [engine units] …; chosen here"}),
      field<&L::patience>({.key = "learning.patience", .range = closed(1, 1e6),
                           .meaning = "… for this many consecutive updates; chosen here"}),
      field<&L::theta_abs_max>({.key = "learning.theta_abs_max", .range = open_lo(0, 1e300),
                                .meaning = "|θ_h| above this = diverged; chosen here"}),
      field<&L::sync>({.key = "learning.sync",
                       .meaning = "several agents update together when all loops ended (engine/MODEL.md §6.3)"}),
  };
  return fields;
}

// The keys every agent has; its policy and parameter layout are its scenario's.
const FieldList<AgentOptions>& agent_fields() {
  using A = AgentOptions;
  static const FieldList<A> fields = {
      field<&A::name>({.key = "agents.*.name", .default_doc = "machine (machine2, … for later agents)",
                       .sweepable = false, .text = FieldType::kName,
                       .meaning = "agent name; addresses the agent in --set and [sweep]"}),
      field<&A::sigma>({.key = "agents.*.sigma", .range = open_lo(0, 1e6),
                        .meaning = "exploration variance Σ (not std); thesis §5.1.2 (0.1), §5.2.2 (1 to 5)"}),
      field<&A::sigma_min>({.key = "agents.*.sigma_min", .range = open_lo(0, 1e6), .range_doc = "({lo}, sigma]",
                            .default_doc = "min({default}, sigma)", .meaning = "floor of the decayed Σ; chosen here"}),
      field<&A::sigma_decay>({.key = "agents.*.sigma_decay", .range = open_lo(0, 1),
                              .meaning = "Σ ← max(Σ_min, Σ·decay) after each update; 1 = constant"}),
  };
  return fields;
}

#pragma GCC diagnostic pop

}  // namespace hmco
