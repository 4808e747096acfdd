#include "analysis/results/rollout_file.hpp"

#include <fcntl.h>
#include <hdf5_hl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "analysis/results/h5_handle.hpp"

namespace hmco::results {
namespace {

// The columns of both forms, in file order; the first is the time axis (the HDF5 dimension scale).
struct Column {
  const char* name;      // HDF5 dataset
  const char* csv_name;  // CSV header, with the unit
  const char* units;     // HDF5 `units` attribute
  std::vector<double> SeesawRollout::*values;
};
constexpr Column kColumns[] = {
    {"time", "time_s", "s", &SeesawRollout::time},         {"angle", "angle_rad", "rad", &SeesawRollout::angle},
    {"rate", "rate_rad_s", "rad/s", &SeesawRollout::rate}, {"torque", "torque_Nm", "N m", &SeesawRollout::torque},
    {"zeta", "zeta", "1", &SeesawRollout::zeta},           {"reward", "reward", "1", &SeesawRollout::reward},
};

[[noreturn]] void cannot_write(const std::string& path) {
  throw std::runtime_error("cannot write " + path + (errno ? std::string(": ") + std::strerror(errno) : ""));
}

void write_csv_file(const std::string& temporary, const std::string& path, const SeesawRollout& r) {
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
void write_h5_file(const std::string& temporary, const std::string& path, const SeesawRollout& r) {
  const QuietHdf5Errors quiet;  // a failure is one line naming errno's reason, not HDF5's stack
  errno = 0;
  // H5F_ACC_EXCL: the temporary name is fresh; never truncate or follow anything found there.
  H5Handle file(H5Fcreate(temporary.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT));
  if (!file.valid()) cannot_write(path);
  const hsize_t n = r.time.size();
  const hid_t f = file.get();
  const Column& axis = kColumns[0];
  bool ok = H5LTmake_dataset_double(f, axis.name, 1, &n, (r.*axis.values).data()) >= 0;
  H5Handle time(ok ? H5Dopen2(f, axis.name, H5P_DEFAULT) : H5I_INVALID_HID);
  ok = ok && time.valid() && H5DSset_scale(time.get(), axis.name) >= 0 &&
       H5LTset_attribute_string(f, axis.name, "units", axis.units) >= 0;
  for (std::size_t c = 1; c < std::size(kColumns) && ok; ++c) {
    const Column& col = kColumns[c];
    ok = H5LTmake_dataset_double(f, col.name, 1, &n, (r.*col.values).data()) >= 0 &&
         H5LTset_attribute_string(f, col.name, "units", col.units) >= 0;
    const H5Handle ds(ok ? H5Dopen2(f, col.name, H5P_DEFAULT) : H5I_INVALID_HID);
    ok = ok && ds.valid() && H5DSattach_scale(ds.get(), time.get(), 0) >= 0;
  }
  if (!ok) cannot_write(path);
  time.reset();  // before the file: H5Fclose only closes (and reports) once nothing is open in it
  if (H5Fclose(file.release()) < 0) cannot_write(path);
}

}  // namespace

bool write_rollout_csv(std::FILE* out, const SeesawRollout& r) {
  for (std::size_t c = 0; c < std::size(kColumns); ++c) std::fprintf(out, "%s%s", c ? "," : "", kColumns[c].csv_name);
  std::fputc('\n', out);
  for (std::size_t k = 0; k < r.time.size(); ++k) {
    for (std::size_t c = 0; c < std::size(kColumns); ++c) std::fprintf(out, "%s%.17g", c ? "," : "", (r.*kColumns[c].values)[k]);
    std::fputc('\n', out);
  }
  return std::fflush(out) == 0 && !std::ferror(out);
}

void write_rollout_file(OutputClaim& claim, const SeesawRollout& rollout) {
  const std::string& path = claim.files().final_path;
  const bool h5 = path.size() > 3 && path.ends_with(".h5");
  claim.write_via([&](const std::string& temporary) {
    if (h5) write_h5_file(temporary, path, rollout);
    else write_csv_file(temporary, path, rollout);
  });
}

void write_rollout_file(const std::string& path, const SeesawRollout& rollout, bool overwrite) {
  OutputClaim claim({path, "", {}, overwrite, ""});
  write_rollout_file(claim, rollout);
}

}  // namespace hmco::results
