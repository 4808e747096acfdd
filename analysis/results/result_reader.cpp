#include "analysis/results/result_reader.hpp"

#include <algorithm>
#include <sstream>

#include <cmath>

#include <limits>
#include <tuple>
#include <type_traits>

#include "analysis/results/h5_io.hpp"
#include "analysis/results/record_check.hpp"
#include "analysis/results/reserved_names.hpp"
#include "analysis/results/result_file.hpp"
#include "analysis/results/run_columns.hpp"
#include "analysis/results/run_journal.hpp"
#include "analysis/results/schema.hpp"
#include "analysis/results/variable_attributes.hpp"
#include "engine/limits.hpp"
#include "engine/scenarios/registry.hpp"

namespace hmco::results {

namespace {

class Reader {
 public:
  Reader(hid_t file, const std::string& path, ResultFile& out) : file_(file), path_(path), out_(out) {}
  void read_attributes();
  void read_dimensions();
  void read_static_variables();
  void read_outputs();
  void read_design();
  void read_precision();  // before the run dimension is checked: it says how runs split into cells
  void check_run_variables() const;
  void check_scales() const;
  // Runs [first, first + count) of every per-run variable `options` wants (all runs by default).
  void read_run_variables(const ReadOptions& options, std::int64_t first = 0, std::int64_t count = -1);
  void check_runs(const ReadOptions& options) const;  // the runs read last
  void check_pending(std::int64_t run, std::size_t i, const RecordShape& shape) const;
  RecordShape shape() const { return shape_of(out_); }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw FormatError(path_ + ": " + what); }
  std::string where(std::string_view object) const { return path_ + ": " + std::string(object); }
  std::string text(const char* name) const { return read_string_attribute(file_, name, path_); }
  std::int64_t length(Dim d) const;
  std::int64_t extent(Dim d) const;  // the length read (episode 0 without its dimension)
  H5Handle variable(std::string_view h5_name, std::string_view name, const std::vector<hsize_t>& shape,
                    const Element* element = nullptr) const;
  template <class T>
  void read_run_variable(RunVar id, std::vector<T>& out);

