#include "analysis/results/result_layout.hpp"

#include <hdf5_hl.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "analysis/results/fault_injection.hpp"
#include "analysis/results/file_checksum.hpp"
#include "analysis/results/h5_io.hpp"
#include "analysis/results/record_check.hpp"
#include "analysis/results/reserved_names.hpp"
#include "analysis/results/run_columns.hpp"
#include "analysis/results/study_match.hpp"
#include "analysis/results/variable_attributes.hpp"
#include "engine/limits.hpp"

namespace hmco::results {
namespace {

constexpr hsize_t kScaleWriteBlock = hsize_t{1} << 16;  // dimension scales are written in pieces

hid_t file_type(Element e) {
  switch (e) {
    case Element::kInt8: return H5T_STD_I8LE;
    case Element::kInt32: return H5T_STD_I32LE;
    case Element::kInt64: return H5T_STD_I64LE;
    case Element::kFloat64: return H5T_IEEE_F64LE;
  }
  return H5T_IEEE_F64LE;
}

template <class T>
T fill_value() {
  if constexpr (std::is_floating_point_v<T>) return std::numeric_limits<T>::quiet_NaN();
  else return T{-1};
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

// Everything the layout relies on: one parameter layout for all cells, storable axis names, a
// cell_index that fits the axes, every length and text within the study limits (engine/limits.hpp)
// that every reader checks. Checked before anything is created.
void check_storable(const std::string& path, const Study& s, const RunMetadata& meta, const PrecisionCells* precision) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("ResultWriter(" + path + "): study '" + s.name + "': " + what);
  };
  if (s.cells.empty()) fail("has no cells");
  if (s.precise() != (precision != nullptr))
    fail(s.precise() ? "a precision study's file needs its cells' runs" : "cells' runs given for a fixed study");
  if (precision) {
    const std::size_t c = s.cells.size();
    if (precision->replicates.size() != c || precision->stop.size() != c || precision->estimate.size() != c ||
        precision->half_width.size() != c)
      fail("the precision outcome does not have one entry per cell");
    if (const std::string problem = shape_problem(file_shape(s, precision)); !problem.empty())
      fail("beyond the study limits: " + problem);
  }
  if (s.replicates < 1) fail("replicates = " + std::to_string(s.replicates) + ", need >= 1");
  if (s.num_params() < 1) fail("has no learned parameters");
  if (s.num_agents() < 1) fail("has no agents");
  if (static_cast<int>(s.param_names().size()) != s.num_params() ||
      static_cast<int>(s.param_units().size()) != s.num_params())
    fail("param_names/param_units do not match the " + std::to_string(s.num_params()) + " parameters");
  for (const CellOptions& c : s.cells)
    if (total_params(c) != s.num_params() || static_cast<int>(c.agents.size()) != s.num_agents())
      fail("cells differ in their parameter layout");
  if (const std::string problem = shape_problem(record_shape(s)); !problem.empty())
    fail("beyond the study limits: " + problem);
  if (s.axes.size() > static_cast<std::size_t>(limits::kMaxSweepAxes))
    fail(std::to_string(s.axes.size()) + " sweep axes, allowed at most " + std::to_string(limits::kMaxSweepAxes));
  const auto name_ok = [](const std::string& name) {
    return name.size() <= static_cast<std::size_t>(limits::kMaxNameLength);
  };
  if (!name_ok(s.name)) fail("the study name has " + std::to_string(s.name.size()) + " bytes, allowed at most " +
                             std::to_string(limits::kMaxNameLength));
  for (const std::string& a : s.agent_names())
    if (!name_ok(a)) fail("an agent name has " + std::to_string(a.size()) + " bytes, allowed at most " +
                          std::to_string(limits::kMaxNameLength));
  for (const std::string* text : {&s.resolved_toml, &meta.command_line, &meta.version, &meta.git_commit, &meta.shard})
    if (text->size() > static_cast<std::size_t>(limits::kMaxTextBytes))
      fail("a stored text (config or command line) has " + std::to_string(text->size()) + " bytes, allowed at most " +
           std::to_string(limits::kMaxTextBytes));
  // The scenario's outputs become root variables: storable names that clash with nothing.
  const std::vector<OutputColumn> outputs = study_output_columns(s);
  if (outputs.size() > kMaxOutputs)
    fail(std::to_string(outputs.size()) + " scenario outputs, allowed at most " + std::to_string(kMaxOutputs));
  for (const OutputColumn& c : outputs) {
    if (!name_ok(c.name) || c.name.find('/') != std::string::npos || c.name.find(' ') != std::string::npos ||
        is_reserved_name(c.name))
      fail("scenario output '" + c.name + "' cannot be stored (longer than " + std::to_string(limits::kMaxNameLength) +
           " bytes, has '/' or ' ', or is a name the file reserves: analysis/results/reserved_names.hpp)");
    for (const SweepAxis& a : s.axes)
      if (a.variable == c.name) fail("sweep axis '" + a.key + "' and a scenario output are both stored as '" + c.name + "'");
  }
  if (s.design && (s.design->points < 1 || s.design->first_factor >= s.axes.size() ||
                   static_cast<std::int64_t>(s.cells.size()) % s.design->points != 0))
    fail("its design does not fit its cells (points per sweep cell, factors after the sweep axes)");
  if (s.axes.empty()) return;
  if (s.cell_index.size() != s.cells.size()) fail("cell_index does not have one entry per cell");
  for (std::size_t i = 0; i < s.axes.size(); ++i) {
    const SweepAxis& a = s.axes[i];
    if (a.variable.empty() || a.variable.find('/') != std::string::npos || is_reserved_name(a.variable))
      fail("sweep axis '" + a.key + "' cannot be stored as variable '" + a.variable + "' (empty, has '/' or is reserved)");
    for (std::size_t j = 0; j < i; ++j)
      if (s.axes[j].variable == a.variable) fail("two sweep axes are both stored as '" + a.variable + "'");
    const std::size_t values = a.numeric ? a.numbers.size() : a.labels.size();
    for (const std::vector<int>& index : s.cell_index)
      if (index.size() != s.axes.size() || index[i] < 0 || static_cast<std::size_t>(index[i]) >= values)
        fail("cell_index out of range for sweep axis '" + a.key + "'");
  }
}

}  // namespace

