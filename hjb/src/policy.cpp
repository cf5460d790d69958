// Optimal feedback from a solved table: central-difference gradients, and the model, its control
// set and its target rebuilt from the spec that `hjtab build` keeps in the set's metadata.
#include "hjtab/hjb/policy.hpp"

#include <toml++/toml.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "hjtab/error.hpp"
#include "spec/json_toml.hpp"
#include "hjtab/hjb/custom/custom_model.hpp"
#include "hjtab/hjb/custom/spec_reader.hpp"
#include "hjtab/hjb/levelset/custom_model.hpp"
#include "hjtab/hjb/levelset/spec.hpp"
#include "hjtab/hjb/model_params.hpp"
#include "hjtab/hjb/semi_lagrangian.hpp"

namespace hjtab::hjb {
namespace {

using nlohmann::json;

Error bad(const std::string& source, const std::string& what) {
  return Error(ErrorCode::kInvalidArgument, source + ": " + what);
}

// Puts `v` at a sweep key such as "problem.target.center[0]" (the path syntax of [[sweep]] keys).
void set_path(json& root, const std::string& key, double v, const std::string& source) {
  json* node = &root;
  std::size_t i = 0;
  while (i < key.size()) {
    if (key[i] == '.') {
      ++i;
    } else if (key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos) throw bad(source, "sweep key '" + key + "' has no ']'");
      const std::size_t k = std::stoul(key.substr(i + 1, close - i - 1));
      if (!node->is_array() || k >= node->size())
        throw bad(source, "sweep key '" + key + "': no element " + std::to_string(k) +
                              " in the stored spec");
      node = &(*node)[k];
      i = close + 1;
    } else {
      const std::size_t end = key.find_first_of(".[", i);
      node = &(*node)[key.substr(i, end == std::string::npos ? end : end - i)];
      i = end == std::string::npos ? key.size() : end;
    }
  }
  // An integer field stays an integer (counts), as the build wrote it.
  if (node->is_number_integer() && v == std::floor(v))
    *node = static_cast<std::int64_t>(v);
  else
    *node = v;
}

// The situation's spec: the set's metadata with each named parameter at its sweep key.
json situation_spec(const json& meta, const std::vector<std::string>& names,
                    std::span<const double> parameters, const std::string& source) {
  json spec = meta;
  const json sweeps = meta.value("sweep", json::array());
  for (std::size_t j = 0; j < names.size() && j < parameters.size(); ++j)
    for (const json& s : sweeps)
      if (s.is_object() && s.value("name", s.value("key", std::string())) == names[j])
        set_path(spec, s.value("key", std::string()), parameters[j], source);
  return spec;
}

// ---- semi-Lagrangian tables: hjb models, the solve's control samples, a ball target ----------

template <class M>
Policy sl_policy(const M& model, const json& spec, const Grid& grid) {
  Policy p;
  p.solver = "semi_lagrangian";
  p.model = std::string(M::kName);
  for (auto n : M::kControlNames) p.control_names.emplace_back(n);
  const auto lo = model.control_lower(), hi = model.control_upper();
  std::vector<std::size_t> counts(M::kControlDim, 5);  // the solver's default
  const json so = spec.value("solver_options", json::object());
  if (so.contains("controls") && so["controls"].is_array() &&
      so["controls"].size() == M::kControlDim)
    for (std::size_t k = 0; k < M::kControlDim; ++k)
      counts[k] = so["controls"][k].get<std::size_t>();
  const auto samples = control_samples({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, counts);
  const json prob = spec.value("problem", json::object());
  // Only costs that depend on u change the argmin: (u - u_ref)' diag(r) (u - u_ref).
  std::vector<double> r(M::kControlDim, 0.0), u_ref(M::kControlDim, 0.0);
  if (prob.value("kind", std::string("minimum_time")) != "minimum_time") {
    if (prob.contains("r")) r = prob["r"].get<std::vector<double>>();
    if (prob.contains("u_ref")) u_ref = prob["u_ref"].get<std::vector<double>>();
  }
  // Games: the disturbance samples of the solve; each control is scored by its worst disturbance
  // (the upper value's min over u of max over d).
  static constexpr std::size_t Dd = detail::game_dim<M>();
  std::vector<std::vector<double>> dsamples{{}};
  if constexpr (Dd > 0) {
    const auto dlo = model.disturbance_lower(), dhi = model.disturbance_upper();
    std::vector<std::size_t> dc(Dd, SolverOptions::kDefaultDisturbanceSamples);
    if (so.contains("disturbance_samples") && so["disturbance_samples"].is_array() &&
        so["disturbance_samples"].size() == Dd)
      for (std::size_t k = 0; k < Dd; ++k) dc[k] = so["disturbance_samples"][k].get<std::size_t>();
    dsamples = control_samples(std::vector<double>(dlo.begin(), dlo.end()),
                               std::vector<double>(dhi.begin(), dhi.end()), dc);
  }
  const auto score = [model, dsamples](std::span<const double> x, const std::vector<double>& u,
                                       std::span<const double> g, std::size_t* worst) {
    double h = -std::numeric_limits<double>::infinity();
    double dx[M::kStateDim];
    for (std::size_t j = 0; j < dsamples.size(); ++j) {
      if constexpr (Dd > 0)
        model.dynamics(x.data(), u.data(), dsamples[j].data(), dx);
      else
        model.dynamics(x.data(), u.data(), dx);
      double hj = 0.0;
      for (std::size_t k = 0; k < M::kStateDim; ++k) hj += g[k] * dx[k];
      if (hj > h) h = hj, *worst = j;
    }
    return h;
  };
  p.control = [score, samples, r, u_ref, lo, hi](std::span<const double> x,
                                                 std::span<const double> g) {
    double best = std::numeric_limits<double>::infinity(), best_mid = best;
    std::size_t pick = 0, worst = 0;
    for (std::size_t s = 0; s < samples.size(); ++s) {
      const std::vector<double>& u = samples[s];
      double h = score(x, u, g, &worst), mid = 0.0;
      for (std::size_t k = 0; k < M::kControlDim; ++k) {
        h += r[k] * (u[k] - u_ref[k]) * (u[k] - u_ref[k]);
        mid += std::abs(u[k] - 0.5 * (lo[k] + hi[k]));
      }
      // Ties (a flat value, p = 0) go to the sample nearest the box centre: no needless action.
      const double eps = 1e-12 * (1.0 + std::abs(best));
      if (h < best - eps || (std::abs(h - best) <= eps && mid < best_mid))
        best = h, best_mid = mid, pick = s;
    }
    return samples[pick];
  };
  if constexpr (Dd > 0) {
    for (std::size_t k = 0; k < Dd; ++k) p.disturbance_names.push_back("d" + std::to_string(k));
    if constexpr (requires { model.compiled(); }) {
      p.disturbance_names.clear();
      for (const auto& b : model.compiled().info.disturbances) p.disturbance_names.push_back(b.name);
    }
    p.disturbance = [score, dsamples, control = p.control](std::span<const double> x,
                                                           std::span<const double> g) {
      std::size_t worst = 0;
      score(x, control(x, g), g, &worst);
      return dsamples[worst];
    };
    p.dynamics = [model](std::span<const double> x, std::span<const double> u,
                         std::span<const double> d, std::span<double> dx) {
      std::array<double, Dd> dd{};  // no disturbance given: the box centre
      const auto dlo = model.disturbance_lower(), dhi = model.disturbance_upper();
      for (std::size_t k = 0; k < Dd; ++k) dd[k] = d.size() == Dd ? d[k] : 0.5 * (dlo[k] + dhi[k]);
      model.dynamics(x.data(), u.data(), dd.data(), dx.data());
    };
  } else {
    p.dynamics = [model](std::span<const double> x, std::span<const double> u,
                         std::span<const double>,
                         std::span<double> dx) { model.dynamics(x.data(), u.data(), dx.data()); };
  }
  if constexpr (requires { model.compiled(); }) {  // a custom model: the spec's names
    p.control_names.clear();
    for (const auto& b : model.compiled().info.controls) p.control_names.push_back(b.name);
  }
  if (prob.contains("target") && prob["target"].is_object()) {
    const std::vector<double> c = prob["target"].value("center", std::vector<double>{});
    const double radius = prob["target"].value("radius", 0.0);
    p.target = [c, radius, grid](std::span<const double> x) {
      double d2 = 0.0;
      for (std::size_t k = 0; k < c.size() && k < x.size(); ++k) {
        double d = x[k] - c[k];
        if (k < grid.ndim() && grid.axis(k).periodic) {  // the shorter way round
          const double period = grid.axis(k).hi - grid.axis(k).lo;
          d -= period * std::round(d / period);
        }
        d2 += d * d;
      }
      return std::sqrt(d2) - radius;
    };
  }
  return p;
}

// ---- level-set tables: the [levelset] section read by its own parser ---------------------------

using detail::insert_toml;  // the metadata's JSON spec back into TOML (spec/json_toml.hpp)

// f(x, u, d) of the level-set models (their Hamiltonians in levelset/models.hpp are max/min of
// p . f over these); a model added there without a line here is refused, not guessed.
void ls_dynamics(const hjb::levelset::Air3D& m, std::span<const double> x, std::span<const double> u,
                 std::span<const double> d, std::span<double> dx) {
  const double a = d.empty() ? 0.0 : d[0], b = u[0];
  dx[0] = -m.v_a + m.v_b * std::cos(x[2]) + a * x[1];
  dx[1] = m.v_b * std::sin(x[2]) - a * x[0];
  dx[2] = b - a;
}
void ls_dynamics(const hjb::levelset::Dubins& m, std::span<const double> x, std::span<const double> u,
                 std::span<const double>, std::span<double> dx) {
  dx[0] = m.v * std::cos(x[2]);
  dx[1] = m.v * std::sin(x[2]);
  dx[2] = u[0];
}
void ls_dynamics(const hjb::levelset::Unicycle&, std::span<const double> x, std::span<const double> u,
                 std::span<const double>, std::span<double> dx) {
  dx[0] = u[0] * std::cos(x[2]);
  dx[1] = u[0] * std::sin(x[2]);
  dx[2] = u[1];
}
void ls_dynamics(const hjb::levelset::Custom& m, std::span<const double> x, std::span<const double> u,
                 std::span<const double> d, std::span<double> dx) {
  m.dynamics(x, u, d, dx);
}
template <class M>
void ls_dynamics(const M&, std::span<const double>, std::span<const double>,
                 std::span<const double>, std::span<double>) {
  throw Error(ErrorCode::kInvalidArgument, "level-set model '" + std::string(M::kName) +
                                               "': no dynamics known to the trajectory code");
}
std::vector<std::string> ls_controls(const hjb::levelset::Air3D&) { return {"b"}; }
std::vector<std::string> ls_controls(const hjb::levelset::Unicycle&) { return {"v", "omega"}; }
std::vector<std::string> ls_controls(const hjb::levelset::Custom& m) { return m.control_names(); }
template <class M>
std::vector<std::string> ls_controls(const M&) {
  return {"omega"};
}

template <class M>
Policy ls_policy(const M& model, std::vector<double> target, const Grid& grid) {
  Policy p;
  p.solver = "levelset";
  p.model = std::string(M::kName);
  p.control_names = ls_controls(model);
  p.control = [model](std::span<const double> x, std::span<const double> g) {
    return model.optimal_control(x, g);
  };
  if constexpr (requires {
                  model.optimal_disturbance(std::span<const double>{}, std::span<const double>{});
                }) {
    if constexpr (requires { model.disturbance_names(); })
      p.disturbance_names = model.disturbance_names();
    else
      p.disturbance_names = {"a"};
    p.disturbance = [model](std::span<const double> x, std::span<const double> g) {
      return model.optimal_disturbance(x, g);
    };
  }
  p.dynamics = [model](std::span<const double> x, std::span<const double> u,
                       std::span<const double> d,
                       std::span<double> dx) { ls_dynamics(model, x, u, d, dx); };
  p.target = [target = std::move(target), grid](std::span<const double> x) {
    return grid.interpolate(target, x);  // phi_0 at the nodes, as the solve started from
  };
  return p;
}

Policy levelset_policy(const json& spec, const Grid& grid, const std::string& source) {
  toml::table section;
  for (const auto& [k, e] : spec["levelset"].items()) insert_toml(section, k, e);
  if (!section.contains("axes")) {  // the build takes them from [grid], which the set stores
    toml::array axes;
    for (const Axis& a : grid.axes()) {
      toml::table t;
      t.insert("name", a.name);
      t.insert("lo", a.lo);
      t.insert("hi", a.hi);
      t.insert("n", static_cast<std::int64_t>(a.n));
      t.insert("periodic", a.periodic);
      axes.push_back(std::move(t));
    }
    section.insert("axes", std::move(axes));
  }
  // A custom model: recompiled (a cache hit) from the stored [model] table.
  std::optional<CompiledModel> custom;
  if (spec["levelset"].value("model", std::string()) == "custom") {
    if (!spec.contains("model") || !spec["model"].is_object())
      throw bad(source, "levelset.model = \"custom\" but the stored spec has no [model] table");
    toml::table model;
    for (const auto& [k, e] : spec["model"].items()) insert_toml(model, k, e);
    custom = read_custom_model(model, grid.axes(), source + " (stored spec)", "model");
  }
  const hjb::levelset::LevelSetSpec s = hjb::levelset::parse_levelset_spec(
      section, source + " (stored spec)", 0, 0, custom ? &*custom : nullptr);
  return std::visit([&](const auto& m) { return ls_policy(m, s.problem.target, grid); }, s.model);
}

}  // namespace

std::vector<double> value_gradient(const Grid& grid, const ValueFn& value,
                                   std::span<const double> x) {
  const std::size_t d = grid.ndim();
  if (x.size() != d)
    throw Error(ErrorCode::kInvalidArgument, "gradient: a point of " + std::to_string(x.size()) +
                                                 " coordinates, the grid has " + std::to_string(d) +
                                                 " axes");
  std::vector<double> g(d), y(x.begin(), x.end());
  const double v0 = value(x);
  for (std::size_t k = 0; k < d; ++k) {
    const Axis& a = grid.axis(k);
    const double h = a.spacing();
    const bool up = a.periodic || x[k] + h <= a.hi, down = a.periodic || x[k] - h >= a.lo;
    y[k] = x[k] + h;
    const double vp = up || !down ? value(y) : v0;
    y[k] = x[k] - h;
    const double vm = down || !up ? value(y) : v0;
    y[k] = x[k];
    g[k] = (vp - vm) / ((up == down ? 2.0 : 1.0) * h);
  }
  return g;
}

Policy policy_from_metadata(const std::string& set_metadata_json, const Grid& grid,
                            const std::vector<std::string>& names,
                            std::span<const double> parameters, const std::string& source) {
  const json meta = json::parse(set_metadata_json, nullptr, false);
  if (!meta.is_object())
    throw bad(source, "the set's metadata is not a JSON object (not written by hjtab build)");
  const json spec = situation_spec(meta, names, parameters, source);
  if (spec.value("solver", std::string()) == "levelset" && spec.contains("levelset") &&
      spec["levelset"].is_object())
    return levelset_policy(spec, grid, source);
  if (!spec.contains("model") || !spec["model"].is_object())
    throw bad(source,
              "the metadata holds no [model] or [levelset] spec (not written by hjtab build): "
              "no model to take the control from");
  if (spec["model"].value("name", std::string()) == "custom") {  // recompiled: a cache hit
    toml::table model;
    for (const auto& [k, e] : spec["model"].items()) insert_toml(model, k, e);
    const CompiledModel cm = read_custom_model(model, grid.axes(), source + " (stored spec)");
    Policy out;
    with_custom_model(cm, [&](const auto& m) { out = sl_policy(m, spec, grid); }, source);
    return out;
  }
  const AnyModel model = model_from_json(spec["model"], source + " (stored spec)");
  return std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if (M::kStateDim != grid.ndim())
          throw bad(source, "model " + std::string(M::kName) + " has " +
                                std::to_string(M::kStateDim) + " states, the grid " +
                                std::to_string(grid.ndim()) + " axes");
        return sl_policy(m, spec, grid);
      },
      model);
}

}  // namespace hjtab::hjb