  hid_t file_;
  std::string path_;
  ResultFile& out_;
  std::int64_t first_ = 0, count_ = 0;  // the runs the per-run arrays of out_ hold
};

void Reader::read_attributes() {
  const hid_t f = file_;
  out_.conventions = text(attr::kConventions);
  out_.meta.version = text(attr::kVersion);
  out_.meta.git_commit = text(attr::kGitCommit);
  out_.meta.command_line = text(attr::kCommandLine);
  out_.meta.rng = text(attr::kRng);
  out_.meta.threads = read_attribute<std::int32_t>(f, attr::kThreads, path_);
  out_.meta.lanes = read_attribute<std::int32_t>(f, attr::kLanes, path_);
  out_.meta.wall_seconds = read_attribute<double>(f, attr::kWallSeconds, path_);
  out_.meta.env_steps = read_attribute<std::int64_t>(f, attr::kEnvSteps, path_);
  out_.study_name = text(attr::kStudyName);
  out_.config_toml = text(attr::kConfigToml);
  out_.streams = text(attr::kStreams);
  out_.created_utc = text(attr::kCreatedUtc);
  out_.seed = read_attribute<std::uint64_t>(f, attr::kSeed, path_);
  out_.replicates = read_attribute<std::int32_t>(f, attr::kReplicates, path_);
  out_.cells_correlated = read_attribute<std::int32_t>(f, attr::kCellsCorrelated, path_) != 0;
  for (const auto& [name, value] : {std::pair{attr::kConfigToml, &out_.config_toml},
                                    std::pair{attr::kCommandLine, &out_.meta.command_line}})
    if (value->size() > static_cast<std::size_t>(limits::kMaxTextBytes))
      fail(std::string("root attribute '") + name + "' has " + std::to_string(value->size()) +
           " bytes, allowed at most " + std::to_string(limits::kMaxTextBytes));
}

std::int64_t Reader::length(Dim d) const { return dimension_length(file_, d, path_); }

std::int64_t Reader::extent(Dim d) const {
  switch (d) {
    case Dim::kRun: return out_.runs;
    case Dim::kUpdate: return out_.updates;
    case Dim::kParam: return out_.params;
    case Dim::kCell: return out_.cells;
    case Dim::kAgent: return out_.agents;
    case Dim::kEpisode: return out_.episodes;
  }
  return 0;
}

// Every dimension a 1-D integer dimension scale holding 0..n-1 (FORMAT.md), read in blocks; after
// the memory check, as the scales are as long as the dimensions.
void Reader::check_scales() const {
  constexpr hsize_t kBlock = hsize_t{1} << 16;
  std::vector<std::int64_t> values;
  for (int i = 0; i < kNumDims; ++i) {
    const Dim d = static_cast<Dim>(i);
    const std::string name(dim_name(d));
    if (d == Dim::kEpisode && out_.episodes == 0) continue;
    const H5Handle ds = open_dataset(file_, name, path_);
    // The CLASS attribute H5DSset_scale writes, read with this reader's own checks: libhdf5's
    // H5DSis_scale leaves the attribute and its type open when CLASS is not a string (found by
    // fuzz_result_values), and a reader must not leak on a hostile file.
    if (!has_attribute(ds.get(), "CLASS", where(name)) ||
        attribute_kind(ds.get(), "CLASS", where(name)).type_class != H5T_STRING ||
        read_string_attribute(ds.get(), "CLASS", where(name)) != "DIMENSION_SCALE")
      fail("'" + name + "' is not a dimension scale");
    H5Handle type(check_id(H5Dget_type(ds.get()), where(name), "H5Dget_type"));
    if (H5Tget_class(type.get()) != H5T_INTEGER) fail("dimension '" + name + "' does not hold integers, expected int64");
    const hsize_t n = static_cast<hsize_t>(extent(d));
    for (hsize_t lo = 0; lo < n; lo += kBlock) {
      const hsize_t count = std::min(kBlock, n - lo);
      values.resize(count);
      read_hyperslab(ds.get(), H5T_NATIVE_INT64, {lo}, {count}, values.data(), where(name));
      for (hsize_t k = 0; k < count; ++k)
        if (values[k] != static_cast<std::int64_t>(lo + k))
          fail("dimension '" + name + "' holds " + std::to_string(values[k]) + " at index " + std::to_string(lo + k) +
               ", expected 0.." + std::to_string(n - 1));
    }
  }
}

// Every per-run variable of the schema present with its shape, element type and attributes
// (variable_attributes.hpp), whether or not this read loads it; episode_return exactly with its dimension.
void Reader::check_run_variables() const {
  for (const RunVariable& v : kRunVariables) {
    if (v.id == RunVar::kEpisodeReturn && out_.episodes == 0) {
      if (has_link(file_, std::string(v.h5_name), path_))
        fail("variable 'episode_return' exists but dimension 'episode' does not");
      continue;
    }
    std::vector<hsize_t> shape;
    for (int i = 0; i < v.rank; ++i) shape.push_back(static_cast<hsize_t>(extent(v.dims[static_cast<std::size_t>(i)])));
    const H5Handle ds = variable(v.h5_name, v.name, shape, &v.element);
    check_plain_attributes(ds.get(), path_, std::string(v.name), fill_of(v));
    check_units(ds.get(), path_, v);
    if (v.id == RunVar::kStatus) check_status_flags(ds.get(), path_);
  }
}

void Reader::read_dimensions() {
  out_.runs = length(Dim::kRun);
  out_.updates = length(Dim::kUpdate);
  out_.params = length(Dim::kParam);
  out_.cells = length(Dim::kCell);
  out_.agents = length(Dim::kAgent);
  out_.episodes = length(Dim::kEpisode);
  if (out_.replicates < 1) fail("root attribute 'replicates' = " + std::to_string(out_.replicates) + ", must be >= 1");
  if (out_.cells >= 1 && out_.cells <= limits::kMaxCells && has_attribute(file_, attr::kPrecisionMetric, path_)) {
    read_precision();
  } else if (out_.cells < 1 || out_.runs != out_.cells * out_.replicates)
    fail("dimension run = " + std::to_string(out_.runs) + " is not cell (" + std::to_string(out_.cells) +
         ") x replicates (" + std::to_string(out_.replicates) + ")");
  if (out_.updates < 1 || out_.params < 1 || out_.agents < 1)
    fail("dimensions update, param and agent must not be empty");
  // Within the study limits (engine/limits.hpp), as the writer keeps every file it writes.
  if (const std::string problem = shape_problem(shape()); !problem.empty())
    fail("beyond the study limits: " + problem);
  if (out_.study_name.size() > static_cast<std::size_t>(limits::kMaxNameLength))
    fail("root attribute 'study_name' has " + std::to_string(out_.study_name.size()) + " bytes, allowed at most " +
         std::to_string(limits::kMaxNameLength));
}

// The rule and the cells' outcome of a precision file (FORMAT.md §4.4), each value within what the
// rule can give: runs 0..max_replicates per cell adding up to `run`; a cell stopped at max_replicates
// has them all, one whose precision was met a whole number of batches (or max_replicates).
void Reader::read_precision() {
  FilePrecision p;
  p.metric = text(attr::kPrecisionMetric);
  PrecisionMetric metric{};
  if (!parse(p.metric, &metric))
    fail("root attribute 'precision_metric' = \"" + p.metric + "\": allowed " + choices_text<PrecisionMetric>());
  p.half_width = read_attribute<double>(file_, attr::kPrecisionHalfWidth, path_);
  p.confidence = read_attribute<double>(file_, attr::kPrecisionConfidence, path_);
  p.max_replicates = read_attribute<std::int64_t>(file_, attr::kPrecisionMaxReplicates, path_);
  p.batch = read_attribute<std::int64_t>(file_, attr::kPrecisionBatch, path_);
  if (!(p.half_width > 0 && p.half_width <= 0.5))
    fail("root attribute 'precision_half_width' = " + std::to_string(p.half_width) + ", allowed (0, 0.5]");
  if (p.confidence != kPrecisionConfidence)
    fail("root attribute 'precision_confidence' = " + std::to_string(p.confidence) + ", must be " +
         std::to_string(kPrecisionConfidence));
  if (p.max_replicates != out_.replicates)
    fail("root attribute 'precision_max_replicates' = " + std::to_string(p.max_replicates) +
         " differs from 'replicates' = " + std::to_string(out_.replicates) + " (the stride of the run indices)");
  if (p.batch < 1 || p.batch > p.max_replicates)
    fail("root attribute 'precision_batch' = " + std::to_string(p.batch) + ", allowed [1, " +
         std::to_string(p.max_replicates) + "]");
  const std::size_t cells = static_cast<std::size_t>(out_.cells);
  const auto cell_variable = [&]<class T>(std::string_view name, Element element, std::vector<T>& values) {
    const H5Handle ds = variable(name, name, {static_cast<hsize_t>(cells)}, &element);
    check_plain_attributes(ds.get(), path_, std::string(name), Fill::kNone);
    if (name == kStopReason)
      check_flags(ds.get(), path_, std::string(name),
                  std::vector<std::int64_t>(kStopReasonValues.begin(), kStopReasonValues.end()),
                  std::string(kStopReasonMeanings));
    values.resize(cells);
    read_all(ds.get(), native_type<T>(), values.data(), cells, where(name));
  };
  std::vector<std::int32_t> replicates;
  std::vector<std::int8_t> stop;
  cell_variable(kCellReplicates, Element::kInt32, replicates);
  cell_variable(kStopReason, Element::kInt8, stop);
  cell_variable(kPrecisionEstimate, Element::kFloat64, p.cells.estimate);
  cell_variable(kPrecisionCiHalfWidth, Element::kFloat64, p.cells.half_width);
  std::int64_t runs = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    const std::int64_t n = replicates[c];
    const std::string who = "cell " + std::to_string(c) + ": ";
    if (n < 0 || n > p.max_replicates)
      fail(who + "cell_replicates = " + std::to_string(n) + ", allowed [0, " + std::to_string(p.max_replicates) + "]");
    const auto reason = static_cast<StopReason>(stop[c]);
    const bool fits = reason == StopReason::kNone         ? n == 0
                      : reason == StopReason::kMaxReplicates ? n == p.max_replicates
                      : reason == StopReason::kPrecisionMet  ? n >= 1 && (n % p.batch == 0 || n == p.max_replicates)
                                                             : false;
    if (!fits)
      fail(who + "stop_reason = " + std::to_string(stop[c]) + " with cell_replicates = " + std::to_string(n) +
           " (none: 0 runs; max_replicates: " + std::to_string(p.max_replicates) +
           "; precision_met: whole batches of " + std::to_string(p.batch) + " or max_replicates)");
    p.cells.replicates.push_back(n);
    p.cells.stop.push_back(reason);
    runs += n;
  }
  if (runs != out_.runs)
    fail("dimension run = " + std::to_string(out_.runs) + " is not the sum of cell_replicates (" +
         std::to_string(runs) + ")");
  out_.precision = std::move(p);
}