ResultLayout::ResultLayout(const std::string& path, const Study& study, const RunMetadata& meta,
                           const PrecisionCells* precision, FileId* created)
    : path_(path) {
  check_storable(path, study, meta, precision);
  const RecordShape shape = file_shape(study, precision);
  lengths_ = {static_cast<hsize_t>(shape.runs),   static_cast<hsize_t>(shape.updates),
              static_cast<hsize_t>(shape.params), static_cast<hsize_t>(study.cells.size()),
              static_cast<hsize_t>(shape.agents), static_cast<hsize_t>(shape.episodes)};
  create_file(created);
  create_dimensions();
  create_static_variables(study);
  if (precision) create_precision_variables(*precision);
  outputs_ = study_output_columns(study);
  create_run_variables();
  create_output_variables();
  write_root_attributes(study, meta);
}

std::string ResultLayout::where(std::string_view object) const {
  return object.empty() ? path_ : path_ + ": " + std::string(object);
}

void ResultLayout::create_file(FileId* created) {
  H5Handle fcpl(check_id(H5Pcreate(H5P_FILE_CREATE), where(), "H5Pcreate(fcpl)"));
  // Creation order tracked as netCDF-4 does, so tools list variables and attributes in write order.
  check(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), where(),
        "H5Pset_link_creation_order");
  check(H5Pset_attr_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), where(),
        "H5Pset_attr_creation_order");
  // The user block holds the whole-file checksum (file_checksum.hpp), stamped after closing.
  check(H5Pset_userblock(fcpl.get(), kUserBlockBytes), where(), "H5Pset_userblock");
  H5Handle fapl(check_id(H5Pcreate(H5P_FILE_ACCESS), where(), "H5Pcreate(fapl)"));
  // The 1.8 object-header and B-tree formats checksum HDF5's own metadata (netCDF-4 reads them).
  check(H5Pset_libver_bounds(fapl.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), where(), "H5Pset_libver_bounds");
  // A few chunks of cache per dataset: writes are chunk-aligned blocks, except the final drain with gaps.
  check(H5Pset_cache(fapl.get(), 0, 1031, static_cast<std::size_t>(4 * kChunkBytes), 1.0), where(), "H5Pset_cache");
  inject_fault("h5_create");
  // H5F_ACC_EXCL: never truncate an existing file (and never follow a symlink to one).
  file_ = H5Handle(H5Fcreate(path_.c_str(), H5F_ACC_EXCL, fcpl.get(), fapl.get()));
  if (!file_.valid()) {
    const std::string reason = take_hdf5_error();
    throw std::runtime_error("cannot create result file '" + path_ + "'" + (reason.empty() ? "" : ": " + reason));
  }
  // Exclusively created just now: the file at the path is ours (the caller holds the output's lock).
  *created = file_id(path_, false);
}

