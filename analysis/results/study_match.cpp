#include "analysis/results/study_match.hpp"

#include <algorithm>
#include <cstdio>

#include "analysis/results/record_check.hpp"
#include "engine/scenarios/run_output.hpp"

namespace hmco::results {
namespace {

constexpr std::size_t kListShown = 6;  // values of a list named in a message

std::string number_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

template <class T>
std::string list_text(const std::vector<T>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size() && i < kListShown; ++i) {
    if (i > 0) out += ", ";
    if constexpr (std::is_same_v<T, std::string>) out += "\"" + values[i] + "\"";
    else out += number_text(values[i]);
  }
  if (values.size() > kListShown) out += ", ... (" + std::to_string(values.size()) + " values)";
  return out + "]";
}

std::string differs(const std::string& what, const std::string& found, const std::string& expected) {
  return what + " is " + found + " in the file but " + expected + " by its config";
}

// The axis' value in every cell, as the writer stores it (result_layout.cpp).
template <class T>
std::vector<T> per_cell(const Study& s, std::size_t axis, const std::vector<T>& values) {
  std::vector<T> out;
  out.reserve(s.cells.size());
  for (const std::vector<int>& index : s.cell_index) out.push_back(values[static_cast<std::size_t>(index[axis])]);
  return out;
}

std::string axis_mismatch(const ResultFile& f, const Study& s) {
  if (f.axes.size() != s.axes.size())
    return differs("the number of sweep axes", std::to_string(f.axes.size()), std::to_string(s.axes.size()));
  for (std::size_t i = 0; i < s.axes.size(); ++i) {
    const CellCoordinate& got = f.axes[i];
    const SweepAxis& want = s.axes[i];
    const std::string which = "sweep axis " + std::to_string(i + 1);
    if (got.variable != want.variable) return differs(which, "'" + got.variable + "'", "'" + want.variable + "'");
    if (got.config_key != want.key)
      return differs("the config_key of sweep axis '" + got.variable + "'", "'" + got.config_key + "'",
                     "'" + want.key + "'");
    if (got.numeric != want.numeric)
      return differs("sweep axis '" + got.variable + "'", got.numeric ? "numeric" : "text",
                     want.numeric ? "numeric" : "text");
    if (want.numeric) {
      const std::vector<double> expected = per_cell(s, i, want.numbers);
      if (got.numbers != expected)
        return differs("sweep axis '" + got.variable + "'", list_text(got.numbers), list_text(expected));
    } else {
      const std::vector<std::string> expected = per_cell(s, i, want.labels);
      if (got.labels != expected)
        return differs("sweep axis '" + got.variable + "'", list_text(got.labels), list_text(expected));
    }
  }
  return "";
}

// The design's attributes and design_point as the writer stores them (result_layout.cpp).
std::string design_mismatch(const ResultFile& f, const Study& s) {
  if (!f.design || !s.design) {
    if (f.design.has_value() == s.design.has_value()) return "";
    return f.design ? "the file has design attributes (design_method) but its config no [design]"
                    : "the file lacks the design attributes (design_method) of its config's [design]";
  }
  const FileDesign& got = *f.design;
  const StudyDesign& want = *s.design;
  std::string factors;
  for (std::size_t i = want.first_factor; i < s.axes.size(); ++i) factors += (factors.empty() ? "" : " ") + s.axes[i].variable;
  const auto n = [](auto v) { return std::to_string(v); };
  if (got.method != want.method) return differs("root attribute 'design_method'", "'" + got.method + "'", "'" + want.method + "'");
  if (got.factors != factors) return differs("root attribute 'design_factors'", "'" + got.factors + "'", "'" + factors + "'");
  if (got.samples != want.samples) return differs("root attribute 'design_samples'", n(got.samples), n(want.samples));
  if (got.seed != want.seed) return differs("root attribute 'design_seed'", n(got.seed), n(want.seed));
  if (got.scramble != want.scramble) return differs("root attribute 'design_scramble'", n(int(got.scramble)), n(int(want.scramble)));
  if (got.levels != want.levels) return differs("root attribute 'design_levels'", n(got.levels), n(want.levels));
  for (std::size_t c = 0; c < got.point.size(); ++c)
    if (got.point[c] != static_cast<std::int64_t>(c) % want.points)
      return differs("design_point of cell " + n(c), n(got.point[c]), n(static_cast<std::int64_t>(c) % want.points));
  return "";
}

std::string outputs_text(const std::vector<OutputColumn>& outputs) {
  std::string text;
  for (const OutputColumn& c : outputs) text += (text.empty() ? "" : ", ") + c.name + (c.per_update ? "(update)" : "");
  return "[" + text + "]";
}

}  // namespace