static std::string shape_text(const std::vector<hsize_t>& shape) {
  std::ostringstream s;
  s << '(';
  for (std::size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  s << ')';
  return s.str();
}

H5Handle Reader::variable(std::string_view h5_name, std::string_view name, const std::vector<hsize_t>& shape,
                          const Element* element) const {
  const std::string key(h5_name);
  if (!has_link(file_, key, path_)) fail("variable '" + std::string(name) + "' missing");
  H5Handle ds = open_dataset(file_, key, path_);
  const std::vector<hsize_t> actual = dataset_shape(ds.get(), where(name));
  if (actual != shape)
    fail("variable '" + std::string(name) + "' has shape " + shape_text(actual) + ", expected " + shape_text(shape));
  if (element != nullptr && !element_type_is(ds.get(), *element, where(name)))
    fail("variable '" + std::string(name) + "' has the wrong element type (the schema says " +
         (*element == Element::kFloat64 ? "float64" : *element == Element::kInt8 ? "int8"
          : *element == Element::kInt32 ? "int32" : "int64") + ")");
  return ds;
}

void Reader::read_static_variables() {
  const auto strings = [&](std::string_view name, std::int64_t n) {
    const H5Handle ds = variable(name, name, {static_cast<hsize_t>(n)});
    check_plain_attributes(ds.get(), path_, std::string(name), Fill::kNone);
    return read_strings(ds.get(), where(name));
  };
  out_.param_names = strings(kParamName, out_.params);
  out_.param_units = strings(kParamUnits, out_.params);
  out_.agent_names = strings(kAgentName, out_.agents);
  for (const std::string& a : out_.agent_names)
    if (a.size() > static_cast<std::size_t>(limits::kMaxNameLength))
      fail("variable 'agent_name' holds a name of " + std::to_string(a.size()) + " bytes, allowed at most " +
           std::to_string(limits::kMaxNameLength));
  std::istringstream names(text(attr::kSweepAxes));
  for (std::string name; names >> name;) {
    if (out_.axes.size() == static_cast<std::size_t>(limits::kMaxSweepAxes))
      fail("root attribute 'sweep_axes' names more than " + std::to_string(limits::kMaxSweepAxes) +
           " axes, allowed at most " + std::to_string(limits::kMaxSweepAxes));
    if (is_reserved_name(name)) fail("sweep axis '" + name + "' uses a name the schema reserves");
    const H5Handle ds = variable(name, name, {static_cast<hsize_t>(out_.cells)});
    check_plain_attributes(ds.get(), path_, name, Fill::kNone);
    CellCoordinate axis;
    axis.variable = name;
    axis.config_key = read_string_attribute(ds.get(), kConfigKeyAttribute.data(), where(name));
    H5Handle type(check_id(H5Dget_type(ds.get()), where(name), "H5Dget_type"));
    axis.numeric = H5Tget_class(type.get()) != H5T_STRING;
    if (axis.numeric) {
      axis.numbers.resize(static_cast<std::size_t>(out_.cells));
      if (!element_type_is(ds.get(), Element::kFloat64, where(name))) fail("sweep axis '" + name + "' is not float64");
      read_all(ds.get(), H5T_NATIVE_DOUBLE, axis.numbers.data(), axis.numbers.size(), where(name));
      for (double v : axis.numbers)
        if (!std::isfinite(v)) fail("sweep axis '" + name + "' holds a non-finite value (a study never has one)");
    } else {
      axis.labels = read_strings(ds.get(), where(name));
    }
    out_.axes.push_back(std::move(axis));
  }
  read_design();
}

void Reader::read_design() {
  const std::string point_name(kDesignPoint);
  const bool point = has_link(file_, point_name, path_);
  if (!has_attribute(file_, attr::kDesignMethod, path_)) {
    if (point) fail("variable 'design_point' without root attribute 'design_method'");
    return;
  }
  FileDesign d;
  d.method = text(attr::kDesignMethod);
  d.factors = text(attr::kDesignFactors);
  d.samples = read_attribute<std::int64_t>(file_, attr::kDesignSamples, path_);
  d.seed = read_attribute<std::uint64_t>(file_, attr::kDesignSeed, path_);
  d.scramble = read_attribute<std::int32_t>(file_, attr::kDesignScramble, path_) != 0;
  if (has_attribute(file_, attr::kDesignLevels, path_))
    d.levels = read_attribute<std::int32_t>(file_, attr::kDesignLevels, path_);
  const Element int32 = Element::kInt32;
  const H5Handle ds = variable(point_name, point_name, {static_cast<hsize_t>(out_.cells)}, &int32);
  d.point.resize(static_cast<std::size_t>(out_.cells));
  read_all(ds.get(), H5T_NATIVE_INT32, d.point.data(), d.point.size(), where(point_name));
  out_.design = std::move(d);
}

// The scenario outputs the file describes (schema 3: root attribute scenario_outputs), or, in a
// schema-2 file, the variables that held some registered scenario's outputs then (their schema-2
// names; adopt_schema2_outputs names them). Each is a float64 (run) or (run, update) variable.
void Reader::read_outputs() {
  std::vector<std::string> names;
  if (out_.schema_version >= 3) {
    std::istringstream list(text(attr::kScenarioOutputs));
    for (std::string name; list >> name;) {
      if (names.size() == kMaxOutputs)
        fail(std::string("root attribute '") + attr::kScenarioOutputs + "' names more than " +
             std::to_string(kMaxOutputs) + " outputs");
      names.push_back(name);
    }
  } else {
    // A schema-2 file held the outputs every cell has (zeta) whatever its scenario.
    for (const ScenarioRegistration& reg : scenarios())
      for (const RunOutput& o : reg.outputs)
        if (!o.schema2_name.empty() && o.present == nullptr && !has_link(file_, std::string(o.schema2_name), path_))
          fail("hmco schema v2 file lacks required variable(s): " + std::string(o.schema2_name));
    for (const ScenarioRegistration& reg : scenarios())
      for (const RunOutput& o : reg.outputs)
        if (!o.schema2_name.empty() && std::find(names.begin(), names.end(), o.schema2_name) == names.end() &&
            has_link(file_, std::string(o.schema2_name), path_))
          names.emplace_back(o.schema2_name);
  }
  for (const std::string& name : names) {
    if (name.size() > static_cast<std::size_t>(limits::kMaxNameLength))
      fail("scenario output name of " + std::to_string(name.size()) + " bytes, allowed at most " +
           std::to_string(limits::kMaxNameLength));
    if (is_reserved_name(name)) fail("scenario output '" + name + "' uses a name the schema reserves");
    for (const std::string& other : out_.output_datasets)
      if (other == name) fail("scenario output '" + name + "' is listed twice");
    for (const CellCoordinate& axis : out_.axes)
      if (axis.variable == name) fail("scenario output '" + name + "' is also a sweep axis");
    if (!has_link(file_, name, path_)) fail("variable '" + name + "' (a scenario output) missing");
    const H5Handle ds = open_dataset(file_, name, path_);
    const std::vector<hsize_t> shape = dataset_shape(ds.get(), where(name));
    const bool per_run = shape == std::vector<hsize_t>{static_cast<hsize_t>(out_.runs)};
    const bool per_update =
        shape == std::vector<hsize_t>{static_cast<hsize_t>(out_.runs), static_cast<hsize_t>(out_.updates)};
    if (!per_run && !per_update)
      fail("scenario output '" + name + "' has shape " + shape_text(shape) + ", expected (run) or (run, update)");
    if (!element_type_is(ds.get(), Element::kFloat64, where(name)))
      fail("scenario output '" + name + "' is not float64");
    check_plain_attributes(ds.get(), path_, name, Fill::kNaN);
    OutputColumn c;
    c.name = name;
    c.per_update = per_update;
    if (has_attribute(ds.get(), "units", where(name))) c.units = read_string_attribute(ds.get(), "units", where(name));
    if (has_attribute(ds.get(), "long_name", where(name)))
      c.long_name = read_string_attribute(ds.get(), "long_name", where(name));
    for (const std::string* t : {&c.units, &c.long_name})
      if (t->size() > static_cast<std::size_t>(limits::kMaxTextBytes))
        fail("scenario output '" + name + "' has an attribute of " + std::to_string(t->size()) + " bytes");
    out_.outputs.push_back(std::move(c));
    out_.output_datasets.push_back(name);
  }
}

template <class T>
void Reader::read_run_variable(RunVar id, std::vector<T>& out) {
  const RunVariable& v = run_variable(id);
  std::vector<hsize_t> shape;
  std::size_t size = static_cast<std::size_t>(count_);
  for (int i = 0; i < v.rank; ++i) {
    const Dim d = v.dims[static_cast<std::size_t>(i)];
    const std::int64_t n = d == Dim::kRun ? out_.runs : d == Dim::kUpdate ? out_.updates
                         : d == Dim::kParam ? out_.params : d == Dim::kAgent ? out_.agents
                         : d == Dim::kCell ? out_.cells : out_.episodes;
    shape.push_back(static_cast<hsize_t>(n));
    if (i > 0) size *= static_cast<std::size_t>(n);
  }
  const H5Handle ds = variable(v.h5_name, v.name, shape, &v.element);
  out.resize(size);
  std::vector<hsize_t> start(shape.size(), 0), count = shape;
  start[0] = static_cast<hsize_t>(first_);
  count[0] = static_cast<hsize_t>(count_);
  read_hyperslab(ds.get(), native_type<T>(), start, count, out.data(), where(v.name));
}

void Reader::read_run_variables(const ReadOptions& options, std::int64_t first, std::int64_t count) {
  first_ = first;
  count_ = count < 0 ? out_.runs - first : count;
  const auto wanted = [&](RunVar id) {
    return is_episodes(id) ? options.episodes && out_.episodes > 0 : !is_trace(id) || options.traces;
  };
  const auto scalar = [&](const auto& c) { read_run_variable(c.id, out_.*c.file); };
  const auto row = [&](const auto& c) {
    if (wanted(c.id)) read_run_variable(c.id, out_.*c.file);
  };
  for_each_run_column(scalar, row);
  out_.output_values.assign(out_.outputs.size(), {});
  for (std::size_t o = 0; o < out_.outputs.size(); ++o) {
    const OutputColumn& c = out_.outputs[o];
    if (c.per_update && !options.traces) continue;
    std::vector<hsize_t> shape{static_cast<hsize_t>(out_.runs)};
    if (c.per_update) shape.push_back(static_cast<hsize_t>(out_.updates));
    const Element f64 = Element::kFloat64;
    const H5Handle ds = variable(out_.output_datasets[o], c.name, shape, &f64);
    out_.output_values[o].resize(static_cast<std::size_t>(count_) * (c.per_update ? out_.updates : 1));
    std::vector<hsize_t> start(shape.size(), 0), rows = shape;
    start[0] = static_cast<hsize_t>(first_);
    rows[0] = static_cast<hsize_t>(count_);
    read_hyperslab(ds.get(), H5T_NATIVE_DOUBLE, start, rows, out_.output_values[o].data(), where(c.name));
  }
  for (const Status s : out_.status) {
    const int code = static_cast<int>(s);
    if (code < -1 || code > 3) fail("variable 'status' holds " + std::to_string(code) + ", outside the flag values -1..3");
  }
}

// A pending run (status -1, a shard file's runs of other shards) holds its finished values or the fill
// value -1 in its indices and counts.
void Reader::check_pending(std::int64_t run, std::size_t i, const RecordShape& shape) const {
  const std::string at = " at pending run " + std::to_string(run);
  const auto [cell, replicate] = shape.cell_replicate(run);
  const bool ragged = !shape.cell_first.empty();
  for (const auto& [name, value, expected, rule] :
       {std::tuple{"cell", out_.cell[i], cell, ragged ? "its cell by cell_replicates" : "run // replicates"},
        std::tuple{"replicate", out_.replicate[i], replicate, ragged ? "its replicate by cell_replicates" : "run % replicates"}})
    if (value != expected && value != -1)
      fail(std::string("variable '") + name + "' is " + std::to_string(value) + at + ": neither -1 (not written) nor " +
           rule);
  if (out_.n_updates[i] < -1 || out_.n_updates[i] > out_.updates - 1)
    fail("variable 'n_updates' is " + std::to_string(out_.n_updates[i]) + at + ", outside -1.." +
         std::to_string(out_.updates - 1));
  for (const auto& [name, value] : {std::pair{"n_episodes", out_.n_episodes[i]}, std::pair{"n_steps", out_.n_steps[i]},
                                    std::pair{"n_skipped_loops", std::int64_t{out_.n_skipped_loops[i]}}})
    if (value < -1) fail(std::string("variable '") + name + "' is " + std::to_string(value) + at + ", below the fill value -1");
}

// Every finished run must be a record the engine could have produced (record_check.hpp), so that no
// index, count or trace row read from the file can lead a consumer astray.
void Reader::check_runs(const ReadOptions& options) const {
  const RecordShape shape = this->shape();
  RunRecord r;  // one for all runs: its vectors keep their capacity
  for (std::int64_t run = first_; run < first_ + count_; ++run) {
    const std::size_t i = static_cast<std::size_t>(run - first_);
    if (out_.status[i] == Status::kPending) {
      check_pending(run, i, shape);
      continue;
    }
    r.spec = {};
    r.spec.run = run;
    const auto scalar = [&](const auto& c) { c.field(r) = (out_.*c.file)[i]; };
    const auto row = [&](const auto& c) {
      const auto& all = out_.*c.file;
      if (all.empty()) {  // not read (traces or episodes skipped)
        c.field(r).clear();
        return;
      }
      const std::size_t width = all.size() / static_cast<std::size_t>(count_);
      c.field(r).assign(all.begin() + static_cast<std::ptrdiff_t>(i * width),
                        all.begin() + static_cast<std::ptrdiff_t>((i + 1) * width));
    };
    for_each_run_column(scalar, row);
    r.outputs.resize(out_.outputs.size());
    for (std::size_t o = 0; o < out_.outputs.size(); ++o) {
      const std::vector<double>& all = out_.output_values[o];
      r.outputs[o].clear();
      if (all.empty()) continue;  // not read (traces skipped): nothing to check
      const std::size_t width = all.size() / static_cast<std::size_t>(count_);
      r.outputs[o].assign(all.begin() + static_cast<std::ptrdiff_t>(i * width),
                          all.begin() + static_cast<std::ptrdiff_t>((i + 1) * width));
    }
    if (options.traces) {
      r.rows = static_cast<int>(out_.updates);
    } else {
      // Without traces only what was read can be checked: θ_final as a one-row trace.
      if (r.n_updates < 0 || r.n_updates >= out_.updates)
        fail("run " + std::to_string(run) + ": n_updates = " + std::to_string(r.n_updates) + " outside [0, " +
             std::to_string(out_.updates - 1) + "]");
      r.rows = 1;
      r.n_updates = 0;
      r.theta = r.theta_final;
    }
    const std::string problem = record_problem(r, shape);
    if (!problem.empty()) fail(problem);
  }
}

}  // namespace