void ResultLayout::create_dimensions() {
  std::int32_t dimid = 0;
  for (int d = 0; d < kNumDims; ++d) {
    const Dim dim = static_cast<Dim>(d);
    const hsize_t n = length(dim);
    if (n == 0) continue;
    const std::string name(dim_name(dim));
    H5Handle ds = create_dataset(file_.get(), name, H5T_STD_I64LE, {n}, {std::min(n, kScaleWriteBlock)}, nullptr, -1,
                                 where(name));
    std::vector<std::int64_t> values;
    for (hsize_t lo = 0; lo < n; lo += kScaleWriteBlock) {
      const hsize_t count = std::min(kScaleWriteBlock, n - lo);
      values.resize(count);
      for (hsize_t i = 0; i < count; ++i) values[i] = static_cast<std::int64_t>(lo + i);
      write_hyperslab(ds.get(), H5T_NATIVE_INT64, {lo}, {count}, values.data(), where(name));
    }
    // `cell` is also the name of a per-run variable, so the dimension is not a coordinate variable.
    std::string scale_name = name;
    if (dim == Dim::kCell) {
      char len[24];
      std::snprintf(len, sizeof len, "%10llu", static_cast<unsigned long long>(n));
      scale_name = std::string(kNotAVariable) + len;
    }
    check(H5DSset_scale(ds.get(), scale_name.c_str()), where(name), "H5DSset_scale");
    write_attribute(ds.get(), "_Netcdf4Dimid", dimid++, where(name));
    scales_[static_cast<std::size_t>(d)] = std::move(ds);
  }
}

void ResultLayout::attach(hid_t dataset, const std::string& name, int rank, const Dim* dims) {
  for (int i = 0; i < rank; ++i)
    check(H5DSattach_scale(dataset, scales_[static_cast<std::size_t>(dims[i])].get(), static_cast<unsigned>(i)),
          where(name), "H5DSattach_scale(" + std::string(dim_name(dims[i])) + ")");
}

H5Handle ResultLayout::create_string_variable(const std::string& name, Dim dim, const std::vector<std::string>& values) {
  const H5Handle type = utf8_string_type(where(name));
  // Variable-length strings cannot take filters (HDF5); the whole-file checksum covers them.
  H5Handle ds = create_dataset(file_.get(), name, type.get(), {length(dim)}, {}, nullptr, -1, where(name));
  write_strings(ds.get(), values, where(name));
  attach(ds.get(), name, 1, &dim);
  return ds;
}

