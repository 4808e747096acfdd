#include "analysis/results/result_records.hpp"

#include <algorithm>

#include <limits>
#include <type_traits>

#include "analysis/results/h5_io.hpp"
#include "analysis/results/record_check.hpp"
#include "analysis/results/result_file.hpp"
#include "analysis/results/run_columns.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/schema.hpp"

namespace hmco::results {

// The fill of an optional variable a file does not hold (schema.hpp is_optional): NaN, or −1 for integers.
template <class T>
static T optional_fill() {
  if constexpr (std::is_floating_point_v<T>) return std::numeric_limits<T>::quiet_NaN();
  else return static_cast<T>(-1);
}

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw FormatError(path + ": " + what); }

ResultInfo inspect_open(hid_t f, const std::string& path) {
  ResultInfo info;
  info.schema_version = kSchemaVersion;  // open_result_file checked it
  info.version = read_string_attribute(f, attr::kVersion, path);
  info.config_toml = read_string_attribute(f, attr::kConfigToml, path);
  info.wall_seconds = read_attribute<double>(f, attr::kWallSeconds, path);
  info.env_steps = read_attribute<std::int64_t>(f, attr::kEnvSteps, path);
  info.runs = dimension_length(f, Dim::kRun, path);
  info.updates = dimension_length(f, Dim::kUpdate, path);
  info.params = dimension_length(f, Dim::kParam, path);
  info.agents = dimension_length(f, Dim::kAgent, path);
  info.episodes = dimension_length(f, Dim::kEpisode, path);
  return info;
}

// Reads runs [lo, lo + n) of one per-run variable (all its other dimensions).
template <class T>
void read_runs(hid_t file, const RunVariable& v, std::int64_t lo, std::int64_t n, std::vector<T>& out,
               const ResultInfo& info, const std::string& path) {
  const std::string where = path + ": " + std::string(v.name);
  if (is_optional(v.id) && !has_link(file, std::string(v.h5_name), where)) {  // an older schema-2 file: NaN
    std::uint64_t row = 1;
    for (int i = 1; i < v.rank; ++i) row *= static_cast<std::uint64_t>(v.dims[static_cast<std::size_t>(i)] == Dim::kUpdate ? info.updates : 1);
    out.assign(static_cast<std::size_t>(static_cast<std::uint64_t>(n) * row), optional_fill<T>());
    return;
  }
  if (!has_link(file, std::string(v.h5_name), where)) fail(path, "variable '" + std::string(v.name) + "' missing");
  const H5Handle ds = open_dataset(file, std::string(v.h5_name), where);
  std::vector<hsize_t> shape = dataset_shape(ds.get(), where);
  std::vector<hsize_t> expected;
  for (int i = 0; i < v.rank; ++i) {
    const Dim d = v.dims[static_cast<std::size_t>(i)];
    expected.push_back(static_cast<hsize_t>(d == Dim::kRun ? info.runs : d == Dim::kUpdate ? info.updates
                                            : d == Dim::kParam ? info.params : d == Dim::kAgent ? info.agents
                                            : info.episodes));
  }
  if (shape != expected) fail(path, "variable '" + std::string(v.name) + "' does not have the schema's shape");
  if (!element_type_is(ds.get(), v.element, where))
    fail(path, "variable '" + std::string(v.name) + "' has the wrong element type");
  std::vector<hsize_t> start(shape.size(), 0);
  start[0] = static_cast<hsize_t>(lo);
  shape[0] = static_cast<hsize_t>(n);
  std::size_t size = 1;
  for (hsize_t d : shape) size *= d;
  out.resize(size);
  if (size > 0) read_hyperslab(ds.get(), native_type<T>(), start, shape, out.data(), where);
}