void read_file_structure(hid_t file, const std::string& path, ResultFile& out) {
  Reader reader(file, path, out);
  out.schema_version = static_cast<int>(read_attribute<std::int64_t>(file, attr::kSchemaVersion, path));  // checked
  reader.read_attributes();
  reader.read_dimensions();
  reader.read_static_variables();
  reader.check_run_variables();
  reader.read_outputs();
}

RecordShape shape_of(const ResultFile& f) {
  RecordShape shape;
  shape.runs = f.runs;
  shape.replicates = f.replicates;
  shape.updates = f.updates;
  shape.params = f.params;
  shape.agents = f.agents;
  shape.episodes = f.episodes;
  shape.outputs = f.outputs;
  if (f.precision) shape.cell_first = f.precision->cells.first_runs();
  return shape;
}

std::int64_t read_bytes(const RecordShape& s, const ReadOptions& options) {
  const auto length = [&](Dim d) -> std::int64_t {
    switch (d) {
      case Dim::kRun: return s.runs;
      case Dim::kUpdate: return s.updates;
      case Dim::kParam: return s.params;
      case Dim::kCell: return s.cells();
      case Dim::kAgent: return s.agents;
      case Dim::kEpisode: return s.episodes;
    }
    return 0;
  };
  const auto element = [](Element e) -> std::int64_t {
    return e == Element::kInt8 ? 1 : e == Element::kInt32 ? 4 : 8;
  };
  std::int64_t total = 0;
  const auto add_variable = [&](const RunVariable& v) {
    if (is_episodes(v.id) ? !options.episodes || s.episodes == 0 : is_trace(v.id) && !options.traces) return;
    std::int64_t bytes = element(v.element);
    for (int i = 0; i < v.rank; ++i)
      if (__builtin_mul_overflow(bytes, std::max<std::int64_t>(length(v.dims[static_cast<std::size_t>(i)]), 0), &bytes))
        bytes = INT64_MAX;
    if (__builtin_add_overflow(total, bytes, &total)) total = INT64_MAX;
  };
  for (const RunVariable& v : kRunVariables) add_variable(v);
  for (const OutputColumn& c : s.outputs) {
    if (c.per_update && !options.traces) continue;
    std::int64_t bytes = 8;
    if (__builtin_mul_overflow(bytes, std::max<std::int64_t>(s.runs, 0), &bytes)) bytes = INT64_MAX;
    if (c.per_update && __builtin_mul_overflow(bytes, std::max<std::int64_t>(s.updates, 0), &bytes)) bytes = INT64_MAX;
    if (__builtin_add_overflow(total, bytes, &total)) total = INT64_MAX;
  }
  return total;
}

