// hjtab.Axis, hjtab.Grid, hjtab.Table and hjtab.TableSet: numpy views of the values (no copy),
// grid coordinates, situation lookup by parameters and vectorised queries.
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

#include "arrays.hpp"
#include "bindings.hpp"
#include "hjtab/error.hpp"
#include "query.hpp"

namespace hjtab::python {

namespace {

constexpr std::size_t kAll = static_cast<std::size_t>(-1);

std::vector<py::ssize_t> ssize_shape(const Grid& g) {
  std::vector<py::ssize_t> s;
  for (auto n : g.shape()) s.push_back(static_cast<py::ssize_t>(n));
  return s;
}

// A numpy view of situation k; the capsule keeps the store (and any mapping) alive.
py::array values_view(const PyTable& t) {
  const Grid& g = t.store->set.grid();
  const auto shape = ssize_shape(g);
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(double);
  for (std::size_t k = shape.size(); k-- > 0;) {
    strides[k] = stride;
    stride *= shape[k];
  }
  auto* owner = new StorePtr(t.store);
  py::capsule base(owner, [](void* p) { delete static_cast<StorePtr*>(p); });
  py::array a(py::dtype::of<double>(), shape, strides, t.store->values(t.k).data(), base);
  if (t.store->read_only) a.attr("flags").attr("writeable") = false;
  return a;
}

void set_values(PyTable& t, py::handle obj) {
  double* dst = t.store->writable_values(t.k);
  if (!dst)
    throw py::value_error("values: the table is read-only (" +
                          (t.store->source.empty() ? std::string("compressed") : t.store->source) +
                          "); take a writable copy with table.copy()");
  const auto a = float_array(obj, t.store->set.grid().shape(), "values");
  std::copy(a.data(), a.data() + a.size(), dst);
}

bool runtime_answers(const Store& s, std::size_t k) {
  if (!s.runtime) return false;
  double x[kMaxDims] = {}, v = 0.0;
  for (std::size_t j = 0; j < s.set.grid().ndim(); ++j) x[j] = s.set.grid().axis(j).lo;
  return hjt_value(s.runtime.get(), static_cast<std::uint32_t>(k), x, &v) != HJT_ERR_CODEC;
}

py::object call_table(const PyTable& t, py::handle points) {
  const Store& s = *t.store;
  const Grid& g = s.set.grid();
  bool single = false;
  const auto p = points_array(points, g.ndim(), "points", single);
  const std::size_t n = single ? 1 : static_cast<std::size_t>(p.shape(0));
  py::array_t<double> out(static_cast<py::ssize_t>(n));
  double* o = out.mutable_data();
  const double* x = p.data();
  if (runtime_answers(s, t.k)) {  // a loaded .hjt: exactly hjt_value, as `hjtab query`
    py::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i)
      hjt_value(s.runtime.get(), static_cast<std::uint32_t>(t.k), x + i * g.ndim(), o + i);
  } else {
    const auto v = s.values(t.k);
    py::gil_scoped_release release;
    query_values(g, v, s.set.outside_slope, x, n, o);
  }
  if (single) return py::float_(o[0]);
  return py::object(out);
}

py::array grad_table(const PyTable& t, py::handle points) {
  const Store& s = *t.store;
  const Grid& g = s.set.grid();
  bool single = false;
  const auto p = points_array(points, g.ndim(), "points", single);
  const std::size_t n = single ? 1 : static_cast<std::size_t>(p.shape(0));
  py::array_t<double> out(
      std::vector<py::ssize_t>{static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(g.ndim())});
  {
    const auto v = s.values(t.k);
    double* o = out.mutable_data();
    py::gil_scoped_release release;
    query_gradients(g, v, s.set.outside_slope, p.data(), n, o);
  }
  if (single) return out.attr("reshape")(static_cast<py::ssize_t>(g.ndim()));
  return out;
}

py::dict parameters_of(const Store& s, std::size_t k) {
  py::dict d;
  const auto& names = s.set.parameter_names();
  for (std::size_t j = 0; j < names.size(); ++j) d[py::str(names[j])] = s.set.parameters(k)[j];
  return d;
}

// A situation by its parameters: a number (one parameter), a sequence, or a dict by name.
std::size_t find_situation(const Store& s, py::handle key) {
  const auto& names = s.set.parameter_names();
  std::vector<double> want;
  if (py::isinstance<py::dict>(key)) {
    const auto d = py::reinterpret_borrow<py::dict>(key);
    for (const auto& n : names) {
      if (!d.contains(n)) throw py::key_error("parameter '" + n + "' missing from the key");
      want.push_back(d[py::str(n)].cast<double>());
    }
    if (d.size() != names.size())
      throw py::key_error("the key names parameters the set does not have");
  } else if (py::isinstance(key, py::module_::import("numbers").attr("Real"))) {
    want.push_back(key.cast<double>());
  } else {
    try {
      want = key.cast<std::vector<double>>();
    } catch (const py::cast_error&) {
      throw py::type_error("key " + py::repr(key).cast<std::string>() +
                           ": expected a situation index, parameter values or a dict by name");
    }
  }
  if (want.size() != names.size())
    throw py::key_error(std::to_string(want.size()) + " parameter values given, the set has " +
                        std::to_string(names.size()));
  for (std::size_t k = 0; k < s.size(); ++k)
    if (s.set.parameters(k) == want) return k;
  std::ostringstream msg;
  msg << "no situation with parameters (";
  for (std::size_t j = 0; j < want.size(); ++j) msg << (j ? ", " : "") << want[j];
  msg << "); use nearest() for the closest one";
  throw py::key_error(msg.str());
}

PyTable item(const PySet& s, py::handle key) {
  if (PyIndex_Check(key.ptr()) && !PyBool_Check(key.ptr())) {  // int, np.int64, ...
    auto k = py::reinterpret_steal<py::object>(PyNumber_Index(key.ptr())).cast<long long>();
    const auto size = static_cast<long long>(s.store->size());
    if (k < 0) k += size;
    if (k < 0 || k >= size)
      throw py::index_error(
          "situation " +
          std::to_string(
              py::reinterpret_steal<py::object>(PyNumber_Index(key.ptr())).cast<long long>()) +
          " out of range, the set has " + std::to_string(size));
    return {s.store, static_cast<std::size_t>(k)};
  }
  return {s.store, find_situation(*s.store, key)};
}

void add_situation(PySet& s, std::vector<double> parameters, py::handle values,
                   const std::string& metadata) {
  Store& st = *s.store;
  if (st.read_only) throw py::value_error("add: the set is read-only (" + st.source + ")");
  std::vector<double> v;
  if (py::isinstance<PyTable>(values)) {
    const auto& t = values.cast<const PyTable&>();
    if (!(t.store->set.grid() == st.set.grid()))
      throw py::value_error("add: the table is on another grid");
    const auto src = t.store->values(t.k);
    v.assign(src.begin(), src.end());
  } else {
    const auto a = float_array(values, st.set.grid().shape(), "values");
    v.assign(a.data(), a.data() + a.size());
  }
  st.set.add(std::move(parameters), Table(st.set.grid(), std::move(v), metadata));
  st.encoded.resize(st.size());
  if (!st.mapped.empty()) st.mapped.resize(st.size(), nullptr);
}

std::string grid_repr(const Grid& g) {
  std::ostringstream s;
  s << "Grid(";
  for (std::size_t k = 0; k < g.ndim(); ++k) {
    const Axis& a = g.axis(k);
    s << (k ? ", " : "") << a.name << "[" << a.lo << ", " << a.hi << (a.periodic ? ")" : "]") << "x"
      << a.n;
  }
  return s.str() + ")";
}

}  // namespace

