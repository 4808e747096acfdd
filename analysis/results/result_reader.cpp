#include "analysis/results/result_reader.hpp"

#include <filesystem>
#include <sstream>

#include "analysis/results/h5_io.hpp"
#include "analysis/results/schema.hpp"

namespace hmco::results {
namespace {

class Reader {
 public:
  Reader(const std::string& path, ResultFile& out) : path_(path), out_(out) {}
  void open();
  void read_attributes();
  void read_dimensions();
  void read_static_variables();
  void read_run_variables(const ReadOptions& options);

 private:
  [[noreturn]] void fail(const std::string& what) const { throw FormatError(path_ + ": " + what); }
  std::string where(std::string_view object) const { return path_ + ": " + std::string(object); }
  std::string text(const char* name) const { return read_string_attribute(file_.get(), name, path_); }
  std::int64_t length(Dim d) const;
  H5Handle variable(std::string_view h5_name, std::string_view name, const std::vector<hsize_t>& shape) const;
  template <class T>
  void read_run_variable(RunVar id, std::vector<T>& out);

  std::string path_;
  ResultFile& out_;
  H5Handle file_;
};

void Reader::open() {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path_, error)) fail("no such file");
  const htri_t is_hdf5 = H5Fis_hdf5(path_.c_str());
  if (is_hdf5 <= 0) {
    take_hdf5_error();
    fail("not an HDF5 file");
  }
  file_ = H5Handle(H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file_.valid()) {
    const std::string reason = take_hdf5_error();
    throw std::runtime_error(path_ + ": cannot open HDF5 file" + (reason.empty() ? "" : ": " + reason));
  }
  if (!has_attribute(file_.get(), attr::kSchemaVersion, path_))
    fail(std::string("not an hmco result file (root attribute '") + attr::kSchemaVersion + "' missing)");
  out_.schema_version = static_cast<int>(read_attribute<std::int64_t>(file_.get(), attr::kSchemaVersion, path_));
  if (out_.schema_version != kSchemaVersion)
    fail("hmco result schema version " + std::to_string(out_.schema_version) + ", this build reads version " +
         std::to_string(kSchemaVersion));
}

void Reader::read_attributes() {
  const hid_t f = file_.get();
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
}

std::int64_t Reader::length(Dim d) const {
  const std::string name(dim_name(d));
  if (!has_link(file_.get(), name, path_)) {
    if (d == Dim::kEpisode) return 0;
    fail("dimension '" + name + "' missing");
  }
  const H5Handle ds = open_dataset(file_.get(), name, path_);
  const std::vector<hsize_t> shape = dataset_shape(ds.get(), where(name));
  if (shape.size() != 1) fail("dimension '" + name + "' is not 1-D");
  return static_cast<std::int64_t>(shape[0]);
}

void Reader::read_dimensions() {
  out_.runs = length(Dim::kRun);
  out_.updates = length(Dim::kUpdate);
  out_.params = length(Dim::kParam);
  out_.cells = length(Dim::kCell);
  out_.agents = length(Dim::kAgent);
  out_.episodes = length(Dim::kEpisode);
}

