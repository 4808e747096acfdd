// hmco: batched Monte-Carlo studies of human–machine co-adaptation by policy gradient.
//
// main() is the program's boundary: numbers on the command line are parsed strictly here (see
// config/cli_numbers.hpp), and no exception leaves it — a failure is a message and exit 1 (2 for a
// bad config), never an abort (exit 134).
#include <CLI/CLI.hpp>
#include <hdf5.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <limits>
#include <new>
#include <optional>

#include "analysis/results/fault_injection.hpp"
#include "analysis/summary/summarize.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/plugins.hpp"
#include "studies/config/cli_numbers.hpp"
#include "studies/config/grid.hpp"
#include "studies/config/key_schema.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/cli/build_info.hpp"

namespace {

using namespace hmco::cli;
namespace config = hmco::config;

constexpr std::int64_t kMaxSimulateSteps = 1000000;  // --steps of hmco simulate: the largest scenario.horizon

// An exception that escapes a thread other than main's (std::terminate): still a message and exit 1.
[[noreturn]] void on_terminate() {
  std::string what = "unknown error";
  if (std::exception_ptr e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::bad_alloc&) {
      what = "out of memory";
    } catch (const std::exception& x) {
      what = x.what();
    } catch (...) {
    }
  }
  std::fprintf(stderr, "hmco: fatal error: %s\n", what.c_str());
  std::_Exit(kExitFailure);
}

// Prints "hmco SUB: MESSAGE" and returns false when `message` is not empty.
bool ok_or_report(const char* sub, const std::string& message) {
  if (message.empty()) return true;
  std::fprintf(stderr, "hmco %s: %s\n", sub, message.c_str());
  return false;
}

bool to_int(const char* sub, const char* option, const std::string& text, std::int64_t lo, std::int64_t hi,
            int* out, std::string_view range = {}) {
  std::int64_t v = 0;
  if (!ok_or_report(sub, config::parse_int_arg(option, text, lo, hi, &v, range))) return false;
  *out = static_cast<int>(v);
  return true;
}

// --shard I/N: both parts plain non-negative integers, I < N (N ≤ the study's runs is checked by run).
std::string shard_problem(const std::string& shard) {
  const std::string rule = "--shard " + (shard.empty() ? std::string("\"\"") : config::shown(shard)) +
                           ": expected I/N with integers 0 ≤ I < N ≤ 2^63-1";
  const auto slash = shard.find('/');
  if (slash == std::string::npos) return rule;
  std::int64_t index = 0, count = 0;
  const std::int64_t max = std::numeric_limits<std::int64_t>::max();
  if (!config::parse_int_arg("I", std::string_view(shard).substr(0, slash), 0, max, &index).empty() ||
      !config::parse_int_arg("N", std::string_view(shard).substr(slash + 1), 1, max, &count).empty() ||
      index >= count)
    return rule;
  return "";
}

