// hmco._core: the native half of `hmco` in Python (analysis/python/hmco/study.py wraps it). It adds
// no logic of its own: studies load through the config layer, plans are `hmco plan`'s text, the key
// table is `hmco keys`' rows, and runs go through the CLI's run steps (python_run.hpp).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "engine/limits.hpp"
#include "studies/cli/checked_result.hpp"
#include "studies/cli/plan_report.hpp"
#include "studies/cli/plugins.hpp"
#include "studies/cli/resource_bounds.hpp"
#include "studies/config/key_schema.hpp"
#include "studies/config/study_loader.hpp"
#include "studies/python/limits_module.hpp"
#include "studies/python/python_errors.hpp"
#include "studies/python/python_run.hpp"
#include "studies/python/run_schema.hpp"
#include "studies/python/sensitivity_module.hpp"
#include "studies/cli/build_info.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace hmco::python {
namespace {

// A study file (text empty) or TOML text named `source`, with --set overrides; ConfigError else.
Study load(const std::string& source, const std::string& text, const std::vector<std::string>& overrides) {
  try {
    return text.empty() ? config::load_study_file(source, overrides) : config::load_study_text(text, overrides, source);
  } catch (const config::ConfigError& e) {
    raise_config_error(e);
  }
}

// The checks of a result file every C++ reader makes (checked_result.hpp), in a reader process;
// hmco.errors.FormatError naming the problem, MemoryError past the memory there is. runs = false:
// the structure alone, without the runs' values, which hmco.load checks when they are read
// (analysis/results/FORMAT.md §11 (Checked when read)).
void check_result_file(const std::string& path, bool verify_checksum, bool runs) {
  results::ReadOptions read;
  read.verify_checksum = verify_checksum;
  read.runs = runs;
  read.max_bytes = cli::available_memory_bytes();  // -1 (unknown): not bounded
  std::string failure;
  bool too_large = false;
  {
    const py::gil_scoped_release unlocked;
    try {
      cli::check_result_file(path, read);
    } catch (const results::TooLargeError& e) {
      failure = e.what();
      too_large = true;
    } catch (const results::FormatError& e) {
      failure = e.what();
    }
  }
  if (too_large) {
    PyErr_SetString(PyExc_MemoryError, failure.c_str());
    throw py::error_already_set();
  }
  if (!failure.empty()) raise_format_error(failure);
}

py::dict plan_numbers(const Study& s) {
  const cli::ResourceBounds b = cli::resource_bounds(s, 0, 0);
  return py::dict("cells"_a = s.cells.size(), "replicates"_a = s.replicates, "runs"_a = s.num_runs(),
                  "env_steps_bound"_a = cli::env_step_bound(s), "memory_bytes"_a = b.memory_bytes,
                  "disk_bytes"_a = b.disk_bytes, "threads"_a = b.threads, "lanes"_a = b.lanes);
}

// HMCO_PLUGINS, then `paths`: what `hmco --plugin` loads (studies/cli/plugins.hpp); UsageError else.
void load_plugins(const std::vector<std::string>& paths) {
  std::vector<std::string> all = cli::plugins_from_environment();
  all.insert(all.end(), paths.begin(), paths.end());
  try {
    cli::load_plugins(all);
  } catch (const cli::PluginError& e) {
    raise_usage_error("plugin " + std::string(e.what()));
  }
}

py::list key_table() {
  py::list rows;
  for (const config::KeyRow& r : config::key_rows())
    rows.append(py::dict("key"_a = r.key, "type"_a = r.type, "unit"_a = r.unit, "default"_a = r.default_value,
                         "allowed"_a = r.allowed,
                         "meaning"_a = r.meaning));
  return rows;
}

}  // namespace
}  // namespace hmco::python

