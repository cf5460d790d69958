// hjtab.build: a spec (TOML text, or a dict turned into the same TOML) solved situation by
// situation as `hjtab build` does, with the GIL released and progress reported to Python.
#include <omp.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <toml++/toml.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "hjtab/error.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/pipeline/build.hpp"

namespace hjtab::python {

namespace {

toml::array to_toml_array(py::handle seq, const std::string& where);

// One Python value as a TOML node; `where` is the key path, for the message.
std::unique_ptr<toml::node> to_toml(py::handle v, const std::string& where);

toml::table to_toml_table(py::handle obj, const std::string& where) {
  toml::table t;
  for (auto [key, value] : py::reinterpret_borrow<py::dict>(obj)) {
    if (!py::isinstance<py::str>(key))
      throw py::value_error("spec" + (where.empty() ? "" : " '" + where + "'") + ": key " +
                            py::repr(key).cast<std::string>() + " is not a string");
    const std::string k = key.cast<std::string>();
    const std::string path = where.empty() ? k : where + "." + k;
    if (value.is_none()) continue;  // None: leave the key out (its default applies)
    if (py::isinstance<py::dict>(value))
      t.insert_or_assign(k, to_toml_table(value, path));
    else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value) ||
             py::isinstance<py::array>(value))
      t.insert_or_assign(k, to_toml_array(value, path));
    else {
      auto n = to_toml(value, path);
      if (auto* s = n->as_string())
        t.insert_or_assign(k, s->get());
      else if (auto* i = n->as_integer())
        t.insert_or_assign(k, i->get());
      else if (auto* f = n->as_floating_point())
        t.insert_or_assign(k, f->get());
      else if (auto* b = n->as_boolean())
        t.insert_or_assign(k, b->get());
    }
  }
  return t;
}

std::unique_ptr<toml::node> to_toml(py::handle v, const std::string& where) {
  const auto numbers = py::module_::import("numbers");
  if (py::isinstance<py::bool_>(v) || py::isinstance(v, py::module_::import("numpy").attr("bool_")))
    return std::make_unique<toml::value<bool>>(v.cast<bool>());
  if (py::isinstance(v, numbers.attr("Integral")))
    return std::make_unique<toml::value<std::int64_t>>(v.cast<std::int64_t>());
  if (py::isinstance(v, numbers.attr("Real")))
    return std::make_unique<toml::value<double>>(v.cast<double>());
  if (py::isinstance<py::str>(v))
    return std::make_unique<toml::value<std::string>>(v.cast<std::string>());
  throw py::value_error("spec '" + where + "': " + py::repr(v).cast<std::string>() + " (" +
                        py::str(py::type::of(v)).cast<std::string>() +
                        ") has no TOML form; use numbers, strings, booleans, lists and dicts");
}

toml::array to_toml_array(py::handle seq, const std::string& where) {
  py::object items = py::reinterpret_borrow<py::object>(seq);
  if (py::isinstance<py::array>(items)) items = items.attr("tolist")();
  toml::array a;
  std::size_t i = 0;
  for (auto v : items) {
    const std::string path = where + "[" + std::to_string(i++) + "]";
    if (py::isinstance<py::dict>(v))
      a.push_back(to_toml_table(v, path));
    else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) ||
             py::isinstance<py::array>(v))
      a.push_back(to_toml_array(v, path));
    else {
      auto n = to_toml(v, path);
      if (auto* s = n->as_string())
        a.push_back(s->get());
      else if (auto* k = n->as_integer())
        a.push_back(k->get());
      else if (auto* f = n->as_floating_point())
        a.push_back(f->get());
      else if (auto* b = n->as_boolean())
        a.push_back(b->get());
    }
  }
  return a;
}

std::string spec_to_toml(const py::dict& spec) {
  std::ostringstream s;
  s << to_toml_table(spec, "");
  return s.str();
}

// Calls the Python progress callback with the GIL held, at most every 50 ms; a Python error
// (or Ctrl-C) is kept and raised when the situation's solve returns.
struct Progress {
  py::object on_sweep;
  std::size_t k = 0, total = 0;
  std::chrono::steady_clock::time_point last{};
  std::optional<py::error_already_set> error;

  static void call(void* self, std::size_t sweep, double residual) {
    static_cast<Progress*>(self)->show(sweep, residual);
  }
  void show(std::size_t sweep, double residual) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(50)) return;
    last = now;
    py::gil_scoped_acquire gil;
    if (error) return;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!on_sweep.is_none()) on_sweep(k, total, sweep, residual);
    } catch (py::error_already_set& e) {
      error = std::move(e);
    }
  }
};

PySet build(const std::string& text, const std::string& source,
            const std::vector<std::string>& overrides, int threads, py::object on_sweep,
            py::object on_done) {
  if (threads < 0)
    throw Error(ErrorCode::kInvalidArgument,
                "threads must be >= 1 (got " + std::to_string(threads) + ")");
  const int threads_before = omp_get_max_threads();
  if (threads > 0) omp_set_num_threads(threads);
  struct Restore {
    int n;
    ~Restore() { omp_set_num_threads(n); }
  } restore{threads_before};

  // The pipeline's steps without checkpoints (no output file): plan, solve, assemble in memory.
  const pipeline::Build b(hjb::plan_build(text, source, overrides), {{}, false, false, threads, {}});
  const hjb::BuildPlan& plan = b.plan();
  Progress progress;
  progress.on_sweep = std::move(on_sweep);
  progress.total = plan.situations.size();
  std::vector<Table> tables(plan.situations.size());
  for (std::size_t k = 0; k < plan.situations.size(); ++k) {
    progress.k = k;
    {
      py::gil_scoped_release release;
      tables[k] = b.solve(k, {&progress, &Progress::call});  // stamped as `hjtab build` does
    }
    if (progress.error) throw std::move(*progress.error);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();  // Ctrl-C between situations
    if (!on_done.is_none()) on_done(k, plan.situations.size(), tables[k].metadata_json);
  }
  TableSet set = b.assemble(std::move(tables));
  return PySet{store_of(std::move(set))};
}

}  // namespace

void register_build(py::module_& m) {
  m.def("spec_to_toml", &spec_to_toml, py::arg("spec"),
        "The TOML text of a spec given as a dict with the keys of docs/spec.md (None values left "
        "out)");
  m.def("_build", &build, py::arg("text"), py::arg("source"), py::arg("overrides"),
        py::arg("threads"), py::arg("on_sweep"), py::arg("on_done"),
        "Low-level build of spec TOML text; use hjtab.build");
}

}  // namespace hjtab::python
