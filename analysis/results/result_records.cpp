#include "analysis/results/result_records.hpp"

#include <algorithm>
#include <cstring>

#include <limits>
#include <type_traits>

#include "analysis/results/h5_io.hpp"
#include "analysis/results/reader_process.hpp"
#include "analysis/results/record_check.hpp"
#include "analysis/results/result_file.hpp"
#include "analysis/results/run_columns.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/run_journal.hpp"
#include "analysis/results/schema.hpp"
#include "analysis/results/study_match.hpp"

namespace hmco::results {

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw FormatError(path + ": " + what); }

ResultInfo info_of(const ResultFile& f) {
  ResultInfo info;
  info.schema_version = f.schema_version;
  info.version = f.meta.version;
  info.config_toml = f.config_toml;
  info.wall_seconds = f.meta.wall_seconds;
  info.env_steps = f.meta.env_steps;
  info.runs = f.runs;
  info.updates = f.updates;
  info.params = f.params;
  info.agents = f.agents;
  info.episodes = f.episodes;
  info.param_names = f.param_names;
  info.param_units = f.param_units;
  info.outputs = f.outputs;
  return info;
}

// ResultInfo through the reader process' pipe: strings as u64 length + bytes, numbers raw.
class Packer {
 public:
  template <class T>
  void put(T v) { bytes_.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void put(const std::string& s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes_ += s;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class Unpacker {
 public:
  Unpacker(std::string_view bytes, const std::string& path) : rest_(bytes), path_(path) {}
  template <class T>
  T get() {
    T v{};
    std::memcpy(&v, take(sizeof v).data(), sizeof v);
    return v;
  }
  std::string text() { return std::string(take(static_cast<std::size_t>(get<std::uint64_t>()))); }
  bool done() const { return rest_.empty(); }

 private:
  std::string_view take(std::size_t n) {
    if (n > rest_.size()) throw FormatError(path_ + ": the reader process sent a truncated answer");
    const std::string_view out = rest_.substr(0, n);
    rest_.remove_prefix(n);
    return out;
  }
  std::string_view rest_;
  const std::string& path_;
};

std::string pack(const ResultInfo& i) {
  Packer p;
  p.put(std::int32_t{i.schema_version});
  p.put(i.version);
  p.put(i.config_toml);
  for (const std::int64_t v : {i.runs, i.updates, i.params, i.agents, i.episodes, i.env_steps}) p.put(v);
  p.put(i.wall_seconds);
  for (const std::vector<std::string>* list : {&i.param_names, &i.param_units}) {
    p.put(static_cast<std::uint64_t>(list->size()));
    for (const std::string& t : *list) p.put(t);
  }
  p.put(static_cast<std::uint64_t>(i.outputs.size()));
  for (const OutputColumn& c : i.outputs) {
    p.put(c.name);
    p.put(static_cast<std::uint8_t>(c.per_update ? 1 : 0));
    p.put(c.units);
    p.put(c.long_name);
  }
  return p.bytes();
}

ResultInfo unpack(std::string_view bytes, const std::string& path) {
  Unpacker u(bytes, path);
  ResultInfo i;
  i.schema_version = u.get<std::int32_t>();
  i.version = u.text();
  i.config_toml = u.text();
  for (std::int64_t* v : {&i.runs, &i.updates, &i.params, &i.agents, &i.episodes, &i.env_steps})
    *v = u.get<std::int64_t>();
  i.wall_seconds = u.get<double>();
  for (std::vector<std::string>* list : {&i.param_names, &i.param_units}) {
    const auto n = u.get<std::uint64_t>();
    if (n > static_cast<std::uint64_t>(i.params)) throw FormatError(path + ": the reader process sent too many parameters");
    for (std::uint64_t k = 0; k < n; ++k) list->push_back(u.text());
  }
  const auto outputs = u.get<std::uint64_t>();
  if (outputs > kMaxOutputs) throw FormatError(path + ": the reader process sent too many scenario outputs");
  for (std::uint64_t k = 0; k < outputs; ++k) {
    OutputColumn c;
    c.name = u.text();
    c.per_update = u.get<std::uint8_t>() != 0;
    c.units = u.text();
    c.long_name = u.text();
    i.outputs.push_back(std::move(c));
  }
  if (!u.done()) throw FormatError(path + ": the reader process sent a longer answer than expected");
  return i;
}

// Runs `body`; an HDF5 or I/O failure while reading the input is a FormatError (the input's fault,
// exit 2), as in read_results.
template <class Body>
auto reading(Body body) {
  try {
    return body();
  } catch (const FormatError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw FormatError(e.what());
  }
}

// Reads runs [lo, lo + n) of one per-run variable (all its other dimensions).
template <class T>
void read_runs(hid_t file, const RunVariable& v, std::int64_t lo, std::int64_t n, std::vector<T>& out,
               const ResultFile& info, const std::string& path) {
  const std::string where = path + ": " + std::string(v.name);
  if (!has_link(file, std::string(v.h5_name), where)) fail(path, "variable '" + std::string(v.name) + "' missing");
  const H5Handle ds = open_dataset(file, std::string(v.h5_name), where);
  std::vector<hsize_t> shape = dataset_shape(ds.get(), where);
  std::vector<hsize_t> expected;
  for (int i = 0; i < v.rank; ++i) {
    const Dim d = v.dims[static_cast<std::size_t>(i)];
    expected.push_back(static_cast<hsize_t>(d == Dim::kRun ? info.runs : d == Dim::kUpdate ? info.updates
                                            : d == Dim::kParam ? info.params : d == Dim::kAgent ? info.agents
                                            : d == Dim::kCell ? info.cells : info.episodes));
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

// In the reader process: every finished run of `path`, checked, handed to `sink` in run order.
void read_records(const std::string& path, const Study& study, const std::function<void(const RunRecord&)>& sink) {
  const QuietHdf5Errors quiet;
  ResultFile b;  // the structure, then one block of runs as the file holds it: every column, (runs × row) values each
  b.path = path;
  H5Handle file;
  std::int64_t block = 1;
  reading([&] {
    file = open_result_file(path, true);
    read_file_structure(file.get(), path, b);
    block = salvage_block(file.get(), path);
  });
  adopt_schema2_outputs(b, study);
  check_matches_study(b, study);
  const RecordShape shape = record_shape(study);
  const RecordShape layout = shape_of(b);  // a precision file's runs are ragged (FORMAT.md §4.4)
  const bool episodes = b.episodes > 0;
  const hid_t f = file.get();
  RunRecord r;  // reused: every field is set for each run, and its buffers are not allocated anew
  for (std::int64_t lo = 0; lo < b.runs; lo += block) {
    const std::int64_t n = std::min(block, b.runs - lo);
    const bool any = reading([&] {
      read_runs(f, run_variable(RunVar::kStatus), lo, n, b.status, b, path);
      if (std::all_of(b.status.begin(), b.status.end(), [](Status s) { return s == Status::kPending; })) return false;
      const auto read = [&](const auto& c) {
        if (is_episodes(c.id) && !episodes) return;
        if (c.id != RunVar::kStatus) read_runs(f, run_variable(c.id), lo, n, b.*c.file, b, path);
      };
      for_each_run_column(read, read);
      b.output_values.resize(b.outputs.size());
      for (std::size_t o = 0; o < b.outputs.size(); ++o) {  // float64 (run) or (run, update), checked by the structure read
        const std::string where = path + ": " + b.outputs[o].name;
        const H5Handle ds = open_dataset(f, b.output_datasets[o], where);
        std::vector<hsize_t> start{static_cast<hsize_t>(lo)}, count{static_cast<hsize_t>(n)};
        if (b.outputs[o].per_update) {
          start.push_back(0);
          count.push_back(static_cast<hsize_t>(b.updates));
        }
        b.output_values[o].resize(static_cast<std::size_t>(n) * (b.outputs[o].per_update ? b.updates : 1));
        read_hyperslab(ds.get(), H5T_NATIVE_DOUBLE, start, count, b.output_values[o].data(), where);
      }
      return true;
    });
    if (!any) continue;
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t run = lo + i;
      const std::size_t k = static_cast<std::size_t>(i);
      const int s = static_cast<int>(b.status[k]);
      if (s == -1) continue;
      if (s < -1 || s > 3) fail(path, "run " + std::to_string(run) + ": status " + std::to_string(s) + " is not a flag value");
      // The study's run index: the row itself, or in a ragged file cell · max_replicates + replicate.
      const auto [cell, replicate] = layout.cell_replicate(run);
      r.spec = study.run_spec(layout.cell_first.empty() ? run : cell * study.replicates + replicate);
      const auto scalar = [&](const auto& c) { c.field(r) = (b.*c.file)[k]; };
      const auto row = [&](const auto& c) {
        const auto& all = b.*c.file;
        if (all.empty()) return;
        const std::size_t width = all.size() / static_cast<std::size_t>(n);
        c.field(r).assign(all.begin() + static_cast<std::ptrdiff_t>(k * width),
                          all.begin() + static_cast<std::ptrdiff_t>((k + 1) * width));
      };
      for_each_run_column(scalar, row);
      r.outputs.resize(b.outputs.size());
      for (std::size_t o = 0; o < b.outputs.size(); ++o) {
        const std::size_t width = b.outputs[o].per_update ? static_cast<std::size_t>(b.updates) : 1;
        r.outputs[o].assign(b.output_values[o].begin() + static_cast<std::ptrdiff_t>(k * width),
                            b.output_values[o].begin() + static_cast<std::ptrdiff_t>((k + 1) * width));
      }
      r.rows = static_cast<int>(b.updates);
      const std::string problem = record_problem(r, shape);
      if (!problem.empty()) fail(path, problem);
      sink(r);
    }
  }
}

}  // namespace

ResultInfo inspect_result(const std::string& path) {
  ResultInfo info;
  in_reader_process(
      path,
      [&](const SendToParent& send) {
        const QuietHdf5Errors quiet;
        ResultFile f;
        f.path = path;
        reading([&] {
          const H5Handle file = open_result_file(path, true);
          read_file_structure(file.get(), path, f);
        });
        send(pack(info_of(f)));
      },
      [&](std::string_view answer) { info = unpack(answer, path); });
  return info;
}

RecordsReport for_each_record(const std::string& path, const Study& study, const std::function<void(RunRecord&&)>& sink) {
  const RecordShape shape = record_shape(study);
  RecordsReport report;
  in_reader_process(
      path,
      [&](const SendToParent& send) {
        read_records(path, study, [&](const RunRecord& r) {
          const std::vector<unsigned char> bytes = encode_run_record(r);
          send(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
        });
      },
      [&](std::string_view message) {
        RunRecord r = decode_run_record(reinterpret_cast<const unsigned char*>(message.data()), message.size(), shape,
                                        path + ": run record from the reader process");
        r.spec = study.run_spec(r.spec.run);
        report.env_steps += r.n_steps;
        ++report.runs_done;
        sink(std::move(r));
      });
  return report;
}

}  // namespace hmco::results