PYBIND11_MODULE(_core, m) {
  using namespace hmco;
  using namespace hmco::python;
  m.doc() = "hmco's engine: load and plan studies, run them into result files (use hmco.Study / hmco.run)";
  m.attr("__version__") = HMCO_VERSION;
  m.attr("git_commit") = hmco::cli::git_commit();

  py::class_<Study>(m, "NativeStudy", "A validated, expanded study (hmco::Study)")
      .def_readonly("name", &Study::name)
      .def_readonly("seed", &Study::seed)
      .def_readonly("replicates", &Study::replicates)
      .def_readonly("config_toml", &Study::resolved_toml)
      .def_property_readonly("runs", &Study::num_runs)
      .def_property_readonly("cells", [](const Study& s) { return s.cells.size(); })
      .def_property_readonly("param_names", &Study::param_names)
      .def("plan_text", [](const Study& s, const std::string& directory) { return cli::plan_report(s, directory); },
           "directory"_a)
      .def("plan_numbers", &plan_numbers);

  m.def("load_study", &load, "source"_a, "text"_a, "overrides"_a,
        "The study file `source` (text empty) or TOML `text` named `source`, with key=value overrides; "
        "hmco.errors.ConfigError as `hmco run` would report it");
  m.def("working_directory", &cli::working_directory);
  m.def("check_result_file", &check_result_file, "path"_a, "verify_checksum"_a, "runs"_a = true,
        "The C++ readers' checks of a result file (schema, values, its config, the study it describes) in "
        "a reader process: hmco.errors.FormatError naming the problem, MemoryError when it does not fit; "
        "runs=False: the structure alone, not the runs' values");
  m.def("load_plugins", &load_plugins, "paths"_a,
        "Load the scenario plugins in HMCO_PLUGINS and `paths` (each once), as hmco --plugin does; "
        "hmco.errors.UsageError naming the path for a refused one or after the first study of the process");
  m.def("loaded_plugins", &cli::loaded_plugins, "The plugin files loaded so far (canonical paths)");
  m.def("keys", &key_table, "The rows of `hmco keys`: dicts with key, type, default, allowed, meaning");
  m.def(
      "limits",
      [] {
        py::list rows;
        for (const limits::Limit& l : limits::all())
          rows.append(py::dict("name"_a = l.name, "max"_a = l.max, "dimension"_a = l.dimension, "meaning"_a = l.meaning));
        return rows;
      },
      "The study limits (engine/limits.hpp): dicts with name, max, dimension, meaning");
  m.def("limits_module", &limits_module_text,
        "The text analysis/python/hmco/limits.py must have: the study limits as Python numbers");
  m.def("run_variables", &run_variables,
        "The result file's per-run variables (analysis/results/schema.hpp): dicts with name, h5_name, dims, "
        "kind, size, fill, optional, long_name, units");
  m.def("schema2_outputs", &schema2_outputs,
        "The built-in scenarios' declared outputs a schema-2 file held under another name: dicts with kind, name, "
        "schema2_name, per_update, long_name, units (engine/scenarios/run_output.hpp)");

  m.def("precision_cell_variables", &precision_cell_variables,
        "The variables over `cell` that a precision study's file adds (analysis/results/schema.hpp)");

  add_sensitivity(m);

  py::class_<RunResult>(m, "RunResult")
      .def_readonly("code", &RunResult::code)
      .def_readonly("messages", &RunResult::messages)
      .def_readonly("pending", &RunResult::pending);
  m.def(
      "run",
      [](const std::string& study_path, const std::string& study_text, const std::vector<std::string>& overrides,
         const std::string& output, py::object threads, py::object lanes, bool overwrite, bool resume,
         py::object checkpoint_seconds, py::object checkpoint_runs, bool ignore_resource_limits, bool quiet,
         const std::string& command_line, const std::string& resume_hint, py::object progress) {
        cli::RunArgs a;
        a.study_path = study_path;
        a.study_text = study_text;
        a.overrides = overrides;
        a.output = output;
        a.output_option = "out=";
        a.overwrite = overwrite;
        a.resume = resume;
        a.ignore_resource_limits = ignore_resource_limits;
        a.quiet = quiet;
        a.command_line = command_line;
        a.resume_hint = resume_hint;
        return run_study_file(std::move(a), {threads, lanes, checkpoint_seconds, checkpoint_runs}, std::move(progress));
      },
      "study_path"_a, "study_text"_a, "overrides"_a, "output"_a, "threads"_a, "lanes"_a, "overwrite"_a, "resume"_a,
      "checkpoint_seconds"_a, "checkpoint_runs"_a, "ignore_resource_limits"_a, "quiet"_a, "command_line"_a,
      "resume_hint"_a, "progress"_a,
      "`hmco run` into `output` with the GIL released; returns its exit code, messages and the exception "
      "(KeyboardInterrupt) that stopped it");
}
