// A table against its scenario: model (through hjb's model reader), axes and units, cloud.
#include "hjtab/sim/table_check.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <variant>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/text_checks.hpp"
#include "hjtab/hjb/model_params.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/hjt_controller.h"
#include "hjtab/sim/dynamic_table.hpp"

namespace hjtab::sim {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

template <std::size_t N>
std::string list(const std::array<double, N>& a) {
  std::string s = "[";
  for (std::size_t i = 0; i < N; ++i) s += (i ? ", " : "") + num(a[i]);
  return s + "]";
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); }

struct Check {
  const Scenario& sc;
  const std::string& table;
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(ErrorCode::kInvalidArgument,
                table + ": does not fit the scenario " + sc.source.string() + ": " + what);
  }
};

// The stored [model] (the set's metadata keeps its spec's tables but the grid) against
// [table.model].
void check_model(const Check& c, const hjt_table* t) {
  const std::string text = formats::metadata_text(t, c.table);  // plain or zstd (compressed files)
  formats::check_json_depth(text, c.table + ": METADATA");
  const nlohmann::json meta = nlohmann::json::parse(text, nullptr, false);
  const nlohmann::json* set =
      meta.is_object() && meta.contains("metadata") ? &meta["metadata"] : nullptr;
  if (!set || !set->is_object() || !set->contains("model") || !(*set)["model"].is_object())
    c.fail("its metadata keeps no [model] table (a table of `hjtab build` keeps its spec's)");
  const hjb::AnyModel tm = hjb::model_from_json((*set)["model"], c.table + " (stored spec)");
  const std::string name = std::visit([](const auto& m) { return std::string(m.kName); }, tm);
  if (tm.index() != c.sc.model.index())
    c.fail("its model is '" + name + "', the scenario's [table.model] is '" + model_name(c.sc) +
           "' (the plant flies that model's controls)");
  std::visit(
      [&](const auto& want) {
        using M = std::decay_t<decltype(want)>;
        const M& got = std::get<M>(tm);
        const auto glo = got.control_lower(), ghi = got.control_upper();
        const auto wlo = want.control_lower(), whi = want.control_upper();
        for (std::size_t k = 0; k < M::kControlDim; ++k)
          if (!same(glo[k], wlo[k]) || !same(ghi[k], whi[k]))
            c.fail("its " + name + " has " + std::string(M::kControlNames[k]) + " in [" +
                   num(glo[k]) + ", " + num(ghi[k]) + "], the scenario's [table.model] [" +
                   num(wlo[k]) + ", " + num(whi[k]) + "]");
        if constexpr (requires { want.current; }) {
          if (!same(got.current[0], want.current[0]) || !same(got.current[1], want.current[1]))
            c.fail("its " + name + " has current " + list(got.current) +
                   ", the scenario's [table.model] " + list(want.current));
        }
      },
      c.sc.model);
}

// Axes: as [table.grid] declares them, and in the units the plant integrates.
void check_axes(const Check& c, const hjt_table* t) {
  const Grid grid = hjb::plan_build(c.sc.table_toml, c.sc.source.string() + " [table]").grid;
  const uint32_t n = hjt_ndim(t);
  if (n != grid.ndim())
    c.fail("it has " + std::to_string(n) + " axes, the scenario's [table.grid] " +
           std::to_string(grid.ndim()));
  static const char* const kPlantUnit[6] = {"m", "m", "rad", "m/s", "m/s", "rad/s"};  // x..r
  for (uint32_t k = 0; k < n; ++k) {
    hjt_axis_info a;
    hjt_axis(t, k, &a);
    const Axis& w = grid.axis(k);
    const std::string at = "axis " + std::to_string(k) + " ";
    if (a.name != w.name)
      c.fail(at + "is '" + a.name + "', the scenario's [table.grid] axis is '" + w.name + "'");
    if (a.unit != w.unit)
      c.fail(at + "'" + a.name + "' is in '" + a.unit + "', the scenario's [table.grid] in '" +
             w.unit + "'");
    if (k < 6 && *a.unit && std::string(a.unit) != kPlantUnit[k])
      c.fail(at + "'" + a.name + "' is in '" + a.unit + "', the plant's state is in " +
             kPlantUnit[k]);
    if ((a.periodic != 0) != w.periodic)
      c.fail(at + "'" + a.name + "' is " + (a.periodic ? "" : "not ") +
             "periodic, the scenario's [table.grid] axis is " + (w.periodic ? "" : "not ") +
             "periodic");
  }
}

// The first CLOUD section against [controller]: the step the controller scores.
void check_cloud(const Check& c, const hjt_table* t) {
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  hjt_status st;
  std::unique_ptr<hjt_controller, void (*)(hjt_controller*)> ctrl(hjt_controller_create(t, &o, &st),
                                                                  hjt_controller_destroy);
  if (!ctrl) c.fail(std::string("its cloud: ") + hjt_status_message(st));
  hjt_cloud_info info;
  hjt_controller_cloud(ctrl.get(), &info);
  const bool six = dynamic_table(c.sc);
  if (info.state_dim != (six ? 6u : 3u) || info.control_dim != 2)
    c.fail("its cloud has " + std::to_string(info.state_dim) + " states and " +
           std::to_string(info.control_dim) + " controls, the plant flies " +
           (six ? "6 (x, y, psi, u, v, r) and 2 (thrust, moment)"
                : "3 (x, y, psi) and 2 (speed, turn rate)"));
  if (!same(info.horizon, c.sc.horizon))
    c.fail("its cloud's horizon is " + num(info.horizon) + " s, [controller] horizon " +
           num(c.sc.horizon) + " s");
  std::size_t controls = 1;
  for (auto l : c.sc.levels) controls *= l;
  if (info.alphabet_size != controls)
    c.fail("its cloud has " + std::to_string(info.alphabet_size) +
           " controls, [controller] levels " + std::to_string(c.sc.levels[0]) + " x " +
           std::to_string(c.sc.levels[1]) + " = " + std::to_string(controls));
}

}  // namespace

void check_plant(const Scenario& sc) {
  if (!dynamic_table(sc)) return;  // kinematic tables fly either plant (auv3dof: inner loop)
  const std::string at = sc.source.string() + ": ";
  if (sc.plant != "auv3dof")
    throw Error(ErrorCode::kInvalidSpec,
                at + "[table.model] 'auv3dof' (6-D: thrust and moment) flies on simulation.plant "
                     "= \"auv3dof\" only; the plant is '" + sc.plant +
                    "', which has no body velocities and would read the thrust as a speed");
  const auto& m = std::get<hjb::Auv3dof>(sc.model);
  const std::array<const char*, 2> names{"tau_u", "tau_r"};
  const std::array<std::array<double, 2>, 2> table{m.tau_u, m.tau_r}, plant{sc.auv.tau_u, sc.auv.tau_r};
  for (std::size_t k = 0; k < 2; ++k)
    if (table[k][0] < plant[k][0] - 1e-12 || table[k][1] > plant[k][1] + 1e-12)
      throw Error(ErrorCode::kInvalidSpec,
                  at + "[table.model] " + names[k] + " = " + list(table[k]) +
                      " is not inside the plant's [plant] " + names[k] + " = " + list(plant[k]) +
                      " (the controller's forces reach the plant as they are)");
}

void check_table(const Scenario& sc, const hjt_table* table, const std::string& table_name) {
  const Check c{sc, table_name};
  check_plant(sc);
  check_model(c, table);
  check_axes(c, table);
  check_cloud(c, table);
}

}  // namespace hjtab::sim
