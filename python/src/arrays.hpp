// numpy argument checks shared by the bindings: dtype, shape and finiteness, refused by name
// with a ValueError that says what was found and what is expected.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "hjtab/tables/grid.hpp"

namespace hjtab::python {

namespace py = pybind11;

// `obj` as a C-contiguous float64 array of exactly `shape`; a numpy array must already have a
// floating-point dtype (float16/32/64, converted exactly); NaN or infinity is refused.
py::array_t<double, py::array::c_style> float_array(py::handle obj,
                                                    const std::vector<std::size_t>& shape,
                                                    const std::string& name);

// Query states: (n, ndim) or (ndim,) of any real dtype; `single` tells which was given.
py::array_t<double, py::array::c_style> points_array(py::handle obj, std::size_t ndim,
                                                     const std::string& name, bool& single);

std::string shape_text(const std::vector<py::ssize_t>& shape);

}  // namespace hjtab::python