// Runs `read` on a quiet HDF5 error stack; a mistyped attribute or variable (a string where a number
// belongs, ...) that surfaces as another runtime_error is a format problem too.
template <class Read>
ResultFile reading(const std::string& path, Read&& read) {
  const QuietHdf5Errors quiet;
  ResultFile out;
  out.path = path;
  try {
    read(out);
  } catch (const FormatError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
  return out;
}

ResultFile read_results(const std::string& path, const ReadOptions& options) {
  return reading(path, [&](ResultFile& into) {
    const H5Handle file = open_result_file(path, options.verify_checksum);
    read_file_structure(file.get(), path, into);
    if (options.max_bytes >= 0) {  // before the per-run arrays are allocated
      const std::int64_t need = read_bytes(shape_of(into), options);
      if (need > options.max_bytes)
        throw TooLargeError(path + ": holding its " + std::to_string(into.runs) + " runs in memory needs " +
                            std::to_string(need) + " bytes, " + std::to_string(options.max_bytes) + " available");
    }
    Reader reader(file.get(), path, into);
    reader.check_scales();
    reader.read_run_variables(options);
    reader.check_runs(options);
  });
}

ResultFile check_results(const std::string& path, const ReadOptions& options) {
  constexpr std::int64_t kBlockBytes = std::int64_t{8} << 20;  // of runs read and checked at a time
  ResultFile out = reading(path, [&](ResultFile& into) {
    const H5Handle file = open_result_file(path, options.verify_checksum);
    read_file_structure(file.get(), path, into);
    Reader reader(file.get(), path, into);
    reader.check_scales();
    RecordShape one = shape_of(into);  // the bytes of one run
    one.runs = one.replicates = 1;
    one.cell_first.clear();
    const std::int64_t block = std::max<std::int64_t>(1, kBlockBytes / std::max<std::int64_t>(1, read_bytes(one, options)));
    for (std::int64_t first = 0; options.runs && first < into.runs; first += block) {
      reader.read_run_variables(options, first, std::min(block, into.runs - first));
      reader.check_runs(options);
    }
  });
  const auto clear = [&](const auto& c) { (out.*c.file) = {}; };
  for_each_run_column(clear, clear);
  out.output_values.clear();
  return out;
}

}  // namespace hmco::results
