#include "analysis/results/result_file.hpp"

#include <H5PLpublic.h>

#include <filesystem>
#include <vector>

#include "analysis/results/file_checksum.hpp"
#include "analysis/results/h5_io.hpp"
#include "analysis/results/result_reader.hpp"
#include "analysis/results/run_journal.hpp"

namespace hmco::results {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw FormatError(path + ": " + what); }

const char* link_kind(H5L_type_t type) {
  switch (type) {
    case H5L_TYPE_HARD: return "a hard link";
    case H5L_TYPE_SOFT: return "a soft link";
    case H5L_TYPE_EXTERNAL: return "an external link";
    default: return "a user-defined link";
  }
}

herr_t collect_link(hid_t, const char* name, const H5L_info_t* info, void* out) {
  static_cast<std::vector<std::pair<std::string, H5L_type_t>>*>(out)->emplace_back(name, info->type);
  return 0;
}

// A dataset's storage: in this file (not external raw data, not virtual) and only hmco's filters.
void check_storage(hid_t dataset, const std::string& name, const std::string& path) {
  const std::string where = path + ": " + name;
  H5Handle dcpl(check_id(H5Dget_create_plist(dataset), where, "H5Dget_create_plist"));
  const H5D_layout_t layout = H5Pget_layout(dcpl.get());
  if (layout == H5D_VIRTUAL)
    fail(path, "'" + name + "' is a virtual dataset (its data would come from other files); a result file holds "
               "its own data");
  if (layout != H5D_CONTIGUOUS && layout != H5D_CHUNKED && layout != H5D_COMPACT)
    fail(path, "'" + name + "' has an unknown storage layout");
  const int external = H5Pget_external_count(dcpl.get());
  if (external != 0)
    fail(path, "'" + name + "' stores its data in external files; a result file holds its own data");
  const int filters = H5Pget_nfilters(dcpl.get());
  if (filters < 0) throw_hdf5_failure(where, "H5Pget_nfilters");
  for (int i = 0; i < filters; ++i) {
    unsigned flags = 0, config = 0;
    std::size_t values = 0;
    const H5Z_filter_t filter = H5Pget_filter2(dcpl.get(), static_cast<unsigned>(i), &flags, &values, nullptr, 0,
                                               nullptr, &config);
    if (filter != H5Z_FILTER_SHUFFLE && filter != H5Z_FILTER_DEFLATE && filter != H5Z_FILTER_FLETCHER32)
      fail(path, "'" + name + "' uses HDF5 filter " + std::to_string(filter) +
                     "; hmco writes only shuffle (2), deflate (1) and Fletcher-32 (3)");
  }
}

// Every link of the root group: a hard link to a dataset whose storage passes check_storage.
void check_root_objects(hid_t file, const std::string& path) {
  std::vector<std::pair<std::string, H5L_type_t>> links;
  hsize_t at = 0;
  check(H5Literate(file, H5_INDEX_NAME, H5_ITER_NATIVE, &at, collect_link, &links), path, "H5Literate(/)");
  for (const auto& [name, type] : links) {
    if (type != H5L_TYPE_HARD)
      fail(path, "'" + name + "' is " + link_kind(type) + "; a result file holds only its own datasets (hard links)");
    H5Handle object(check_id(H5Oopen(file, name.c_str(), H5P_DEFAULT), path, "H5Oopen '" + name + "'"));
    if (H5Iget_type(object.get()) != H5I_DATASET)
      fail(path, "'" + name + "' is not a dataset; a result file is a flat group of datasets");
    check_storage(object.get(), name, path);
  }
}

}  // namespace

H5Handle open_result_file(const std::string& path, bool verify_checksum) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) fail(path, "no such file");
  if (!std::filesystem::is_regular_file(path, error)) fail(path, "not a regular file");
  if (is_journal(path))
    fail(path, "the journal of an unfinished `hmco run`, not a result file (`hmco summarize` reads it; finish it "
               "with `hmco run ... --resume`)");
  if (verify_checksum) verify_file_checksum(path);
  H5PLset_loading_state(0);  // no filter plugin is ever loaded on behalf of a file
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
  if (version < kOldestSchemaVersion || version > kSchemaVersion)
    fail(path, "hmco result schema version " + std::to_string(version) + ", this build reads versions " +
                   std::to_string(kOldestSchemaVersion) + " to " + std::to_string(kSchemaVersion));
  check_root_objects(file.get(), path);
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
  if (shape[0] > static_cast<hsize_t>(dim_max(d)))
    fail(path, "dimension '" + name + "' has length " + std::to_string(shape[0]) + ", allowed at most " +
                   std::to_string(dim_max(d)) + " (the study limit)");
  return static_cast<std::int64_t>(shape[0]);
}

}  // namespace hmco::results
