// `hmco sensitivity FILE [--metric M] [--csv OUT] [--resamples B] [--seed S] [--overwrite]`: global
// sensitivity indices of the design stored in a result file (analysis/sensitivity/README.md) — Sobol'
// S1 and ST with bootstrap CIs for a saltelli design, Morris μ* and σ for a morris design — of one
// metric per cell (analysis/sensitivity/cell_metric.hpp: a column of `hmco summarize` or var:NAME),
// one table per sweep group. Like `hmco summarize`, the file is read, checked against its own config
// and analysed in a reader process (analysis/results/reader_process.hpp), which sends back only the
// table and the CSV; the CSV output is claimed before anything is read.
#include <algorithm>
#include <iostream>
#include <memory>

#include "analysis/results/output_claim.hpp"
#include "analysis/results/reader_process.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/study_match.hpp"
#include "analysis/sensitivity/cell_metric.hpp"
#include "analysis/sensitivity/design_file.hpp"
#include "analysis/sensitivity/sensitivity_format.hpp"
#include "analysis/summary/summarize.hpp"
#include "studies/cli/commands.hpp"
#include "studies/cli/resource_bounds.hpp"
#include "studies/cli/stored_study.hpp"

namespace hmco::cli {
namespace {

namespace sens = hmco::sensitivity;

struct Tables {
  std::string table, csv;
};

// The report of a read, checked file (in the reader process).
sens::SensitivityReport report_of(const results::ResultFile& file, const SensitivityArgs& args) {
  const sens::Design design = sens::read_design(file);
  const std::int64_t P = sens::design_points(design);
  const std::vector<summary::CellSummary> cells = summary::summarize(file);
  const sens::CellMetric metric = sens::cell_metric(file, cells, args.metric);
  sens::SensitivityReport r;
  r.method = design.method;
  r.metric = metric.name;
  r.factors = design.factors;
  r.bootstrap = {args.resamples, 0.95, args.seed};
  r.groups = sens::design_indices(metric.values, design, r.bootstrap);
  // The sweep axes crossed with the design: every axis that is not a factor.
  std::vector<std::size_t> axes;
  for (std::size_t a = 0; a < file.axes.size(); ++a)
    if (std::find(design.factors.begin(), design.factors.end(), file.axes[a].variable) == design.factors.end())
      axes.push_back(a), r.group_axes.push_back(file.axes[a].variable);
  for (const sens::GroupIndices& g : r.groups) {
    std::vector<std::string> values;
    for (std::size_t a : axes) values.push_back(cells[static_cast<std::size_t>(g.sweep_cell * P)].axis_values[a]);
    r.group_values.push_back(std::move(values));
  }
  std::int64_t finished = 0;
  for (Status st : file.status) finished += st != Status::kPending;
  std::string factors;
  for (const std::string& f : design.factors) factors += (factors.empty() ? "" : ", ") + f;
  r.title = "study " + file.study_name + ": design " + design.method + " of " + factors + " (N = " +
            std::to_string(design.samples) + "), " + std::to_string(r.groups.size()) + " sweep group(s) of " +
            std::to_string(P) + " cells × " + std::to_string(file.replicates) +
            " replicates, " + std::to_string(finished) + "/" + std::to_string(file.runs) + " runs finished (" +
            file.path + ")";
  return r;
}

}  // namespace

int sensitivity_command(const SensitivityArgs& args) {
  std::unique_ptr<results::OutputClaim> csv;
  try {
    if (args.csv)
      csv = std::make_unique<results::OutputClaim>(results::OutputRequest{*args.csv, "--csv", {{args.path, ""}}, args.overwrite, ""});
  } catch (const results::UsageError& e) {
    std::cerr << "hmco sensitivity: " << e.what() << '\n';
    return kExitUsage;
  }
  Tables out;
  try {
    results::ReadOptions read;
    read.episodes = false;
    read.max_bytes = available_memory_bytes();  // −1 (unknown): not bounded
    int received = 0;
    results::in_reader_process(
        args.path,
        [&](const results::SendToParent& send) {
          results::ResultFile file = results::read_results(args.path, read);
          const ParamLayout params{file.param_names, file.param_units,
                                   file.schema_version >= 3 ? file.outputs : std::vector<OutputColumn>{}};
          const Study study = stored_study(file.config_toml, args.path, "file", &params);
          results::adopt_schema2_outputs(file, study);
          results::check_matches_study(file, study);
          const sens::SensitivityReport r = report_of(file, args);
          send(sens::format_table(r));
          send(csv ? sens::format_csv(r) : std::string());
        },
        [&](std::string_view message) { (received++ == 0 ? out.table : out.csv) = message; });
  } catch (const results::FormatError& e) {
    std::cerr << "hmco sensitivity: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "hmco sensitivity: " << args.path << ": " << e.what() << '\n';
    return kExitFailure;
  }
  std::cout << out.table;
  std::cout.flush();
  if (csv) {
    try {
      csv->write(out.csv);
    } catch (const results::UsageError& e) {
      std::cerr << "hmco sensitivity: --csv " << e.what() << '\n';
      return kExitUsage;
    } catch (const std::exception& e) {
      std::cerr << "hmco sensitivity: cannot write " << *args.csv << ": " << e.what() << '\n';
      return kExitFailure;
    }
  }
  return kExitOk;
}

}  // namespace hmco::cli
