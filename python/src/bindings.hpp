// The Python-side handles (a Table is a store and a situation index) and the registration
// functions of each binding unit, called from module.cpp.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>

#include "store.hpp"

namespace hjtab::python {

namespace py = pybind11;

struct PyTable {
  StorePtr store;
  std::size_t k = 0;
};

struct PySet {
  StorePtr store;
};

// A Table or TableSet argument: its store and, for a Table, its situation (else npos).
struct Target {
  StorePtr store;
  std::size_t situation = static_cast<std::size_t>(-1);
};
Target target_of(py::handle obj, const char* name);

void register_tables(py::module_& m);
void register_formats(py::module_& m);
void register_build(py::module_& m);
void register_compress(py::module_& m);
void register_controller(py::module_& m);

}  // namespace hjtab::python