Target target_of(py::handle obj, const char* name) {
  if (py::isinstance<PyTable>(obj)) {
    const auto& t = obj.cast<const PyTable&>();
    return {t.store, t.k};
  }
  if (py::isinstance<PySet>(obj)) return {obj.cast<const PySet&>().store, kAll};
  throw py::type_error(std::string(name) + ": expected a hjtab.Table or hjtab.TableSet, got " +
                       py::str(py::type::of(obj)).cast<std::string>());
}

void register_tables(py::module_& m) {
  py::class_<Axis>(m, "Axis",
                   "One grid dimension; a periodic axis excludes hi (spacing (hi-lo)/n).")
      .def(py::init([](std::string name, double lo, double hi, std::size_t n, bool periodic,
                       std::string unit) {
             Axis a{std::move(name), lo, hi, n, periodic, std::move(unit)};
             a.validate();
             return a;
           }),
           py::arg("name"), py::arg("lo"), py::arg("hi"), py::arg("n"), py::arg("periodic") = false,
           py::arg("unit") = "")
      .def_readonly("name", &Axis::name)
      .def_readonly("lo", &Axis::lo)
      .def_readonly("hi", &Axis::hi)
      .def_readonly("n", &Axis::n)
      .def_readonly("periodic", &Axis::periodic)
      .def_readonly("unit", &Axis::unit)
      .def_property_readonly("spacing", &Axis::spacing)
      .def(
          "coordinates", [](const Axis& a) { return py::array(py::cast(a.coordinates())); },
          "Node coordinates (n,)")
      .def(py::self == py::self)
      .def("__repr__", [](const Axis& a) {
        std::ostringstream s;
        s << "Axis('" << a.name << "', " << a.lo << ", " << a.hi << ", " << a.n
          << (a.periodic ? ", periodic=True" : "")
          << (a.unit.empty() ? "" : ", unit='" + a.unit + "'") << ")";
        return s.str();
      });

  py::class_<Grid>(m, "Grid",
                   "A tensor grid, row-major with the last axis fastest (numpy indexing=\"ij\").")
      .def(py::init<std::vector<Axis>>(), py::arg("axes"))
      .def_property_readonly("ndim", &Grid::ndim)
      .def_property_readonly("size", &Grid::size)
      .def_property_readonly("shape", [](const Grid& g) { return py::tuple(py::cast(g.shape())); })
      .def_property_readonly("axes", &Grid::axes)
      .def_property_readonly("names",
                             [](const Grid& g) {
                               std::vector<std::string> v;
                               for (const auto& a : g.axes()) v.push_back(a.name);
                               return v;
                             })
      .def_property_readonly("periodic",
                             [](const Grid& g) {
                               py::list v;
                               for (const auto& a : g.axes()) v.append(a.periodic);
                               return py::tuple(v);
                             })
      .def_property_readonly("lo",
                             [](const Grid& g) {
                               std::vector<double> v;
                               for (const auto& a : g.axes()) v.push_back(a.lo);
                               return py::array(py::cast(v));
                             })
      .def_property_readonly("hi",
                             [](const Grid& g) {
                               std::vector<double> v;
                               for (const auto& a : g.axes()) v.push_back(a.hi);
                               return py::array(py::cast(v));
                             })
      .def_property_readonly("spacing",
                             [](const Grid& g) {
                               std::vector<double> v;
                               for (const auto& a : g.axes()) v.push_back(a.spacing());
                               return py::array(py::cast(v));
                             })
      .def_property_readonly(
          "coordinate_vectors",
          [](const Grid& g) {
            py::list out;
            for (const auto& a : g.axes()) out.append(py::array(py::cast(a.coordinates())));
            return out;
          },
          "One array of node coordinates per axis")
      .def_property_readonly(
          "states",
          [](const Grid& g) {
            auto shape = ssize_shape(g);
            shape.push_back(static_cast<py::ssize_t>(g.ndim()));
            py::array_t<double> out(shape);
            double* o = out.mutable_data();
            std::vector<double> x(g.ndim());
            for (std::size_t i = 0; i < g.size(); ++i) {
              g.node_coordinates(i, x);
              std::copy(x.begin(), x.end(), o + i * g.ndim());
            }
            return out;
          },
          "Node states, shape (*grid.shape, ndim): states[i, j, ...] is the state of node (i, j, "
          "...)")
      .def(py::self == py::self)
      .def("__repr__", &grid_repr);

  py::class_<PyTable>(m, "Table", "One value function on a grid. Call it on (n, ndim) states.")
      .def(py::init([](const Grid& grid, py::handle values, const std::string& metadata_json,
                       double outside_slope) {
             const auto a = float_array(values, grid.shape(), "values");
             TableSet set(grid, {});
             set.add({}, Table(grid, std::vector<double>(a.data(), a.data() + a.size()),
                               metadata_json));
             set.outside_slope = outside_slope;
             return PyTable{store_of(std::move(set)), 0};
           }),
           py::arg("grid"), py::arg("values"), py::arg("metadata_json") = "{}",
           py::arg("outside_slope") = 0.0,
           "A table from a float array of the grid's shape (copied once into hjtab's memory).")
      .def_property_readonly("grid", [](const PyTable& t) { return t.store->set.grid(); })
      .def_property(
          "values", &values_view, &set_values,
          "numpy view of the node values, shape grid.shape, no copy (read-only when mapped)")
      .def_property_readonly("metadata_json",
                             [](const PyTable& t) { return t.store->set.table(t.k).metadata_json; })
      .def_property_readonly("set_metadata_json",
                             [](const PyTable& t) { return t.store->set.metadata_json; })
      .def_property_readonly("situation", [](const PyTable& t) { return t.k; })
      .def_property_readonly("parameters",
                             [](const PyTable& t) { return parameters_of(*t.store, t.k); })
      .def_property_readonly("outside_slope",
                             [](const PyTable& t) { return t.store->set.outside_slope; })
      .def_property_readonly("read_only", [](const PyTable& t) { return t.store->read_only; })
      .def_property_readonly("source", [](const PyTable& t) { return t.store->source; })
      .def_property_readonly(
          "codec",
          [](const PyTable& t) -> py::object {
            const auto& e = t.store->encoded.at(t.k);
            if (!e) return py::none();
            return py::str(compress::codec_name(e->codec));
          },
          "The codec after hjtab.compress, else None")
      .def("__call__", &call_table, py::arg("points"),
           "Values at states: (n, ndim) -> (n,), (ndim,) -> float; the runtime's interpolation and "
           "out-of-domain policy (clamp, plus outside_slope x distance)")
      .def("grad", &grad_table, py::arg("points"),
           "Gradient of the multilinear interpolant: (n, ndim) -> (n, ndim)")
      .def(
          "copy",
          [](const PyTable& t) {
            return PyTable{store_of(t.store->materialize(t.k)), 0};
          },
          "A writable in-memory copy (values copied)")
      .def("__repr__", [](const PyTable& t) {
        return "Table(" + grid_repr(t.store->set.grid()) + ", situation " + std::to_string(t.k) +
               ")";
      });

  py::class_<PySet>(m, "TableSet",
                    "One table per typified situation on one grid, indexed by parameters.")
      .def(py::init([](const Grid& grid, std::vector<std::string> names,
                       const std::string& metadata_json, double outside_slope) {
             TableSet set(grid, std::move(names));
             set.metadata_json = metadata_json;
             set.outside_slope = outside_slope;
             return PySet{store_of(std::move(set))};
           }),
           py::arg("grid"), py::arg("parameter_names") = std::vector<std::string>{},
           py::arg("metadata_json") = "{}", py::arg("outside_slope") = 0.0)
      .def("add", &add_situation, py::arg("parameters"), py::arg("values"),
           py::arg("metadata_json") = "{}",
           "Adds a situation: parameter values (one per name) and a Table or a float array of the "
           "grid's shape")
      .def("__len__", [](const PySet& s) { return s.store->size(); })
      .def("__getitem__", &item, py::arg("key"),
           "set[k] by index; set[0.5], set[(0.5, 1.0)] or set[{'name': 0.5}] by exact parameter "
           "values")
      .def("__iter__",
           [](const PySet& s) {
             py::list l;
             for (std::size_t k = 0; k < s.store->size(); ++k) l.append(PyTable{s.store, k});
             return py::iter(l);
           })
      .def(
          "nearest",
          [](const PySet& s, std::vector<double> p) {
            if (p.size() != s.store->set.parameter_names().size())
              throw py::value_error("nearest: " + std::to_string(p.size()) +
                                    " parameter values, the set has " +
                                    std::to_string(s.store->set.parameter_names().size()));
            return PyTable{s.store, s.store->set.nearest(p)};
          },
          py::arg("parameters"), "The situation whose parameters are nearest (Euclidean)")
      .def_property_readonly("grid", [](const PySet& s) { return s.store->set.grid(); })
      .def_property_readonly("parameter_names",
                             [](const PySet& s) { return s.store->set.parameter_names(); })
      .def_property_readonly(
          "parameters",
          [](const PySet& s) {
            const auto& st = s.store->set;
            py::array_t<double> out(
                std::vector<py::ssize_t>{static_cast<py::ssize_t>(st.size()),
                                         static_cast<py::ssize_t>(st.parameter_names().size())});
            double* o = out.mutable_data();
            for (std::size_t k = 0; k < st.size(); ++k)
              for (std::size_t j = 0; j < st.parameter_names().size(); ++j)
                *o++ = st.parameters(k)[j];
            return out;
          },
          "(situations, parameters) array")
      .def_property_readonly("metadata_json",
                             [](const PySet& s) { return s.store->set.metadata_json; })
      .def_property(
          "outside_slope", [](const PySet& s) { return s.store->set.outside_slope; },
          [](PySet& s, double v) {
            if (s.store->read_only) throw py::value_error("outside_slope: the set is read-only");
            if (!std::isfinite(v) || v < 0)
              throw py::value_error("outside_slope: " + std::to_string(v) +
                                    ", expected a finite value >= 0");
            s.store->set.outside_slope = v;
          })
      .def_property_readonly("read_only", [](const PySet& s) { return s.store->read_only; })
      .def_property_readonly("source", [](const PySet& s) { return s.store->source; })
      .def("copy", [](const PySet& s) { return PySet{store_of(s.store->materialize())}; })
      .def("__repr__", [](const PySet& s) {
        return "TableSet(" + grid_repr(s.store->set.grid()) + ", " +
               std::to_string(s.store->size()) + " situations)";
      });
}

}  // namespace hjtab::python
