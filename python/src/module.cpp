// The hjtab._hjtab extension module: hjtab::Error becomes hjtab.Error (same message as the CLI,
// plus a `code` attribute), and each unit registers its classes and functions.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "hjtab/error.hpp"
#include "hjtab/version.hpp"

namespace py = pybind11;

namespace {

const char* code_name(hjtab::ErrorCode c) {
  switch (c) {
    case hjtab::ErrorCode::kInvalidArgument:
      return "invalid_argument";
    case hjtab::ErrorCode::kInvalidSpec:
      return "invalid_spec";
    case hjtab::ErrorCode::kIo:
      return "io";
    case hjtab::ErrorCode::kFormat:
      return "format";
    case hjtab::ErrorCode::kUnsupported:
      return "unsupported";
    case hjtab::ErrorCode::kNumerical:
      return "numerical";
  }
  return "unknown";
}

}  // namespace

PYBIND11_MODULE(_hjtab, m) {
  m.doc() = "hjtab: value-function tables for attainable-set MPC (C++ core of the hjtab package)";
  m.attr("__version__") = hjtab::kVersion;
  static py::exception<hjtab::Error> error(m, "Error");
  error.doc() = "Any hjtab failure; str(e) is the message `hjtab` prints, e.code its category.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const hjtab::Error& e) {
      py::object instance = py::reinterpret_borrow<py::object>(error.ptr())(py::str(e.what()));
      instance.attr("code") = code_name(e.code());
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });
  hjtab::python::register_tables(m);
  hjtab::python::register_formats(m);
  hjtab::python::register_build(m);
  hjtab::python::register_compress(m);
  hjtab::python::register_controller(m);
}