int run_main(int argc, char** argv) {
  CLI::App app{"hmco " HMCO_VERSION " — batched Monte-Carlo studies of human–machine co-adaptation by policy gradient"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("hmco " HMCO_VERSION " (") + git_commit() + ")");
  // Scenario plugins (plugins.hpp), accepted before or after the subcommand (fallthrough); they are
  // loaded after parsing, which reads no scenario, and before any command does.
  std::vector<std::string> plugin_paths;
  app.add_option("--plugin", plugin_paths,
                 "Load a scenario plugin (a shared library built against this hmco; repeatable; also "
                 "HMCO_PLUGINS=PATH:PATH)")
      ->type_name("PATH")->allow_extra_args(false);
  app.fallthrough();

  // Numeric options are read as text and converted below (strictly, with the range in the message).
  // A path option given as "" is passed on as an empty path (refused, output_claim.hpp), never
  // taken for the option's absence.
  RunArgs run;
  std::string run_output, run_threads = "0", run_lanes = "0", run_seed, run_ckpt_seconds = "5", run_ckpt_runs = "1000";
  CLI::App* run_cmd = app.add_subcommand("run", "Run a study and write every run into one HDF5 file");
  run_cmd->add_option("study", run.study_path, "Study file (TOML)")->required()->check(CLI::ExistingFile);
  CLI::Option* run_output_opt = run_cmd->add_option("-o,--output", run_output, "Result file (default: <study name>.h5)");
  run_cmd->add_option("--set", run.overrides, "Override a config key: key=value (repeatable)")->allow_extra_args(false);
  run_cmd->add_option("--threads", run_threads, "Worker threads, 0 to 1024 (0 = all cores)")
      ->type_name("INT")->default_str("0");
  run_cmd->add_option("--lanes", run_lanes, "Runs in flight in total, 0 to 1048576 (0 = 256 per thread; fewer for a dense rbf policy with many parameters, 16 at H = 1024)")
      ->type_name("INT")->default_str("0");
  CLI::Option* seed_opt = run_cmd->add_option("--seed", run_seed, "Override study.seed: an integer in [0, 2^63-1]")
      ->type_name("INT");
  CLI::Option* shard_opt = run_cmd->add_option(
      "--shard", run.shard, "I/N: compute only shard I of N (runs [I·R/N, (I+1)·R/N)); join with hmco merge");
  run_cmd->add_flag("--overwrite", run.overwrite, "Replace an existing result file");
  run_cmd->add_flag("--ignore-resource-limits", run.ignore_resource_limits,
                    "Run even if the study's memory or disk bound (hmco plan) exceeds what is available");
  run_cmd->add_flag("--resume", run.resume, "Continue OUT.h5.partial from an interrupted run, skipping finished runs");
  run_cmd->add_option("--checkpoint-seconds", run_ckpt_seconds,
                      "Flush finished runs to the .partial file at least this often, in (0, 1e6] s")
      ->type_name("FLOAT")->default_str("5");
  run_cmd->add_option("--checkpoint-runs", run_ckpt_runs, "... and at least every this many runs, in [1, 1e12]")
      ->type_name("INT")->default_str("1000");
  run_cmd->add_flag("-q,--quiet", run.quiet, "No progress on stderr");

  std::string plan_path;
  std::vector<std::string> plan_overrides;
  CLI::App* plan_cmd = app.add_subcommand("plan", "Show the expanded grid, run count and env-step bound; run nothing");
  plan_cmd->add_option("study", plan_path, "Study file (TOML)")->required()->check(CLI::ExistingFile);
  plan_cmd->add_option("--set", plan_overrides, "Override a config key: key=value (repeatable)")->allow_extra_args(false);

  SimulateArgs sim;
  std::string sim_cell = "0", sim_steps = "0", sim_angle0;
  CLI::App* sim_cmd = app.add_subcommand("simulate", "Deterministic rollout with given learned parameters (no exploration), CSV or HDF5");
  sim_cmd->add_option("study", sim.study_path, "Study file (TOML)")->required()->check(CLI::ExistingFile);
  sim_cmd->add_option("--param", sim.params, "Learned parameter value: NAME=VALUE, e.g. kd=6.32 or m1.kp=16 (repeatable)")
      ->allow_extra_args(false);
  sim_cmd->add_option("--set", sim.overrides, "Override a config key: key=value (repeatable)")->allow_extra_args(false);
  sim_cmd->add_option("--cell", sim_cell, "Cell of the study's sweep, in [0, cells - 1]")->type_name("INT")->default_str("0");
  sim_cmd->add_option("--steps", sim_steps, "Steps, in [0, 1e6] (0 = the study's horizon)")->type_name("INT")->default_str("0");
  CLI::Option* angle0 = sim_cmd->add_option("--angle0", sim_angle0,
                                            "Start angle [rad], like scenario.angle0 (default: angle0, or angle0_max for random starts)")
      ->type_name("FLOAT");
  std::string sim_output;
  CLI::Option* sim_output_opt =
      sim_cmd->add_option("-o,--output", sim_output, "Output file (.csv or .h5; default CSV on stdout)");
  sim_cmd->add_flag("--overwrite", sim.overwrite, "Replace an existing output file");

  std::string summary_path, summary_csv;
  CLI::App* summary_cmd = app.add_subcommand("summarize", "Per-cell table of a result file: statuses, θ statistics, errors, settle");
  summary_cmd->add_option("result", summary_path, "Result file (.h5), or the journal .h5.partial of an unfinished or running study")->required();
  CLI::Option* summary_csv_opt = summary_cmd->add_option("--csv", summary_csv, "Also write the table as CSV to this file");
  bool summary_overwrite = false;
  summary_cmd->add_flag("--overwrite", summary_overwrite, "Replace an existing CSV file");

  SensitivityArgs sens;
  std::string sens_csv, sens_resamples = std::to_string(sens.resamples), sens_seed = std::to_string(sens.seed);
  CLI::App* sens_cmd = app.add_subcommand(
      "sensitivity", "Sobol' indices S1, ST with bootstrap CIs (design saltelli) or Morris mu*, sigma (design morris) "
                     "of a per-cell metric of a result file, per sweep group");
  sens_cmd->add_option("result", sens.path, "Result file (.h5) of a study with a [design] table")->required();
  sens_cmd->add_option("--metric", sens.metric,
                       "The outcome per cell: a numeric column of `hmco summarize --csv` (within_share, "
                       "settle_episodes_median, error_median, return_final_mean, ...) or var:NAME, the mean over "
                       "the cell's kept runs of a per-run variable (n_steps, a scenario output, ...); default "
                       "within_share, or return_final_mean for a scenario without an optimum")
      ->type_name("M");
  CLI::Option* sens_csv_opt = sens_cmd->add_option("--csv", sens_csv, "Also write the indices as CSV to this file");
  sens_cmd->add_option("--resamples", sens_resamples,
                       "Bootstrap resamples of the base rows for the 95% percentile CIs, in [" +
                           std::to_string(hmco::sensitivity::kMinResamples) + ", " +
                           std::to_string(hmco::sensitivity::kMaxResamples) + "]")
      ->type_name("INT")->default_str(sens_resamples);
  sens_cmd->add_option("--seed", sens_seed, "Bootstrap seed (Philox key), an integer in [0, 2^63-1]")
      ->type_name("INT")->default_str(sens_seed);
  sens_cmd->add_flag("--overwrite", sens.overwrite, "Replace an existing CSV file");

  MergeArgs merge;
  CLI::App* merge_cmd = app.add_subcommand("merge", "Join the shard files of one study (hmco run --shard) into one result file");
  merge_cmd->add_option("-o,--output", merge.output, "Merged result file")->required();
  merge_cmd->add_option("shards", merge.inputs, "Shard files (.h5)")->required()->check(CLI::ExistingFile);
  merge_cmd->add_flag("--overwrite", merge.overwrite, "Replace an existing result file");

  CLI::App* keys_cmd = app.add_subcommand("keys", "Print every study-config key (type, default, range, meaning) as Markdown");

  std::string presets_dir = hmco::cli::presets_dir();
  CLI::App* presets_cmd = app.add_subcommand("presets", "List the studies shipped in studies/");
  presets_cmd->add_option("--dir", presets_dir, "Where the presets live")->default_val(presets_dir);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  try {
    std::vector<std::string> plugins = plugins_from_environment();
    plugins.insert(plugins.end(), plugin_paths.begin(), plugin_paths.end());
    load_plugins(plugins);
  } catch (const PluginError& e) {
    std::fprintf(stderr, "hmco: plugin %s\n", e.what());
    return kExitUsage;
  }
  run.plugins = plugin_paths;  // the resume hint repeats them (HMCO_PLUGINS is the caller's to keep)
  for (int i = 0; i < argc; ++i) run.command_line += (i ? " " : "") + std::string(argv[i]);
  merge.command_line = run.command_line;
  if (*run_cmd) {
    // --seed is study.seed: the same range (the key table's text) and the same integer type.
    const config::KeySpec& seed_spec = *config::find_key_any("study.seed");
    std::int64_t ckpt_runs = 0;
    double ckpt_seconds = 0;
    if (!to_int("run", "--threads", run_threads, 0, kMaxThreads, &run.threads) ||
        !to_int("run", "--lanes", run_lanes, 0, kMaxLanes, &run.lanes) ||
        (seed_opt->count() > 0 &&
         !ok_or_report("run", config::parse_int_arg("--seed", run_seed, 0, std::numeric_limits<std::int64_t>::max(),
                                                     &run.seed, config::allowed_text(seed_spec)))) ||
        !ok_or_report("run", config::parse_number_arg("--checkpoint-seconds", run_ckpt_seconds, 0,
                                                       kMaxCheckpointSeconds, true, false, &ckpt_seconds)) ||
        !ok_or_report("run", config::parse_int_arg("--checkpoint-runs", run_ckpt_runs, 1, kMaxCheckpointRuns,
                                                    &ckpt_runs, "[1, 1e12]")) ||
        (shard_opt->count() > 0 && !ok_or_report("run", shard_problem(run.shard))))
      return kExitUsage;
    if (run_output_opt->count() > 0) run.output = run_output;
    run.checkpoint_seconds = ckpt_seconds;
    run.checkpoint_runs = ckpt_runs;
    return run_command(run);
  }
  if (*plan_cmd) return plan_command(plan_path, plan_overrides);
  if (*merge_cmd) return merge_command(merge);
  if (*sim_cmd) {
    // --angle0 holds the rollout to scenario.angle0's range.
    const config::KeySpec& angle_spec = *config::find_key_any("scenario.angle0");
    if (!to_int("simulate", "--cell", sim_cell, 0, config::kMaxCells - 1, &sim.cell, "[0, cells - 1]") ||
        !to_int("simulate", "--steps", sim_steps, 0, kMaxSimulateSteps, &sim.steps,
                "[0, 1e6] (0 = the study's horizon)") ||
        (angle0->count() > 0 &&
         !ok_or_report("simulate", config::parse_number_arg("--angle0", sim_angle0, angle_spec.lo, angle_spec.hi,
                                                            angle_spec.lo_open, angle_spec.hi_open, &sim.angle0))))
      return kExitUsage;
    sim.angle0_set = angle0->count() > 0;
    if (sim_output_opt->count() > 0) sim.output = sim_output;
    return simulate_command(sim);
  }
  if (*sens_cmd) {
    std::int64_t seed = 0;
    if (!to_int("sensitivity", "--resamples", sens_resamples, hmco::sensitivity::kMinResamples,
                hmco::sensitivity::kMaxResamples, &sens.resamples) ||
        !ok_or_report("sensitivity", config::parse_int_arg("--seed", sens_seed, 0,
                                                           std::numeric_limits<std::int64_t>::max(), &seed)))
      return kExitUsage;
    sens.seed = static_cast<std::uint64_t>(seed);
    if (sens_csv_opt->count() > 0) sens.csv = sens_csv;
    return sensitivity_command(sens);
  }
  if (*presets_cmd) return presets_command(presets_dir);
  if (*keys_cmd) {
    std::fputs(hmco::config::describe_keys().c_str(), stdout);
    return kExitOk;
  }
  if (*summary_cmd)
    return summarize_command(summary_path, summary_csv_opt->count() > 0 ? std::optional(summary_csv) : std::nullopt,
                             summary_overwrite);
  return kExitUsage;
}

}  // namespace