void ResultLayout::create_static_variables(const Study& study) {
  create_string_variable(std::string(kParamName), Dim::kParam, study.param_names());
  create_string_variable(std::string(kParamUnits), Dim::kParam, study.param_units());
  create_string_variable(std::string(kAgentName), Dim::kAgent, study.agent_names());
  const std::size_t cells = study.cells.size();
  for (std::size_t i = 0; i < study.axes.size(); ++i) {
    const SweepAxis& axis = study.axes[i];
    const std::string& name = axis.variable;
    H5Handle ds;
    if (axis.numeric) {
      std::vector<double> values(cells);
      for (std::size_t c = 0; c < cells; ++c) values[c] = axis.numbers[static_cast<std::size_t>(study.cell_index[c][i])];
      const Dim dim = Dim::kCell;
      ds = create_dataset(file_.get(), name, H5T_IEEE_F64LE, {cells}, {std::min<hsize_t>(cells, kScaleWriteBlock)},
                          nullptr, -1, where(name));
      write_hyperslab(ds.get(), H5T_NATIVE_DOUBLE, {0}, {cells}, values.data(), where(name));
      attach(ds.get(), name, 1, &dim);
    } else {
      std::vector<std::string> values(cells);
      for (std::size_t c = 0; c < cells; ++c) values[c] = axis.labels[static_cast<std::size_t>(study.cell_index[c][i])];
      ds = create_string_variable(name, Dim::kCell, values);
    }
    write_string_attribute(ds.get(), kConfigKeyAttribute.data(), axis.key, where(name));
  }
  if (study.design) {
    const std::string name(kDesignPoint);
    std::vector<std::int32_t> points(cells);
    for (std::size_t c = 0; c < cells; ++c) points[c] = static_cast<std::int32_t>(static_cast<std::int64_t>(c) % study.design->points);
    const Dim dim = Dim::kCell;
    H5Handle ds = create_dataset(file_.get(), name, H5T_STD_I32LE, {cells}, {std::min<hsize_t>(cells, kScaleWriteBlock)},
                                 nullptr, -1, where(name));
    write_hyperslab(ds.get(), H5T_NATIVE_INT32, {0}, {cells}, points.data(), where(name));
    attach(ds.get(), name, 1, &dim);
    write_string_attribute(ds.get(), "long_name", "design point of the cell (cell = sweep cell x points + point)",
                           where(name));
  }
}

template <class T>
void ResultLayout::create_cell_variable(std::string_view variable, hid_t type, const std::vector<T>& values,
                                        const std::string& long_name) {
  const std::string name(variable);
  const hsize_t cells = length(Dim::kCell);
  const Dim dim = Dim::kCell;
  H5Handle ds = create_dataset(file_.get(), name, type, {cells}, {std::min<hsize_t>(cells, kScaleWriteBlock)}, nullptr,
                               -1, where(name));
  write_hyperslab(ds.get(), native_type<T>(), {0}, {cells}, values.data(), where(name));
  attach(ds.get(), name, 1, &dim);
  write_string_attribute(ds.get(), "long_name", long_name, where(name));
  if (variable == kStopReason) {
    write_attribute(ds.get(), "flag_values",
                    std::vector<std::int8_t>(kStopReasonValues.begin(), kStopReasonValues.end()), where(name));
    write_string_attribute(ds.get(), "flag_meanings", std::string(kStopReasonMeanings), where(name));
  }
}

void ResultLayout::create_precision_variables(const PrecisionCells& p) {
  std::vector<std::int32_t> replicates(p.replicates.begin(), p.replicates.end());
  std::vector<std::int8_t> stop;
  for (StopReason r : p.stop) stop.push_back(static_cast<std::int8_t>(r));
  create_cell_variable(kCellReplicates, H5T_STD_I32LE, replicates,
                       "runs of the cell: replicates 0 .. cell_replicates - 1, cell-major");
  create_cell_variable(kStopReason, H5T_STD_I8LE, stop, "why the cell got no more replicates");
  create_cell_variable(kPrecisionEstimate, H5T_IEEE_F64LE, p.estimate, "the precision metric over the cell's runs");
  create_cell_variable(kPrecisionCiHalfWidth, H5T_IEEE_F64LE, p.half_width,
                       "half-width of the metric's confidence interval (precision_confidence)");
}

