#include "tests/analysis/crafted_files.hpp"

#include <hdf5.h>

#include <stdexcept>
#include <vector>

#include "analysis/results/file_checksum.hpp"

namespace hmco::results::testing {

void overwrite_element(const std::string& path, const std::string& dataset, std::uint64_t flat_index, double value) {
  const auto need = [&](bool ok, const char* what) {
    if (!ok) throw std::runtime_error(path + ": " + dataset + ": " + what + " failed");
  };
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  need(file >= 0, "H5Fopen");
  const hid_t ds = H5Dopen2(file, dataset.c_str(), H5P_DEFAULT);
  need(ds >= 0, "H5Dopen");
  const hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), at(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  for (int d = rank - 1; d >= 0; --d) {
    at[static_cast<std::size_t>(d)] = flat_index % dims[static_cast<std::size_t>(d)];
    flat_index /= dims[static_cast<std::size_t>(d)];
  }
  H5Sselect_elements(space, H5S_SELECT_SET, 1, at.data());
  const hsize_t one = 1;
  const hid_t memory = H5Screate_simple(1, &one, nullptr);
  const herr_t written = H5Dwrite(ds, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, &value);
  H5Sclose(memory);
  H5Sclose(space);
  H5Dclose(ds);
  need(written >= 0, "H5Dwrite");
  need(H5Fclose(file) >= 0, "H5Fclose");
  stamp_file_checksum(path);
}

}  // namespace hmco::results::testing
