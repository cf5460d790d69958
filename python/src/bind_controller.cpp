// hjtab.Controller: the onboard AS-MPC / RAS-MPC controller (hjt_controller.h) over a .hjt
// loaded with a CLOUD section; each step is exactly hjt_asmpc_step.
#include <pybind11/stl.h>

#include <memory>
#include <optional>

#include "arrays.hpp"
#include "bindings.hpp"
#include "hjtab/error.hpp"
#include "hjtab/hjt_layout.h"  // HJT_CLOUD_SE2 (hjtab.h no longer brings the layout)

namespace hjtab::python {

namespace {

struct ControlStep {
  hjt_asmpc_out out{};
  std::size_t state_dim = 0;
};

struct Controller {
  StorePtr store;
  std::unique_ptr<hjt_controller, void (*)(hjt_controller*)> ctrl{nullptr, &hjt_controller_destroy};
  hjt_cloud_info info{};
  std::size_t table_ndim = 0;

  void check(hjt_status s, const std::string& what) const {
    if (s < 0)
      throw Error(ErrorCode::kInvalidArgument,
                  store->source + ": " + what + ": " + hjt_status_message(s));
  }
  std::vector<double> state(py::handle obj) const {
    bool single = false;
    const auto a = points_array(obj, info.state_dim, "state", single);
    if (!single)
      throw py::value_error("state: expected shape (" + std::to_string(info.state_dim) + ",)");
    return {a.data(), a.data() + info.state_dim};
  }
};

py::array vec(const double* p, std::size_t n) {
  return py::array_t<double>(static_cast<py::ssize_t>(n), p);
}

uint32_t interp_of(const std::string& s) {
  if (s == "multilinear") return HJT_INTERP_MULTILINEAR;
  if (s == "simplex") return HJT_INTERP_SIMPLEX;
  throw py::value_error("interpolation: '" + s + "', expected 'multilinear' or 'simplex'");
}

uint32_t situation_mode_of(const std::string& s) {
  if (s == "nearest") return HJT_SITUATION_NEAREST;
  if (s == "interpolated") return HJT_SITUATION_INTERPOLATED;
  throw py::value_error("situation_mode: '" + s + "', expected 'nearest' or 'interpolated'");
}

std::vector<hjt_obstacle> obstacles_of(const std::vector<std::vector<double>>& list) {
  std::vector<hjt_obstacle> o;
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (list[k].size() != 3)
      throw py::value_error("obstacles[" + std::to_string(k) + "]: expected (x, y, radius), got " +
                            std::to_string(list[k].size()) + " numbers");
    o.push_back({list[k][0], list[k][1], list[k][2]});
  }
  return o;
}

void set_obstacles(Controller& c, const std::vector<std::vector<double>>& list) {
  const auto o = obstacles_of(list);
  c.check(
      hjt_controller_set_obstacles(c.ctrl.get(), o.data(), static_cast<std::uint32_t>(o.size())),
      "set_obstacles (" + std::to_string(o.size()) +
          " obstacles; max_obstacles reserves the room)");
}

std::unique_ptr<Controller> make(
    py::handle table, std::uint32_t cloud, const std::string& interpolation,
    const std::string& situation_mode, std::optional<std::vector<std::uint32_t>> table_axes,
    double value_weight, double cost_weight, std::uint32_t max_obstacles, double obstacle_weight,
    double safety_distance, std::optional<std::vector<double>> ras_weights,
    std::optional<std::vector<std::vector<double>>> obstacles, double ras_dead_band) {
  const Target t = target_of(table, "Controller");
  if (!t.store->runtime)
    throw Error(ErrorCode::kInvalidArgument,
                "Controller: the table is not a loaded .hjt; save it, add a cloud with `hjtab "
                "cloud`, and hjtab.load it");
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.cloud = cloud;
  o.interpolation = interp_of(interpolation);
  o.situation_mode = situation_mode_of(situation_mode);
  o.situation =
      t.situation == static_cast<std::size_t>(-1) ? 0 : static_cast<std::uint32_t>(t.situation);
  if (table_axes) {
    if (table_axes->size() > HJT_MAX_DIMS) throw py::value_error("table_axes: more than 8 entries");
    o.table_axes_count = static_cast<std::uint32_t>(table_axes->size());
    std::copy(table_axes->begin(), table_axes->end(), o.table_axes);
  }
  o.value_weight = value_weight;
  o.cost_weight = cost_weight;
  o.max_obstacles = max_obstacles;
  o.obstacle_weight = obstacle_weight;
  o.safety_distance = safety_distance;
  o.ras_dead_band = ras_dead_band;
  if (ras_weights) {
    if (ras_weights->size() > HJT_MAX_DIMS)
      throw py::value_error("ras_weights: more than 8 entries");
    std::copy(ras_weights->begin(), ras_weights->end(), o.ras_weights);
  }
  auto c = std::make_unique<Controller>();
  c->store = t.store;
  hjt_status st = HJT_OK;
  c->ctrl.reset(hjt_controller_create(t.store->runtime.get(), &o, &st));
  if (!c->ctrl) c->check(st == HJT_OK ? HJT_ERR_ARGUMENT : st, "controller");
  hjt_controller_cloud(c->ctrl.get(), &c->info);
  c->table_ndim = t.store->set.grid().ndim();
  if (obstacles) set_obstacles(*c, *obstacles);
  return c;
}

}  // namespace