static std::string shape_text(const std::vector<hsize_t>& shape) {
  std::ostringstream s;
  s << '(';
  for (std::size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  s << ')';
  return s.str();
}

H5Handle Reader::variable(std::string_view h5_name, std::string_view name, const std::vector<hsize_t>& shape) const {
  const std::string key(h5_name);
  if (!has_link(file_.get(), key, path_)) fail("variable '" + std::string(name) + "' missing");
  H5Handle ds = open_dataset(file_.get(), key, path_);
  const std::vector<hsize_t> actual = dataset_shape(ds.get(), where(name));
  if (actual != shape)
    fail("variable '" + std::string(name) + "' has shape " + shape_text(actual) + ", expected " + shape_text(shape));
  return ds;
}

void Reader::read_static_variables() {
  const auto strings = [&](std::string_view name, std::int64_t n) {
    const H5Handle ds = variable(name, name, {static_cast<hsize_t>(n)});
    return read_strings(ds.get(), where(name));
  };
  out_.param_names = strings(kParamName, out_.params);
  out_.param_units = strings(kParamUnits, out_.params);
  out_.agent_names = strings(kAgentName, out_.agents);
  std::istringstream names(text(attr::kSweepAxes));
  for (std::string name; names >> name;) {
    const H5Handle ds = variable(name, name, {static_cast<hsize_t>(out_.cells)});
    CellCoordinate axis;
    axis.variable = name;
    axis.config_key = read_string_attribute(ds.get(), kConfigKeyAttribute.data(), where(name));
    H5Handle type(check_id(H5Dget_type(ds.get()), where(name), "H5Dget_type"));
    axis.numeric = H5Tget_class(type.get()) != H5T_STRING;
    if (axis.numeric) {
      axis.numbers.resize(static_cast<std::size_t>(out_.cells));
      read_all(ds.get(), H5T_NATIVE_DOUBLE, axis.numbers.data(), where(name));
    } else {
      axis.labels = read_strings(ds.get(), where(name));
    }
    out_.axes.push_back(std::move(axis));
  }
}

template <class T>
void Reader::read_run_variable(RunVar id, std::vector<T>& out) {
  const RunVariable& v = run_variable(id);
  std::vector<hsize_t> shape;
  std::size_t size = 1;
  for (int i = 0; i < v.rank; ++i) {
    const Dim d = v.dims[static_cast<std::size_t>(i)];
    const std::int64_t n = d == Dim::kRun ? out_.runs : d == Dim::kUpdate ? out_.updates
                         : d == Dim::kParam ? out_.params : d == Dim::kAgent ? out_.agents
                         : d == Dim::kCell ? out_.cells : out_.episodes;
    shape.push_back(static_cast<hsize_t>(n));
    size *= static_cast<std::size_t>(n);
  }
  const H5Handle ds = variable(v.h5_name, v.name, shape);
  out.resize(size);
  if (size > 0) read_all(ds.get(), native_type<T>(), out.data(), where(v.name));
}

void Reader::read_run_variables(const ReadOptions& options) {
  read_run_variable(RunVar::kCell, out_.cell);
  read_run_variable(RunVar::kReplicate, out_.replicate);
  std::vector<std::int8_t> status;
  read_run_variable(RunVar::kStatus, status);
  out_.status.clear();
  for (std::int8_t s : status) {
    if (s < -1 || s > 3) fail("variable 'status' holds " + std::to_string(s) + ", outside the flag values -1..3");
    out_.status.push_back(static_cast<Status>(s));
  }
  read_run_variable(RunVar::kNUpdates, out_.n_updates);
  read_run_variable(RunVar::kNEpisodes, out_.n_episodes);
  read_run_variable(RunVar::kNSteps, out_.n_steps);
  read_run_variable(RunVar::kNSkippedLoops, out_.n_skipped_loops);
  read_run_variable(RunVar::kThetaFinal, out_.theta_final);
  if (options.traces) {
    read_run_variable(RunVar::kTheta, out_.theta);
    read_run_variable(RunVar::kGrad, out_.grad);
    read_run_variable(RunVar::kReturnMean, out_.return_mean);
    read_run_variable(RunVar::kNLoopEpisodes, out_.n_loop_episodes);
    read_run_variable(RunVar::kSigma, out_.sigma);
    read_run_variable(RunVar::kZeta, out_.zeta);
  }
  if (options.episodes && out_.episodes > 0) read_run_variable(RunVar::kEpisodeReturn, out_.episode_return);
}

}  // namespace

ResultFile read_results(const std::string& path, const ReadOptions& options) {
  const QuietHdf5Errors quiet;
  ResultFile out;
  out.path = path;
  Reader reader(path, out);
  try {
    reader.open();
    reader.read_attributes();
    reader.read_dimensions();
    reader.read_static_variables();
    reader.read_run_variables(options);
  } catch (const FormatError&) {
    throw;
  } catch (const std::runtime_error& e) {
    // A mistyped attribute or variable (string where a number belongs, ...) is a format problem.
    throw FormatError(e.what());
  }
  return out;
}

}  // namespace hmco::results