void ResultLayout::create_run_variables() {
  for (const RunVariable& v : kRunVariables) {
    if (v.id == RunVar::kEpisodeReturn && length(Dim::kEpisode) == 0) continue;
    const std::string name(v.h5_name);
    std::vector<hsize_t> dims(static_cast<std::size_t>(v.rank));
    for (int i = 0; i < v.rank; ++i) dims[static_cast<std::size_t>(i)] = length(v.dims[static_cast<std::size_t>(i)]);
    const hid_t type = file_type(v.element);
    const std::vector<std::uint64_t> chunk64 =
        chunk_shape(std::vector<std::uint64_t>(dims.begin(), dims.end()), H5Tget_size(type));
    const std::vector<hsize_t> chunk(chunk64.begin(), chunk64.end());
    H5Handle ds;
    const auto create = [&]<class T>(T fill) {
      ds = create_dataset(file_.get(), name, type, dims, chunk, &fill, native_type<T>(), where(name));
      if (v.fill_attribute) write_attribute(ds.get(), "_FillValue", fill, where(name));
    };
    switch (v.element) {
      case Element::kInt8: create(fill_value<std::int8_t>()); break;
      case Element::kInt32: create(fill_value<std::int32_t>()); break;
      case Element::kInt64: create(fill_value<std::int64_t>()); break;
      case Element::kFloat64: create(fill_value<double>()); break;
    }
    attach(ds.get(), name, v.rank, v.dims.data());
    write_string_attribute(ds.get(), "long_name", std::string(v.long_name), where(name));
    if (!v.units.empty()) write_string_attribute(ds.get(), "units", std::string(v.units), where(name));
    if (v.id == RunVar::kStatus) {
      write_attribute(ds.get(), "flag_values", status_flag_values(), where(name));
      write_string_attribute(ds.get(), "flag_meanings", status_flag_meanings(), where(name));
    }
    if (v.id == RunVar::kTheta) block_runs_ = static_cast<std::int64_t>(chunk[0]);
    vars_[static_cast<std::size_t>(v.id)] = std::move(ds);
  }
}

void ResultLayout::create_output_variables() {
  for (const OutputColumn& c : outputs_) {
    const Dim dims[2] = {Dim::kRun, Dim::kUpdate};
    const int rank = c.per_update ? 2 : 1;
    std::vector<hsize_t> shape{length(Dim::kRun)};
    if (c.per_update) shape.push_back(length(Dim::kUpdate));
    const std::vector<std::uint64_t> chunk64 = chunk_shape(std::vector<std::uint64_t>(shape.begin(), shape.end()), 8);
    const std::vector<hsize_t> chunk(chunk64.begin(), chunk64.end());
    const double fill = fill_value<double>();
    H5Handle ds = create_dataset(file_.get(), c.name, H5T_IEEE_F64LE, shape, chunk, &fill, native_type<double>(),
                                 where(c.name));
    write_attribute(ds.get(), "_FillValue", fill, where(c.name));
    attach(ds.get(), c.name, rank, dims);
    write_string_attribute(ds.get(), "long_name", c.long_name, where(c.name));
    if (!c.units.empty()) write_string_attribute(ds.get(), "units", c.units, where(c.name));
    write_string_attribute(ds.get(), kRoleAttribute, std::string(kScenarioOutputRole), where(c.name));
    output_vars_.push_back(std::move(ds));
  }
}

