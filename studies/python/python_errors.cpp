#include "studies/python/python_errors.hpp"

namespace py = pybind11;

namespace hmco::python {

void raise_config_error(const config::ConfigError& e) {
  const py::object type = py::module_::import("hmco.errors").attr("ConfigError");
  const py::object error = type(e.what(), e.key());
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

void raise_usage_error(const std::string& message) {
  const py::object type = py::module_::import("hmco.errors").attr("UsageError");
  const py::object error = type(message);
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

void raise_format_error(const std::string& message) {
  const py::object type = py::module_::import("hmco.errors").attr("FormatError");
  const py::object error = type(message);
  PyErr_SetObject(type.ptr(), error.ptr());
  throw py::error_already_set();
}

}  // namespace hmco::python
