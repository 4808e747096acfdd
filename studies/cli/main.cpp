// hmco: batched Monte-Carlo studies of human–machine co-adaptation by policy gradient.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "analysis/summary/summarize.hpp"
#include "studies/cli/commands.hpp"
#include "studies/config/study_loader.hpp"

int main(int argc, char** argv) {
  using namespace hmco::cli;
  CLI::App app{"hmco " HMCO_VERSION " — batched Monte-Carlo studies of human–machine co-adaptation by policy gradient"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hmco " HMCO_VERSION " (" HMCO_GIT_COMMIT ")");

  RunArgs run;
  CLI::App* run_cmd = app.add_subcommand("run", "Run a study and write every run into one HDF5 file");
  run_cmd->add_option("study", run.study_path, "Study file (TOML)")->required()->check(CLI::ExistingFile);
  run_cmd->add_option("-o,--output", run.output, "Result file (default: <study name>.h5)");
  run_cmd->add_option("--set", run.overrides, "Override a config key: key=value (repeatable)")->allow_extra_args(false);
  run_cmd->add_option("--threads", run.threads, "Worker threads (0 = all cores)")->default_val(0);
  run_cmd->add_option("--lanes", run.lanes, "Runs in flight in total (0 = 256 per thread)")->default_val(0);
  run_cmd->add_option("--seed", run.seed, "Override study.seed")->check(CLI::NonNegativeNumber);
  run_cmd->add_option("--shard", run.shard, "I/N: compute only shard I of N (runs [I·R/N, (I+1)·R/N)); join with hmco merge");
  run_cmd->add_flag("--overwrite", run.overwrite, "Replace an existing result file");
  run_cmd->add_flag("--resume", run.resume, "Continue OUT.h5.partial from an interrupted run, skipping finished runs");
  run_cmd->add_option("--checkpoint-seconds", run.checkpoint_seconds, "Flush finished runs to the .partial file at least this often")
      ->default_val(5.0)->check(CLI::PositiveNumber);
  run_cmd->add_option("--checkpoint-runs", run.checkpoint_runs, "... and at least every this many runs")
      ->default_val(1000)->check(CLI::PositiveNumber);
  run_cmd->add_flag("-q,--quiet", run.quiet, "No progress on stderr");

  std::string plan_path;
  std::vector<std::string> plan_overrides;
  CLI::App* plan_cmd = app.add_subcommand("plan", "Show the expanded grid, run count and env-step bound; run nothing");
  plan_cmd->add_option("study", plan_path, "Study file (TOML)")->required()->check(CLI::ExistingFile);
  plan_cmd->add_option("--set", plan_overrides, "Override a config key: key=value (repeatable)")->allow_extra_args(false);

  SimulateArgs sim;
  CLI::App* sim_cmd = app.add_subcommand("simulate", "Deterministic seesaw rollout with given gains (no exploration), CSV or HDF5");
  sim_cmd->add_option("study", sim.study_path, "Study file (TOML)")->required()->check(CLI::ExistingFile);
  sim_cmd->add_option("--param", sim.params, "Learned parameter value: NAME=VALUE, e.g. kd=6.32 or m1.kp=16 (repeatable)")
      ->allow_extra_args(false);
  sim_cmd->add_option("--set", sim.overrides, "Override a config key: key=value (repeatable)")->allow_extra_args(false);
  sim_cmd->add_option("--cell", sim.cell, "Cell of the study's sweep")->default_val(0);
  sim_cmd->add_option("--steps", sim.steps, "Steps (0 = the study's horizon)")->default_val(0)->check(CLI::NonNegativeNumber);
  CLI::Option* angle0 = sim_cmd->add_option("--angle0", sim.angle0, "Start angle [rad] (default: angle0, or angle0_max for random starts)");
  sim_cmd->add_option("-o,--output", sim.output, "Output file (.csv or .h5; default CSV on stdout)");

  std::string summary_path, summary_csv;
  CLI::App* summary_cmd = app.add_subcommand("summarize", "Per-cell table of a result file: statuses, θ statistics, errors, settle");
  summary_cmd->add_option("result", summary_path, "Result file (.h5 or .h5.partial)")->required();
  summary_cmd->add_option("--csv", summary_csv, "Also write the table as CSV to this file");

  MergeArgs merge;
  CLI::App* merge_cmd = app.add_subcommand("merge", "Join the shard files of one study (hmco run --shard) into one result file");
  merge_cmd->add_option("-o,--output", merge.output, "Merged result file")->required();
  merge_cmd->add_option("shards", merge.inputs, "Shard files (.h5)")->required()->check(CLI::ExistingFile);
  merge_cmd->add_flag("--overwrite", merge.overwrite, "Replace an existing result file");

  CLI::App* keys_cmd = app.add_subcommand("keys", "Print every study-config key (type, default, range, meaning) as Markdown");

  std::string presets_dir = HMCO_PRESETS_DIR;
  CLI::App* presets_cmd = app.add_subcommand("presets", "List the studies shipped in studies/");
  presets_cmd->add_option("--dir", presets_dir, "Where the presets live")->default_val(presets_dir);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  for (int i = 0; i < argc; ++i) run.command_line += (i ? " " : "") + std::string(argv[i]);
  merge.command_line = run.command_line;
  if (*run_cmd) return run_command(run);
  if (*plan_cmd) return plan_command(plan_path, plan_overrides);
  if (*merge_cmd) return merge_command(merge);
  if (*sim_cmd) {
    sim.angle0_set = angle0->count() > 0;
    return simulate_command(sim);
  }
  if (*presets_cmd) return presets_command(presets_dir);
  if (*keys_cmd) {
    std::fputs(hmco::config::describe_keys().c_str(), stdout);
    return kExitOk;
  }
  if (*summary_cmd) return hmco::summary::summarize_command(summary_path, summary_csv);
  return kExitUsage;
}