void ResultLayout::write_root_attributes(const Study& study, const RunMetadata& meta) {
  const hid_t f = file_.get();
  const std::string w = where("root attributes");
  write_attribute(f, attr::kSchemaVersion, std::int32_t{kSchemaVersion}, w);
  write_string_attribute(f, attr::kConventions, std::string(kConventionsValue), w);
  write_string_attribute(f, attr::kVersion, meta.version, w);
  write_string_attribute(f, attr::kGitCommit, meta.git_commit, w);
  write_string_attribute(f, attr::kCommandLine, meta.command_line, w);
  write_string_attribute(f, attr::kStudyName, study.name, w);
  write_string_attribute(f, attr::kConfigToml, study.resolved_toml, w);
  write_attribute(f, attr::kSeed, std::uint64_t{study.seed}, w);
  const bool paired = study.streams == Streams::kPaired;
  write_string_attribute(f, attr::kStreams, paired ? "paired" : "independent", w);
  write_attribute(f, attr::kCellsCorrelated, std::int32_t{paired ? 1 : 0}, w);
  write_string_attribute(f, attr::kRng, meta.rng, w);
  write_attribute(f, attr::kReplicates, std::int32_t{study.replicates}, w);
  std::string axes;
  for (const SweepAxis& a : study.axes) {
    if (!axes.empty()) axes += ' ';
    axes += a.variable;
  }
  write_string_attribute(f, attr::kSweepAxes, axes, w);
  if (const std::optional<StudyDesign>& d = study.design) {
    std::string factors;
    for (std::size_t i = d->first_factor; i < study.axes.size(); ++i)
      factors += (factors.empty() ? "" : " ") + study.axes[i].variable;
    write_string_attribute(f, attr::kDesignMethod, d->method, w);
    write_string_attribute(f, attr::kDesignFactors, factors, w);
    write_attribute(f, attr::kDesignSamples, std::int64_t{d->samples}, w);
    write_attribute(f, attr::kDesignSeed, std::uint64_t{d->seed}, w);
    write_attribute(f, attr::kDesignScramble, std::int32_t{d->scramble ? 1 : 0}, w);
    if (d->levels > 0) write_attribute(f, attr::kDesignLevels, std::int32_t{d->levels}, w);
  }
  if (study.precise()) {
    write_string_attribute(f, attr::kPrecisionMetric, std::string(to_string(study.precision_metric)), w);
    write_attribute(f, attr::kPrecisionHalfWidth, study.precision_half_width, w);
    write_attribute(f, attr::kPrecisionConfidence, kPrecisionConfidence, w);
    write_attribute(f, attr::kPrecisionMaxReplicates, std::int64_t{study.precision_max_replicates}, w);
    write_attribute(f, attr::kPrecisionBatch, std::int64_t{study.precision_batch}, w);
  }
  std::string outputs;
  for (const OutputColumn& c : outputs_) outputs += (outputs.empty() ? "" : " ") + c.name;
  write_string_attribute(f, attr::kScenarioOutputs, outputs, w);
  write_string_attribute(f, attr::kCreatedUtc, utc_now(), w);
  if (!meta.shard.empty()) write_string_attribute(f, attr::kShard, meta.shard, w);
  write_final_attributes(meta);  // placeholders until finish, so the attribute order is fixed
}

void ResultLayout::write_final_attributes(const RunMetadata& meta) {
  const hid_t f = file_.get();
  const std::string w = where("root attributes");
  write_attribute(f, attr::kThreads, std::int32_t{meta.threads}, w);
  write_attribute(f, attr::kLanes, std::int32_t{meta.lanes}, w);
  write_attribute(f, attr::kWallSeconds, meta.wall_seconds, w);
  write_attribute(f, attr::kEnvSteps, std::int64_t{meta.env_steps}, w);
}