void adopt_schema2_outputs(ResultFile& f, const Study& study) {
  if (f.schema_version >= 3) return;
  std::vector<OutputColumn> outputs;
  std::vector<std::string> datasets;
  std::vector<std::vector<double>> values;
  for (const RunOutput* o : study_run_outputs(study)) {
    for (std::size_t i = 0; i < f.outputs.size(); ++i)
      if (!o->schema2_name.empty() && f.output_datasets[i] == o->schema2_name) {
        OutputColumn c = output_column(*o);
        c.per_update = f.outputs[i].per_update;  // as stored; study_mismatch compares it with the declaration
        outputs.push_back(std::move(c));
        datasets.push_back(f.output_datasets[i]);
        values.push_back(i < f.output_values.size() ? std::move(f.output_values[i]) : std::vector<double>{});
      }
  }
  f.outputs = std::move(outputs);
  f.output_datasets = std::move(datasets);
  if (!f.output_values.empty()) f.output_values = std::move(values);
}

// A precision study's file states its rule exactly as the config does; the run dimension is then
// the sum of cell_replicates (checked by the reader), not cells × replicates.
static std::string precision_mismatch(const ResultFile& f, const Study& s) {
  if (f.precision.has_value() != s.precise())
    return differs("the precision rule", f.precision ? "present (root attribute 'precision_metric')" : "absent",
                   s.precise() ? "[study.precision]" : "none");
  if (!s.precise()) return "";
  const FilePrecision& p = *f.precision;
  const std::string metric(to_string(s.precision_metric));
  if (p.metric != metric) return differs("root attribute 'precision_metric'", "'" + p.metric + "'", "'" + metric + "'");
  if (p.half_width != s.precision_half_width)
    return differs("root attribute 'precision_half_width'", std::to_string(p.half_width),
                   std::to_string(s.precision_half_width));
  if (p.max_replicates != s.precision_max_replicates || p.batch != s.precision_batch)
    return differs("root attributes 'precision_max_replicates', 'precision_batch'",
                   std::to_string(p.max_replicates) + ", " + std::to_string(p.batch),
                   std::to_string(s.precision_max_replicates) + ", " + std::to_string(s.precision_batch));
  return "";
}

std::string study_mismatch(const ResultFile& f, const Study& s) {
  if (std::string precision = precision_mismatch(f, s); !precision.empty()) return precision;
  RecordShape shape = record_shape(s);
  if (s.precise()) shape.runs = f.runs;  // ragged: the reader checked it against cell_replicates
  const auto count = [](std::int64_t v) { return std::to_string(v); };
  const std::pair<const char*, std::pair<std::int64_t, std::int64_t>> dims[] = {
      {"run", {f.runs, shape.runs}},       {"update", {f.updates, shape.updates}},
      {"param", {f.params, shape.params}}, {"cell", {f.cells, static_cast<std::int64_t>(s.cells.size())}},
      {"agent", {f.agents, shape.agents}}, {"episode", {f.episodes, shape.episodes}}};
  for (const auto& [name, lengths] : dims)
    if (lengths.first != lengths.second)
      return differs(std::string("dimension '") + name + "'", count(lengths.first), count(lengths.second));
  if (f.replicates != s.replicates)
    return differs("root attribute 'replicates'", count(f.replicates), count(s.replicates));
  if (f.study_name != s.name)
    return differs("root attribute 'study_name'", "'" + f.study_name + "'", "'" + s.name + "'");
  if (f.seed != s.seed) return differs("root attribute 'seed'", std::to_string(f.seed), std::to_string(s.seed));
  const std::string streams(to_string(s.streams));
  if (f.streams != streams) return differs("root attribute 'streams'", "'" + f.streams + "'", "'" + streams + "'");
  if (f.cells_correlated != (s.streams == Streams::kPaired))
    return differs("root attribute 'cells_correlated'", f.cells_correlated ? "1" : "0",
                   s.streams == Streams::kPaired ? "1" : "0");
  if (f.param_names != s.param_names())
    return differs("param_name", list_text(f.param_names), list_text(s.param_names()));
  if (f.param_units != s.param_units())
    return differs("param_units", list_text(f.param_units), list_text(s.param_units()));
  if (f.agent_names != s.agent_names())
    return differs("agent_name", list_text(f.agent_names), list_text(s.agent_names()));
  if (std::string axes = axis_mismatch(f, s); !axes.empty()) return axes;
  if (std::string design = design_mismatch(f, s); !design.empty()) return design;
  // The scenario outputs its config gives it (an adapting human's state exactly when some cell has one).
  std::vector<OutputColumn> file_outputs = f.outputs, study_outputs = study_output_columns(s);
  for (std::vector<OutputColumn>* list : {&file_outputs, &study_outputs})
    for (OutputColumn& c : *list) c.units = c.long_name = "";  // descriptions may be reworded between versions
  if (file_outputs != study_outputs)
    return differs("the scenario outputs", outputs_text(file_outputs), outputs_text(study_outputs));
  return "";
}

void check_matches_study(const ResultFile& file, const Study& study) {
  const std::string problem = study_mismatch(file, study);
  if (problem.empty()) return;
  const std::string kind = study.cells.empty() ? "no cells" : std::string(to_string(study.cells.front().scenario));
  throw FormatError(file.path + ": the file does not match its own config_toml (study '" + study.name + "', scenario " +
                    kind + "): " + problem);
}

}  // namespace hmco::results
