// Reads [model] name = "custom" (docs/spec.md "Custom models") into a CompiledModel, refusing
// bad input with one line that names the file and the field.
#include "hjtab/hjb/custom/spec_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/hjb/custom/analysis.hpp"
#include "hjtab/hjb/custom/compile.hpp"
#include "hjtab/hjb/custom/expr.hpp"
#include "hjtab/hjb/spec_fields.hpp"

namespace hjtab::hjb {

namespace {

using custom::ExprPtr;
using custom::Interval;

std::string list_of(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + ("\"" + n + "\"");
  return "[" + out + "]";
}

std::string number_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

bool identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// A name a variable may take: an identifier that is no function, `if` or `pi`, used once.
void check_name(Fields& f, const std::string& key, const std::string& name,
                std::vector<std::string>& taken) {
  if (!identifier(name))
    f.fail(key, "\"" + name + "\"", "a name of letters, digits and _ (not starting with a digit)");
  bool reserved = name == "pi" || name == "if";
  for (const auto& fn : custom::functions()) reserved |= name == fn.name;
  if (reserved) f.fail(key, "\"" + name + "\"", "a name that is no function, if or pi");
  if (std::find(taken.begin(), taken.end(), name) != taken.end())
    f.fail(key, "\"" + name + "\"", "a name used once among states, controls, disturbances and parameters");
  taken.push_back(name);
}

// controls = [{name, lo, hi, unit?}, ...]: lo == hi is allowed (a fixed input), lo > hi is not.
std::vector<CustomBox> read_boxes(Fields& f, const std::string& key, bool required,
                                  std::vector<std::string>& taken) {
  std::vector<CustomBox> out;
  const toml::array* a = f.array(key);
  if (!a || a->empty()) {
    if (required)
      f.fail(key, a ? "[]" : "nothing", "an array of {name = \"...\", lo = ..., hi = ...} tables");
    return out;
  }
  for (std::size_t k = 0; k < a->size(); ++k) {
    const std::string item = key + "[" + std::to_string(k) + "]";
    const toml::table* t = a->get(k)->as_table();
    if (!t) f.fail(item, Fields::show(*a->get(k)), "a table {name = \"...\", lo = ..., hi = ...}");
    Fields bf(*t, f.field(item), f.source());
    CustomBox b;
    b.name = bf.string("name", "");
    if (b.name.empty()) bf.fail("name", "nothing", "the name the dynamics use for it");
    check_name(bf, "name", b.name, taken);
    b.lo = bf.required_number("lo");
    b.hi = bf.required_number("hi");
    if (b.lo > b.hi)
      bf.fail("hi", number_text(b.hi),
              "a number >= lo = " + number_text(b.lo) + " (the box [lo, hi] is empty)");
    b.unit = bf.string("unit", "");
    bf.finish();
    out.push_back(b);
  }
  return out;
}

std::vector<std::string> read_states(Fields& f, const std::vector<Axis>& axes,
                                     std::vector<std::string>& taken) {
  const toml::array* a = f.array("states");
  std::vector<std::string> grid;
  for (const auto& ax : axes) grid.push_back(ax.name);
  const std::string expect = "the grid axes' names in order, " + list_of(grid);
  if (!a || a->empty()) f.fail("states", a ? "[]" : "nothing", expect);
  std::vector<std::string> states;
  for (std::size_t k = 0; k < a->size(); ++k) {
    if (!a->get(k)->is_string()) f.fail("states", Fields::show(*a), "an array of names");
    states.push_back(*a->get(k)->value<std::string>());
  }
  for (std::size_t k = 0; k < states.size(); ++k)
    check_name(f, "states[" + std::to_string(k) + "]", states[k], taken);
  for (const auto& s : states)
    if (std::find(grid.begin(), grid.end(), s) == grid.end())
      f.fail("states", list_of(states),
             expect + ": state \"" + s + "\" is missing from the grid (no grid.axes entry named \"" +
                 s + "\")");
  for (std::size_t k = 0; k < grid.size(); ++k)
    if (std::find(states.begin(), states.end(), grid[k]) == states.end())
      f.fail("states", list_of(states),
             expect + ": grid axis \"" + grid[k] + "\" (grid.axes[" + std::to_string(k) +
                 "]) has no state");
  if (states != grid)
    f.fail("states", list_of(states), expect + " (the same names, in another order)");
  return states;
}

// Every grid node (the translation axes at their first node: f ignores them) at the center and
// corners of the control and disturbance boxes: the first NaN or Inf found, named.
void check_finite(const CompiledModel& m, const std::vector<Axis>& axes, const std::string& source,
                  const std::string& path) {
  const CustomModelInfo& in = m.info;
  const std::size_t nx = in.states.size(), nd = in.disturbances.size();
  auto corners = [](const std::vector<CustomBox>& boxes) {
    std::vector<std::vector<double>> out;
    std::vector<double> mid;
    for (const auto& b : boxes) mid.push_back(0.5 * (b.lo + b.hi));
    out.push_back(mid);
    for (std::size_t c = 0; c < (std::size_t{1} << boxes.size()); ++c) {
      std::vector<double> v(boxes.size());
      for (std::size_t k = 0; k < boxes.size(); ++k) v[k] = (c >> k) & 1 ? boxes[k].hi : boxes[k].lo;
      out.push_back(v);
    }
    return out;
  };
  const auto us = corners(in.controls), ds = corners(in.disturbances);
  std::vector<std::size_t> n(nx);
  std::size_t layers = 1;
  for (std::size_t k = 0; k < nx; ++k) layers *= n[k] = in.translation[k] ? 1 : axes[k].n;
  std::vector<double> x(nx), dx(nx);
  std::vector<std::size_t> idx(nx);
  for (std::size_t l = 0; l < layers; ++l) {
    std::size_t rest = l;
    for (std::size_t k = nx; k-- > 0;) idx[k] = rest % n[k], rest /= n[k], x[k] = axes[k].coordinate(idx[k]);
    for (const auto& u : us)
      for (const auto& d : ds) {
        m.dynamics(x.data(), u.data(), nd ? d.data() : nullptr, dx.data());
        for (std::size_t i = 0; i < nx; ++i) {
          if (std::isfinite(dx[i])) continue;
          std::size_t node = 0;
          for (std::size_t k = 0; k < nx; ++k) node = node * axes[k].n + idx[k];
          auto show = [](const std::vector<CustomBox>& b, const std::vector<double>& v) {
            std::string s;
            for (std::size_t k = 0; k < b.size(); ++k)
              s += (k ? ", " : "") + b[k].name + " = " + number_text(v[k]);
            return s;
          };
          std::string at;
          for (std::size_t k = 0; k < nx; ++k)
            at += (k ? ", " : "") + in.states[k].name + " = " + number_text(x[k]);
          throw Error(ErrorCode::kInvalidSpec,
                      source + ": field '" + path + ".dynamics." + in.states[i].name + "': gives " +
                          (std::isnan(dx[i]) ? "NaN" : "Inf") + " at grid node " +
                          std::to_string(node) + " (" + at + ") with " + show(in.controls, u) +
                          (nd ? "; " + show(in.disturbances, d) : "") +
                          ", expected finite dynamics on every grid node");
        }
      }
  }
}

}  // namespace

CompiledModel read_custom_model(const toml::table& model, const std::vector<Axis>& axes,
                                const std::string& source, const std::string& path) {
  Fields f(model, path, source);
  const std::string name = f.string("name", "");
  if (name != "custom") f.fail("name", "\"" + name + "\"", "\"custom\"");
  CompiledModel m;
  CustomModelInfo& in = m.info;
  std::vector<std::string> taken;
  const std::vector<std::string> states = read_states(f, axes, taken);
  for (std::size_t k = 0; k < states.size(); ++k)
    in.states.push_back({states[k], axes[k].unit, axes[k].lo, axes[k].hi});
  in.controls = read_boxes(f, "controls", true, taken);
  in.disturbances = read_boxes(f, "disturbances", false, taken);
  if (const toml::table* t = f.table("parameters")) {
    Fields pf(*t, f.field("parameters"), source);
    for (const auto& [k, v] : *t) {
      const std::string key(k.str());
      check_name(pf, key, key, taken);
      in.parameter_names.push_back(key);
      in.parameter_values.push_back(pf.required_number(key));
    }
  }
  custom::Names names{states, {}, {}, in.parameter_names};
  for (const auto& b : in.controls) names.controls.push_back(b.name);
  for (const auto& b : in.disturbances) names.disturbances.push_back(b.name);

  const toml::table* dt = f.table("dynamics");
  if (!dt) f.fail("dynamics", "nothing", "a table {state = \"expression\"} with one entry per state " + list_of(states));
  Fields df(*dt, f.field("dynamics"), source);
  for (const auto& [k, v] : *dt)
    if (std::find(states.begin(), states.end(), std::string(k.str())) == states.end())
      df.fail(std::string(k.str()), Fields::show(v),
              "one entry per state " + list_of(states) + ": \"" + std::string(k.str()) +
                  "\" is not a state");
  std::vector<ExprPtr> trees;
  for (const auto& s : states) {
    const toml::node* n = df.node(s);
    if (!n) df.fail(s, "nothing", "the expression of d" + s + "/dt (every state needs one)");
    if (!n->is_string()) df.fail(s, Fields::show(*n), "a string, e.g. \"v*cos(psi)\"");
    in.dynamics.push_back(*n->value<std::string>());
    trees.push_back(custom::parse(in.dynamics.back(), names,
                                  source + ": field '" + df.field(s) + "'"));
  }
  const bool user_k_f = f.has("lipschitz_bound"), user_k = f.has("speed_bound");
  const double k_f = f.number("lipschitz_bound", 0.0, 0.0);
  const double k = f.number("speed_bound", 0.0, 0.0);
  if (const toml::node* n = f.node("se2")) {
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3) f.fail("se2", Fields::show(*n), "three state names [x, y, heading]");
    for (std::size_t j = 0; j < 3; ++j) {
      const auto s = a->get(j)->value<std::string>();
      const auto it = s ? std::find(states.begin(), states.end(), *s) : states.end();
      if (it == states.end()) f.fail("se2", Fields::show(*n), "three state names of " + list_of(states));
      in.se2_axes[j] = static_cast<int>(it - states.begin());
    }
  }
  f.finish();