template <class T, class FillRow>
void ResultLayout::write_rows(RunVar id, std::int64_t first, const std::vector<const RunRecord*>& records,
                              FillRow fill_row) {
  const RunVariable& v = run_variable(id);
  std::vector<hsize_t> start(static_cast<std::size_t>(v.rank), 0), count(static_cast<std::size_t>(v.rank));
  start[0] = static_cast<hsize_t>(first);
  count[0] = records.size();
  std::size_t row = 1;
  for (std::size_t d = 1; d < count.size(); ++d) row *= count[d] = length(v.dims[d]);
  std::vector<T> block(records.size() * row, fill_value<T>());
  for (std::size_t i = 0; i < records.size(); ++i) fill_row(*records[i], block.data() + i * row);
  inject_fault("h5_write");
  write_hyperslab(vars_[static_cast<std::size_t>(id)].get(), native_type<T>(), start, count, block.data(),
                  where(v.name));
}

// The columns of run_columns.hpp: every one but `status`, or `status` alone. A record's rows are a
// prefix of the file's (traces are row-major (update, ·) in both); the rest stays at the fill value.
void ResultLayout::write_columns(std::int64_t first, const std::vector<const RunRecord*>& records, bool status) {
  const auto scalar = [&]<class T>(const ScalarColumn<T>& c) {
    if ((c.id == RunVar::kStatus) != status || !vars_[static_cast<std::size_t>(c.id)].valid()) return;
    write_rows<T>(c.id, first, records, [&](const RunRecord& r, T* row) { *row = c.field(const_cast<RunRecord&>(r)); });
  };
  const auto row = [&]<class T>(const RowColumn<T>& c) {
    if (status || !vars_[static_cast<std::size_t>(c.id)].valid()) return;
    write_rows<T>(c.id, first, records, [&](const RunRecord& r, T* out) {
      const std::vector<T>& values = c.field(const_cast<RunRecord&>(r));
      std::copy(values.begin(), values.end(), out);
    });
  };
  for_each_run_column(scalar, row);
  if (status) return;
  for (std::size_t o = 0; o < outputs_.size(); ++o) {
    std::vector<hsize_t> start{static_cast<hsize_t>(first)}, count{records.size()};
    if (outputs_[o].per_update) {
      start.push_back(0);
      count.push_back(length(Dim::kUpdate));
    }
    const std::size_t width = outputs_[o].per_update ? length(Dim::kUpdate) : 1;
    std::vector<double> block(records.size() * width, fill_value<double>());
    for (std::size_t i = 0; i < records.size(); ++i) {
      const std::vector<double>& values = records[i]->outputs[o];
      std::copy(values.begin(), values.end(), block.begin() + static_cast<std::ptrdiff_t>(i * width));
    }
    inject_fault("h5_write");
    write_hyperslab(output_vars_[o].get(), native_type<double>(), start, count, block.data(), where(outputs_[o].name));
  }
}

void ResultLayout::write_runs(std::int64_t first, const std::vector<const RunRecord*>& records) {
  write_columns(first, records, false);
  write_columns(first, records, true);
}

void ResultLayout::close() {
  for (H5Handle& v : vars_) v.reset();
  for (H5Handle& v : output_vars_) v.reset();
  for (H5Handle& s : scales_) s.reset();
  if (file_.valid()) {
    inject_fault("h5_flush");
    check(H5Fflush(file_.get(), H5F_SCOPE_LOCAL), where(), "H5Fflush");
    inject_fault("h5_close");
    // H5Fclose can fail (a full disk) and leave the file open inside HDF5; the identifier is
    // released either way so nothing is closed twice (main() disables HDF5's atexit cleanup).
    const herr_t status = H5Fclose(file_.release());
    check(status, where(), "H5Fclose");
  }
}

void ResultLayout::close_quietly() {
  for (H5Handle& v : vars_) v.reset();
  for (H5Handle& v : output_vars_) v.reset();
  for (H5Handle& s : scales_) s.reset();
  file_.reset();
  take_hdf5_error();
}

}  // namespace hmco::results