void register_controller(py::module_& m) {
  py::class_<ControlStep>(m, "ControlStep", "The result of Controller.step (hjt_asmpc_out)")
      .def_property_readonly(
          "control", [](const ControlStep& s) { return vec(s.out.control, s.out.control_dim); },
          "The control to apply now (the first segment's)")
      .def_property_readonly(
          "controls",
          [](const ControlStep& s) {
            py::array_t<double> a(std::vector<py::ssize_t>{s.out.segment_count, s.out.control_dim});
            std::copy(s.out.controls,
                      s.out.controls + std::size_t{s.out.segment_count} * s.out.control_dim,
                      a.mutable_data());
            return a;
          },
          "(segments, control_dim): every segment's control")
      .def_property_readonly(
          "predicted", [](const ControlStep& s) { return vec(s.out.predicted, s.state_dim); },
          "z*: the chosen point of the attainable set, at t + horizon")
      .def_property_readonly("start",
                             [](const ControlStep& s) { return vec(s.out.start, s.state_dim); })
      .def_property_readonly(
          "value", [](const ControlStep& s) { return s.out.value; },
          "J at z*: weighted running cost + V + penalties")
      .def_property_readonly("running_cost",
                             [](const ControlStep& s) { return s.out.running_cost; })
      .def_property_readonly("table_value", [](const ControlStep& s) { return s.out.table_value; })
      .def_property_readonly("penalty", [](const ControlStep& s) { return s.out.penalty; })
      .def_property_readonly("point", [](const ControlStep& s) { return s.out.point; })
      .def_property_readonly("cloud", [](const ControlStep& s) { return s.out.cloud; })
      .def_property_readonly(
          "outside", [](const ControlStep& s) { return s.out.status == HJT_OUTSIDE; },
          "True when z* lies outside the table's box")
      .def("__repr__", [](const ControlStep& s) {
        return "ControlStep(value=" + std::to_string(s.out.value) +
               ", point=" + std::to_string(s.out.point) + ")";
      });

  py::class_<Controller>(
      m, "Controller",
      "Attainable-set MPC over a loaded .hjt with a CLOUD section (hjt_controller.h)")
      .def(py::init(&make), py::arg("table"), py::kw_only(), py::arg("cloud") = 0,
           py::arg("interpolation") = "multilinear", py::arg("situation_mode") = "nearest",
           py::arg("table_axes") = py::none(), py::arg("value_weight") = 1.0,
           py::arg("cost_weight") = 1.0, py::arg("max_obstacles") = 16,
           py::arg("obstacle_weight") = 10.0, py::arg("safety_distance") = 0.5,
           py::arg("ras_weights") = py::none(), py::arg("obstacles") = py::none(),
           py::arg("ras_dead_band") = 0.0,
           "table: a Table (its situation is used) or TableSet from hjtab.load of a .hjt with a "
           "cloud")
      .def(
          "step",
          [](const Controller& c, py::handle state) {
            const auto x = c.state(state);
            ControlStep s;
            s.state_dim = c.info.state_dim;
            c.check(hjt_asmpc_step(c.ctrl.get(), x.data(), &s.out), "step");
            return s;
          },
          py::arg("state"),
          "One AS-MPC step from a state (state_dim,): control, predicted state and value")
      .def(
          "substep",
          [](const Controller& c, const ControlStep& plan, std::uint32_t i, py::handle state) {
            const auto x = c.state(state);
            hjt_ras_out r{};
            c.check(hjt_rasmpc_substep(c.ctrl.get(), &plan.out, i, x.data(), &r), "substep");
            py::dict d;
            d["control"] = vec(r.control, c.info.control_dim);
            d["alphabet_index"] = r.alphabet_index;
            d["target"] = vec(r.target, c.info.state_dim);
            d["miss"] = r.miss;
            return d;
          },
          py::arg("plan"), py::arg("i"), py::arg("state"),
          "RAS-MPC sub-step i (1..ras_steps) of a plan")
      .def(
          "value",
          [](const Controller& c, py::handle state) {
            const auto x = c.state(state);
            double v = 0.0;
            c.check(hjt_controller_value(c.ctrl.get(), x.data(), &v), "value");
            return v;
          },
          py::arg("state"), "The table value the controller uses at a state (no penalties)")
      .def(
          "attainable",
          [](const Controller& c, py::handle state) {
            const auto x = c.state(state);
            py::array_t<double> a(std::vector<py::ssize_t>{c.info.point_count, c.info.state_dim});
            c.check(hjt_controller_attainable(c.ctrl.get(), x.data(), a.mutable_data(),
                                              std::uint64_t{c.info.point_count} * c.info.state_dim),
                    "attainable");
            return a;
          },
          py::arg("state"),
          "The attainable set the step scores: the cloud moved to a state, (points, state_dim)")
      .def(
          "set_params",
          [](Controller& c, std::vector<double> p) {
            const auto want = hjt_param_count(c.store->runtime.get());
            if (p.size() != want)
              throw py::value_error("set_params: " + std::to_string(p.size()) +
                                    " values, the table has " + std::to_string(want) +
                                    " parameters");
            const hjt_status s = hjt_controller_set_params(c.ctrl.get(), p.data());
            c.check(s, "set_params");
            return s == HJT_OK;
          },
          py::arg("parameters"),
          "Picks (or blends) situations for sensed parameters; False when a parameter lay outside "
          "the swept range and was clamped to it")
      .def(
          "set_situation",
          [](Controller& c, std::uint32_t k) {
            c.check(hjt_controller_set_situation(c.ctrl.get(), k),
                    "set_situation " + std::to_string(k));
          },
          py::arg("situation"))
      .def("set_obstacles", &set_obstacles, py::arg("obstacles"),
           "Replaces the obstacles: [(x, y, radius), ...]")
      .def_property_readonly(
          "info",
          [](const Controller& c) {
            py::dict d;
            d["state_dim"] = c.info.state_dim;
            d["control_dim"] = c.info.control_dim;
            d["point_count"] = c.info.point_count;
            d["segment_count"] = c.info.segment_count;
            d["alphabet_size"] = c.info.alphabet_size;
            d["ras_steps"] = c.info.ras_steps;
            d["cloud_count"] = c.info.cloud_count;
            d["horizon"] = c.info.horizon;
            d["se2"] = c.info.flags == HJT_CLOUD_SE2;
            return d;
          },
          "Shape of the cloud (hjt_cloud_info)");
}

}  // namespace hjtab::python
