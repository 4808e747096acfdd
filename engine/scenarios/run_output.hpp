#pragma once
// The per-run outputs a scenario declares (ScenarioRegistration::outputs): values beyond the shared
// traces that the runner records for every run and the result file stores as ordinary per-run
// variables marked as scenario outputs (analysis/results/FORMAT.md "Scenario outputs"). The core
// names none of them; everything that writes, reads, journals, checks or bounds them iterates the
// study's list (study_outputs), and a reader takes the list of a file from the file itself, so a
// plugin's file reads without the plugin.
//
// Whether an output exists can depend on the study: `present` says for which cells (an adapting
// human's state exists only where the human adapts). A file holds an output when some cell of its
// study has it; a run of a cell without it holds NaN there.
#include <string>
#include <string_view>
#include <vector>

namespace hmco {

struct CellOptions;
struct Study;

enum class OutputShape {
  kRun,     // one value per run: dimensions (run)
  kUpdate,  // one value per trace row: dimensions (run, update), row 0 = the initial policy
};

// How the runner obtains the value (engine/block_runner.cpp).
enum class OutputSource {
  // Scenario::step writes Lanes::step_outputs[slot] every step; the runner keeps the mean over the
  // steps of the loop that produced each trace row (row 0 NaN). kUpdate only.
  kStepMean,
  // Scenario::output_state(slot, lane), sampled after start_run (row 0) and after each trace row's
  // update (kUpdate), or when the run ends (kRun).
  kState,
};

struct RunOutput {
  std::string_view name;       // the file's variable name: unique, not a name the file reserves
  OutputShape shape = OutputShape::kUpdate;
  OutputSource source = OutputSource::kState;
  int slot = 0;                // index into Lanes::step_outputs (kStepMean) or output_state's `output` (kState)
  std::string_view units;      // CF units ("1" = dimensionless; "" = none)
  std::string_view long_name;
  // The cells that have the output; nullptr = every cell.
  bool (*present)(const CellOptions& cell) = nullptr;
  // The variable that held this output in a schema-2 file ("" = none), read in its place
  // (analysis/results/FORMAT.md "Older files").
  std::string_view schema2_name;
};

// One output as a result file stores it, independent of the scenario that declared it.
struct OutputColumn {
  std::string name;
  bool per_update = true;      // dimensions (run, update); else (run)
  std::string units, long_name;
  bool operator==(const OutputColumn&) const = default;
};

// "" if `outputs` can be declared (names non-empty and unique, a kStepMean output per update,
// slots ≥ 0), else the first problem naming the output. The names the result file reserves and
// the study's sweep-axis names are refused by the writer (analysis/results/result_layout.cpp).
std::string run_outputs_problem(const std::vector<RunOutput>& outputs);

// The declared outputs of the study's scenario that some cell has, in declaration order: the
// outputs of its result file and of every RunRecord (RunRecord::outputs).
std::vector<const RunOutput*> study_run_outputs(const Study& study);
OutputColumn output_column(const RunOutput& output);
std::vector<OutputColumn> study_output_columns(const Study& study);
// The index of output `name` in study_run_outputs(study) (RunRecord::outputs), or −1.
int output_index(const Study& study, std::string_view name);
// Lanes::step_outputs a scenario's declarations need: one past the largest kStepMean slot.
int step_output_slots(const std::vector<RunOutput>& outputs);

}  // namespace hmco