  const custom::Dependencies dep =
      custom::dependencies(trees, states.size(), in.controls.size(), in.disturbances.size());
  for (std::size_t j = 0; j < states.size(); ++j) in.translation.push_back(!dep.states[j]);
  in.affine_in_u = custom::affine_in(trees, custom::VarKind::kControl);
  in.affine_in_d = custom::affine_in(trees, custom::VarKind::kDisturbance);
  const custom::LoadedModel lib =
      custom::compile_and_load(custom::generate_c(trees), source + ": field '" + path + "'");
  m.f = lib.f;
  m.library = lib.library;
  in.source_hash = lib.hash;
  check_finite(m, axes, source, path);
  std::vector<Interval> bx, bu, bd;
  for (const auto& b : in.states) bx.push_back({b.lo, b.hi});
  for (const auto& b : in.controls) bu.push_back({b.lo, b.hi});
  for (const auto& b : in.disturbances) bd.push_back({b.lo, b.hi});
  if (!(user_k_f && user_k)) {
    const custom::Bounds bounds = custom::derive_bounds(
        custom::bound_problem(trees, bx, bu, bd, in.parameter_values));
    in.lipschitz_bound = bounds.lipschitz;
    in.speed_bound = bounds.speed;
  }
  if (user_k_f) in.lipschitz_bound = k_f;
  if (user_k) in.speed_bound = k;
  in.bounds_from_user = user_k_f || user_k;
  if (!std::isfinite(in.speed_bound))
    f.fail("speed_bound", "nothing (|f| has no finite bound on the grid box x control box)",
           "speed_bound = K with |f| <= K on the grid box, or dynamics bounded there");
  if (!std::isfinite(in.lipschitz_bound))
    f.fail("lipschitz_bound",
           "nothing (df/dx has no finite bound on the grid box x control box)",
           "lipschitz_bound = K_f, or dynamics with bounded derivatives there");

