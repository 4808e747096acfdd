#include "studies/python/python_progress.hpp"

namespace py = pybind11;

namespace hmco::python {

void PythonProgress::poll(std::int64_t runs_done, std::int64_t env_steps, bool final) {
  const auto now = std::chrono::steady_clock::now();
  if (!final && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  py::gil_scoped_acquire gil;
  try {
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!callback_.is_none()) callback_(runs_done, env_steps, final);
  } catch (py::error_already_set& e) {
    if (pending_.is_none()) pending_ = e.value();  // the first one: a second Ctrl-C adds nothing
    stop_.store(true);
  }
}

}  // namespace hmco::python
