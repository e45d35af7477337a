// The module vic._vic: libvic's C ABI (through vic.hpp) for the vic package, which re-exports it.
// A failing call raises vic.Error(status, message) (vic/_error.py), built from vic::StatusError.
#include "bindings.hpp"

namespace vic::python {
namespace {

void translate_status_error(std::exception_ptr thrown) {
  try {
    if (thrown) std::rethrow_exception(thrown);
  } catch (const StatusError& e) {
    const py::object error_type = py::module_::import("vic._error").attr("Error");
    const py::object error = error_type(static_cast<int>(e.status()), e.what());
    PyErr_SetObject(error_type.ptr(), error.ptr());
  }
}

}  // namespace
}  // namespace vic::python

PYBIND11_MODULE(_vic, m) {
  using namespace vic::python;
  m.doc() = "libvic's C ABI (vic.h) through vic.hpp; use the vic package, which re-exports it.";
  py::register_exception_translator(&translate_status_error);

  m.def("version", &vic::version_string, "The loaded libvic's version, \"MAJOR.MINOR.PATCH\".");
  m.def("status_string", [](int status) { return std::string(vic_status_string(static_cast<vic_status>(status))); },
        py::arg("status"), "libvic's name of a status value (\"bad input\", ...).");

  bind_dataset(m);
  bind_result(m);
  bind_run(m);
}
