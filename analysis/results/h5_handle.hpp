#pragma once
// RAII ownership of HDF5 identifiers and the library's HDF5 error policy: HDF5's own error-stack
// printing is switched off while the results code runs, and every failed call becomes a
// std::runtime_error naming the file/object, the operation and HDF5's innermost reason.
// Internal to hmco_results (public headers do not include <hdf5.h>).
#include <hdf5.h>

#include <string>

namespace hmco::results {

// Owns one identifier (file, group, dataset, dataspace, datatype, attribute or property list) and
// closes it with the matching H5*close. Never wrap a predefined type such as H5T_NATIVE_DOUBLE.
class H5Handle {
 public:
  H5Handle() = default;
  explicit H5Handle(hid_t id) : id_(id) {}
  ~H5Handle() { reset(); }
  H5Handle(H5Handle&& other) noexcept : id_(other.release()) {}
  H5Handle& operator=(H5Handle&& other) noexcept;
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  hid_t release();
  void reset();   // close now (errors ignored: used on unwinding paths)

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// While alive, HDF5 does not print its error stack; restores the previous handler on exit.
class QuietHdf5Errors {
 public:
  QuietHdf5Errors();
  ~QuietHdf5Errors();
  QuietHdf5Errors(const QuietHdf5Errors&) = delete;
  QuietHdf5Errors& operator=(const QuietHdf5Errors&) = delete;

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

// The innermost description on HDF5's current error stack (empty if none); clears the stack.
std::string take_hdf5_error();

// "<where>: <operation> failed: <HDF5 reason>"
[[noreturn]] void throw_hdf5_failure(const std::string& where, const std::string& operation);

// Throw (as above) if `id` / `status` signals failure; return the id otherwise.
hid_t check_id(hid_t id, const std::string& where, const std::string& operation);
void check(herr_t status, const std::string& where, const std::string& operation);

}  // namespace hmco::results
