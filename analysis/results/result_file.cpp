#include "analysis/results/result_file.hpp"

#include <filesystem>

#include "analysis/results/file_checksum.hpp"
#include "analysis/results/h5_io.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/run_journal.hpp"

namespace hmco::results {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw FormatError(path + ": " + what); }

}  // namespace

H5Handle open_result_file(const std::string& path, bool verify_checksum) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) fail(path, "no such file");
  if (!std::filesystem::is_regular_file(path, error)) fail(path, "not a regular file");
  if (is_journal(path))
    fail(path, "the journal of an unfinished `hmco run`, not a result file (`hmco summarize` reads it; finish it "
               "with `hmco run ... --resume`)");
  if (verify_checksum) verify_file_checksum(path);
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    take_hdf5_error();
    fail(path, "not an HDF5 file");
  }
  H5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) {
    const std::string reason = take_hdf5_error();
    fail(path, "cannot open HDF5 file" + (reason.empty() ? "" : ": " + reason));
  }
  if (!has_attribute(file.get(), attr::kSchemaVersion, path))
    fail(path, std::string("not an hmco result file (root attribute '") + attr::kSchemaVersion + "' missing)");
  const auto version = read_attribute<std::int64_t>(file.get(), attr::kSchemaVersion, path);
  if (version != kSchemaVersion)
    fail(path, "hmco result schema version " + std::to_string(version) + ", this build reads version " +
                   std::to_string(kSchemaVersion));
  return file;
}

std::int64_t dimension_length(hid_t file, Dim d, const std::string& path) {
  const std::string name(dim_name(d));
  if (!has_link(file, name, path)) {
    if (d == Dim::kEpisode) return 0;
    fail(path, "dimension '" + name + "' missing");
  }
  const H5Handle ds = open_dataset(file, name, path);
  const std::vector<hsize_t> shape = dataset_shape(ds.get(), path + ": " + name);
  if (shape.size() != 1) fail(path, "dimension '" + name + "' is not 1-D");
  if (shape[0] > (hsize_t{1} << 40)) fail(path, "dimension '" + name + "' has an implausible length");
  return static_cast<std::int64_t>(shape[0]);
}

}  // namespace hmco::results
