#include "analysis/results/rollout_file.hpp"

#include <fcntl.h>
#include <hdf5_hl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <vector>

#include "analysis/results/h5_handle.hpp"

namespace hmco::results {
namespace {

[[noreturn]] void cannot_write(const std::string& path) {
  throw std::runtime_error("cannot write " + path + (errno ? std::string(": ") + std::strerror(errno) : ""));
}

void write_csv_file(const std::string& temporary, const std::string& path, const Rollout& r) {
  errno = 0;
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  std::FILE* file = fd < 0 ? nullptr : ::fdopen(fd, "wb");
  if (file == nullptr) {
    if (fd >= 0) ::close(fd);
    cannot_write(path);
  }
  bool ok = write_rollout_csv(file, r);
  ok = std::fclose(file) == 0 && ok;
  if (!ok) cannot_write(path);
}

// HDF5's own defaults (contiguous datasets via H5LT): the format FORMAT.md §10 describes.
void write_h5_file(const std::string& temporary, const std::string& path, const Rollout& r) {
  const QuietHdf5Errors quiet;  // a failure is one line naming errno's reason, not HDF5's stack
  errno = 0;
  // H5F_ACC_EXCL: the temporary name is fresh; never truncate or follow anything found there.
  H5Handle file(H5Fcreate(temporary.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT));
  if (!file.valid()) cannot_write(path);
  if (r.empty()) throw std::invalid_argument("write_rollout_file: a rollout without columns");
  const hsize_t n = r[0].values.size();
  const hid_t f = file.get();
  const RolloutColumn& axis = r[0];
  bool ok = H5LTmake_dataset_double(f, axis.name.c_str(), 1, &n, axis.values.data()) >= 0;
  H5Handle time(ok ? H5Dopen2(f, axis.name.c_str(), H5P_DEFAULT) : H5I_INVALID_HID);
  ok = ok && time.valid() && H5DSset_scale(time.get(), axis.name.c_str()) >= 0 &&
       H5LTset_attribute_string(f, axis.name.c_str(), "units", axis.units.c_str()) >= 0;
  for (std::size_t c = 1; c < r.size() && ok; ++c) {
    const RolloutColumn& col = r[c];
    if (col.values.size() != n) throw std::invalid_argument("write_rollout_file: column " + col.name + " has another length");
    ok = H5LTmake_dataset_double(f, col.name.c_str(), 1, &n, col.values.data()) >= 0 &&
         H5LTset_attribute_string(f, col.name.c_str(), "units", col.units.c_str()) >= 0;
    const H5Handle ds(ok ? H5Dopen2(f, col.name.c_str(), H5P_DEFAULT) : H5I_INVALID_HID);
    ok = ok && ds.valid() && H5DSattach_scale(ds.get(), time.get(), 0) >= 0;
  }
  if (!ok) cannot_write(path);
  time.reset();  // before the file: H5Fclose only closes (and reports) once nothing is open in it
  if (H5Fclose(file.release()) < 0) cannot_write(path);
}

}  // namespace

bool write_rollout_csv(std::FILE* out, const Rollout& r) {
  for (std::size_t c = 0; c < r.size(); ++c) std::fprintf(out, "%s%s", c ? "," : "", r[c].csv_name.c_str());
  std::fputc('\n', out);
  const std::size_t rows = r.empty() ? 0 : r[0].values.size();
  for (std::size_t k = 0; k < rows; ++k) {
    for (std::size_t c = 0; c < r.size(); ++c)
      std::fprintf(out, "%s%.17g", c ? "," : "", k < r[c].values.size() ? r[c].values[k] : std::numeric_limits<double>::quiet_NaN());
    std::fputc('\n', out);
  }
  return std::fflush(out) == 0 && !std::ferror(out);
}

void write_rollout_file(OutputClaim& claim, const Rollout& rollout) {
  const std::string& path = claim.files().final_path;
  const bool h5 = path.size() > 3 && path.ends_with(".h5");
  claim.write_via([&](const std::string& temporary) {
    if (h5) write_h5_file(temporary, path, rollout);
    else write_csv_file(temporary, path, rollout);
  });
}

void write_rollout_file(const std::string& path, const Rollout& rollout, bool overwrite) {
  OutputClaim claim({path, "", {}, overwrite, ""});
  write_rollout_file(claim, rollout);
}

}  // namespace hmco::results