  return m;
}

CompiledModel read_custom_model_spec(const toml::table& root, const toml::table& model,
                                     const std::string& source) {
  std::vector<Axis> axes;
  if (const toml::table* g = root["grid"].as_table())
    if (const toml::array* a = (*g)["axes"].as_array())
      for (std::size_t k = 0; k < a->size(); ++k) {
        const toml::table* t = a->get(k)->as_table();
        if (!t) continue;
        Axis ax;
        ax.name = (*t)["name"].value_or(std::string("x").append(std::to_string(k)));
        ax.lo = (*t)["lo"].value_or(0.0);
        ax.hi = (*t)["hi"].value_or(1.0);
        ax.periodic = (*t)["periodic"].value_or(false);
        ax.n = static_cast<std::size_t>(std::max<std::int64_t>((*t)["n"].value_or(std::int64_t{2}), 1));
        ax.unit = (*t)["unit"].value_or(std::string());
        axes.push_back(ax);
      }
  return read_custom_model(model, axes, source, "model");
}

std::string custom_model_json(const CustomModelInfo& in) {
  using nlohmann::json;
  auto boxes = [](const std::vector<CustomBox>& bs) {
    json a = json::array();
    for (const auto& b : bs) {
      json o = {{"name", b.name}, {"lo", b.lo}, {"hi", b.hi}};
      if (!b.unit.empty()) o["unit"] = b.unit;
      a.push_back(o);
    }
    return a;
  };
  json spec = {{"name", "custom"}, {"controls", boxes(in.controls)}};
  json states = json::array(), dynamics = json::object(), params = json::object();
  for (std::size_t k = 0; k < in.states.size(); ++k) {
    states.push_back(in.states[k].name);
    dynamics[in.states[k].name] = in.dynamics[k];
  }
  for (std::size_t k = 0; k < in.parameter_names.size(); ++k)
    params[in.parameter_names[k]] = in.parameter_values[k];
  spec["states"] = states;
  spec["dynamics"] = dynamics;
  if (!in.disturbances.empty()) spec["disturbances"] = boxes(in.disturbances);
  if (!in.parameter_names.empty()) spec["parameters"] = params;
  if (in.bounds_from_user) {
    spec["lipschitz_bound"] = in.lipschitz_bound;
    spec["speed_bound"] = in.speed_bound;
  }
  json translation = json::array();
  for (std::size_t k = 0; k < in.states.size(); ++k)
    if (in.translation[k]) translation.push_back(in.states[k].name);
  if (in.se2_axes[0] >= 0) {
    json se2 = json::array();
    for (int a : in.se2_axes) se2.push_back(in.states[static_cast<std::size_t>(a)].name);
    spec["se2"] = se2;
  }
  json derived = {{"translation_axes", translation},
                  {"affine_in_controls", in.affine_in_u},
                  {"affine_in_disturbances", in.affine_in_d},
                  {"lipschitz_bound", in.lipschitz_bound},
                  {"speed_bound", in.speed_bound},
                  {"bounds_from_user", in.bounds_from_user},
                  {"source_hash", in.source_hash}};
  return json{{"spec", spec}, {"derived", derived}}.dump();
}

}  // namespace hjtab::hjb
