// numpy argument checks: every refusal names the argument, what was found and what is expected.
#include "arrays.hpp"

#include <cmath>

namespace hjtab::python {

std::string shape_text(const std::vector<py::ssize_t>& shape) {
  std::string s = "(";
  for (std::size_t k = 0; k < shape.size(); ++k) s += (k ? ", " : "") + std::to_string(shape[k]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

namespace {

std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

// Index of the first non-finite entry as a multi-index text, or empty when all are finite.
std::string first_non_finite(const double* v, std::size_t count,
                             const std::vector<py::ssize_t>& shape, std::size_t& bad) {
  bad = 0;
  std::size_t first = count;
  for (std::size_t i = 0; i < count; ++i)
    if (!std::isfinite(v[i])) {
      if (first == count) first = i;
      ++bad;
    }
  if (first == count) return {};
  std::vector<py::ssize_t> index(shape.size());
  std::size_t rest = first;
  for (std::size_t k = shape.size(); k-- > 0;) {
    index[k] = static_cast<py::ssize_t>(rest % static_cast<std::size_t>(shape[k]));
    rest /= static_cast<std::size_t>(shape[k]);
  }
  return shape_text(index);
}

}  // namespace

py::array_t<double, py::array::c_style> float_array(py::handle obj,
                                                    const std::vector<std::size_t>& shape,
                                                    const std::string& name) {
  if (py::isinstance<py::array>(obj)) {
    const auto a = py::reinterpret_borrow<py::array>(obj);
    if (a.dtype().kind() != 'f')
      throw py::value_error(
          name + ": dtype " + dtype_text(a) +
          " is not floating point; pass float64 values (e.g. arr.astype(np.float64))");
  }
  auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!arr) throw py::value_error(name + ": expected an array of floats");
  std::vector<py::ssize_t> got(arr.shape(), arr.shape() + arr.ndim());
  std::vector<py::ssize_t> want(shape.begin(), shape.end());
  if (got != want)
    throw py::value_error(name + ": shape " + shape_text(got) + ", expected " + shape_text(want) +
                          " (the grid's shape, indexing=\"ij\")");
  std::size_t bad = 0;
  const std::string where =
      first_non_finite(arr.data(), static_cast<std::size_t>(arr.size()), got, bad);
  if (!where.empty())
    throw py::value_error(name + ": " + std::to_string(bad) +
                          " NaN or infinite entries, the first at index " + where +
                          "; values must be finite");
  return arr;
}

py::array_t<double, py::array::c_style> points_array(py::handle obj, std::size_t ndim,
                                                     const std::string& name, bool& single) {
  if (py::isinstance<py::array>(obj)) {
    const auto a = py::reinterpret_borrow<py::array>(obj);
    const char kind = a.dtype().kind();
    if (kind != 'f' && kind != 'i' && kind != 'u')
      throw py::value_error(name + ": dtype " + dtype_text(a) +
                            " is not a real number type; expected float64");
  }
  auto arr = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!arr)
    throw py::value_error(name + ": expected an (n, " + std::to_string(ndim) + ") array of floats");
  std::vector<py::ssize_t> got(arr.shape(), arr.shape() + arr.ndim());
  single = arr.ndim() == 1;
  const auto d = static_cast<py::ssize_t>(ndim);
  if (!(arr.ndim() == 2 && got[1] == d) && !(single && got[0] == d))
    throw py::value_error(name + ": shape " + shape_text(got) + ", expected (n, " +
                          std::to_string(ndim) + ") or (" + std::to_string(ndim) +
                          ",) for a grid with " + std::to_string(ndim) + " axes");
  const double* p = arr.data();
  const std::size_t n = single ? 1 : static_cast<std::size_t>(got[0]);
  for (std::size_t i = 0; i < n * ndim; ++i)
    if (!std::isfinite(p[i]))
      throw py::value_error(name + ": row " + std::to_string(i / ndim) + " column " +
                            std::to_string(i % ndim) + " is " + std::to_string(p[i]) +
                            "; states must be finite");
  return arr;
}

}  // namespace hjtab::python