int main(int argc, char** argv) {
  // HDF5's own atexit cleanup crashes when a close fails (a full disk); hmco closes its files itself.
  H5dont_atexit();
  // A reader that goes away (`hmco run ... 2>&1 | head -c1`) must not kill a study by SIGPIPE half
  // way (lock and journal left behind): writes to a closed pipe fail with EPIPE instead, messages
  // and progress are then simply not seen, and the command runs to its normal end. A table or CSV
  // on stdout ends quietly there too (exit 0, as if the reader had read it all).
  std::signal(SIGPIPE, SIG_IGN);
  std::set_terminate(on_terminate);
  // Test-only: the reliability tests make a chosen write fail (analysis/results/fault_injection.hpp).
  if (const char* fault = std::getenv("HMCO_TEST_FAULT")) hmco::results::configure_fault_injection(fault);
  try {
    return run_main(argc, argv);
  } catch (const config::ConfigError& e) {  // bad input that a command did not catch: still usage
    std::fprintf(stderr, "hmco: %s\n", e.what());
    return kExitUsage;
  } catch (const config::LoadInterrupted& e) {
    std::fprintf(stderr, "hmco: %s\n", e.what());
    return kExitInterrupted;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "hmco: out of memory\n");
    return kExitFailure;
  } catch (const std::filesystem::filesystem_error& e) {
    std::string paths = e.path1().string();
    if (!e.path2().empty()) paths += " and " + e.path2().string();
    std::fprintf(stderr, "hmco: %s: %s (%s)\n", paths.empty() ? "file system" : paths.c_str(),
                 e.code().message().c_str(), e.what());
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hmco: %s\n", e.what());
    return kExitFailure;
  } catch (...) {
    std::fprintf(stderr, "hmco: unknown error\n");
    return kExitFailure;
  }
}