// Runs per read: the smallest chunk length along `run` of the per-run variables, so one torn chunk
// costs no more runs than it holds.
std::int64_t salvage_block(hid_t file, const std::string& path) {
  std::int64_t block = kMaxRunsPerChunk;
  for (const RunVariable& v : kRunVariables) {
    if (!has_link(file, std::string(v.h5_name), path)) continue;
    const H5Handle ds = open_dataset(file, std::string(v.h5_name), path);
    H5Handle dcpl(H5Dget_create_plist(ds.get()));
    if (!dcpl.valid() || H5Pget_layout(dcpl.get()) != H5D_CHUNKED) continue;
    hsize_t chunk[3] = {0, 0, 0};
    if (H5Pget_chunk(dcpl.get(), 3, chunk) >= 1 && chunk[0] > 0)
      block = std::min<std::int64_t>(block, static_cast<std::int64_t>(chunk[0]));
  }
  take_hdf5_error();
  return std::max<std::int64_t>(block, 1);
}


}  // namespace

ResultInfo inspect_result(const std::string& path) {
  const QuietHdf5Errors quiet;
  const H5Handle file = open_result_file(path, true);
  try {
    return inspect_open(file.get(), path);
  } catch (const FormatError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
}

RecordsReport for_each_record(const std::string& path, const Study& study, const std::function<void(RunRecord&&)>& sink) {
  const QuietHdf5Errors quiet;
  const H5Handle file = open_result_file(path, true);
  ResultInfo info;
  std::int64_t block = 1;
  try {
    info = inspect_open(file.get(), path);
    block = salvage_block(file.get(), path);
  } catch (const FormatError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
  const RecordShape shape = record_shape(study);
  if (info.runs != shape.runs || info.updates != shape.updates || info.params != shape.params ||
      info.agents != shape.agents || info.episodes != shape.episodes)
    fail(path, "dimensions (run " + std::to_string(info.runs) + ", update " + std::to_string(info.updates) +
                   ", param " + std::to_string(info.params) + ", agent " + std::to_string(info.agents) +
                   ", episode " + std::to_string(info.episodes) + ") do not match the study");
  const bool episodes = info.episodes > 0;
  RecordsReport report;
  const hid_t f = file.get();
  ResultFile b;  // one block of runs as the file holds it: every column, (runs × row) values each
  for (std::int64_t lo = 0; lo < info.runs; lo += block) {
    const std::int64_t n = std::min(block, info.runs - lo);
    try {
      read_runs(f, run_variable(RunVar::kStatus), lo, n, b.status, info, path);
      if (std::all_of(b.status.begin(), b.status.end(), [](Status s) { return s == Status::kPending; })) continue;
      const auto read = [&](const auto& c) {
        if (is_episodes(c.id) && !episodes) return;
        if (c.id != RunVar::kStatus) read_runs(f, run_variable(c.id), lo, n, b.*c.file, info, path);
      };
      for_each_run_column(read, read);
      for_each_human_column(read, read);  // NaN when the shard has none
    } catch (const FormatError&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw FormatError(e.what());
    }
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t run = lo + i;
      const std::size_t k = static_cast<std::size_t>(i);
      const int s = static_cast<int>(b.status[k]);
      if (s == -1) continue;
      if (s < -1 || s > 3) fail(path, "run " + std::to_string(run) + ": status " + std::to_string(s) + " is not a flag value");
      RunRecord r;
      r.spec = study.run_spec(run);
      const auto scalar = [&](const auto& c) { c.field(r) = (b.*c.file)[k]; };
      const auto row = [&](const auto& c) {
        const auto& all = b.*c.file;
        if (all.empty()) return;
        const std::size_t width = all.size() / static_cast<std::size_t>(n);
        c.field(r).assign(all.begin() + static_cast<std::ptrdiff_t>(k * width),
                          all.begin() + static_cast<std::ptrdiff_t>((k + 1) * width));
      };
      for_each_run_column(scalar, row);
      for_each_human_column(scalar, row);
      r.rows = static_cast<int>(info.updates);
      const std::string problem = record_problem(r, shape);
      if (!problem.empty()) fail(path, problem);
      report.env_steps += r.n_steps;
      ++report.runs_done;
      sink(std::move(r));
    }
  }
  return report;
}

}  // namespace hmco::results
