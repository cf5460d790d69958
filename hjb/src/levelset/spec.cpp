// [levelset] spec section: TOML -> LevelSetSpec (every bad field named), shapes, and the solve
// through the compile-time model registry (std::variant over the models).
#include "hjtab/hjb/levelset/spec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hjtab/error.hpp"
#include "hjtab/hjb/levelset/solver.hpp"
#include "hjtab/hjb/toml_limits.hpp"

namespace hjtab::levelset {
namespace {

[[noreturn]] void bad(const std::string& source, const std::string& field,
                      const std::string& what) {
  throw Error(ErrorCode::kInvalidSpec, source + ": levelset." + field + ": " + what);
}

double get_number(const toml::table& t, const std::string& src, const std::string& path,
                  const std::string& key, std::optional<double> fallback) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (fallback) return *fallback;
    bad(src, path + key, "missing, expected a number");
  }
  if (auto v = n->value<double>()) {
    // nan and inf are valid TOML floats: no field of a levelset spec means them.
    if (!std::isfinite(*v))
      bad(src, path + key, "found " + std::to_string(*v) + ", expected a finite number");
    return *v;
  }
  bad(src, path + key,
      "found a " + std::string(toml::impl::node_type_friendly_names[static_cast<int>(n->type())]) +
          ", expected a number");
}

std::string get_string(const toml::table& t, const std::string& src, const std::string& path,
                       const std::string& key, std::optional<std::string> fallback) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (fallback) return *fallback;
    bad(src, path + key, "missing, expected a string");
  }
  if (auto v = n->value<std::string>()) return *v;
  bad(src, path + key, "expected a string");
}

std::vector<double> get_numbers(const toml::table& t, const std::string& src,
                                const std::string& path, const std::string& key,
                                std::size_t expected, bool required) {
  std::vector<double> out;
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) bad(src, path + key, "missing, expected an array of numbers");
    return out;
  }
  const toml::array* a = n->as_array();
  if (!a) bad(src, path + key, "expected an array of numbers");
  for (std::size_t i = 0; i < a->size(); ++i) {
    auto v = a->get(i)->value<double>();
    if (!v) bad(src, path + key, "expected an array of numbers");
    if (!std::isfinite(*v))
      bad(src, path + key + "[" + std::to_string(i) + "]",
          "found " + std::to_string(*v) + ", expected a finite number");
    out.push_back(*v);
  }
  if (expected && out.size() != expected)
    bad(src, path + key,
        "found " + std::to_string(out.size()) + " entries, expected " + std::to_string(expected) +
            " (one per axis)");
  return out;
}

void reject_unknown(const toml::table& t, const std::string& src, const std::string& path,
                    std::initializer_list<std::string_view> known) {
  for (const auto& [k, v] : t) {
    (void)v;
    if (std::find(known.begin(), known.end(), k.str()) == known.end())
      bad(src, path + std::string(k.str()), "unknown key");
  }
}

ControlMode parse_mode(const toml::table& t, const std::string& src, const std::string& path) {
  const std::string m = get_string(t, src, path, "mode", "min");
  if (m == "min") return ControlMode::kMin;
  if (m == "max") return ControlMode::kMax;
  bad(src, path + "mode", "found '" + m + "', expected 'min' (reach) or 'max' (avoid)");
}

AnyModel parse_model(const std::string& name, const toml::table* p, const std::string& src,
                     const hjb::CompiledModel* custom) {
  static const toml::table kEmpty;
  const toml::table& t = p ? *p : kEmpty;
  const std::string path = "model_params.";
  if (name == "air3d") {
    reject_unknown(t, src, path, {"v_a", "v_b", "a_max", "b_max", "mode"});
    Air3D m;
    m.v_a = get_number(t, src, path, "v_a", m.v_a);
    m.v_b = get_number(t, src, path, "v_b", m.v_b);
    m.a_max = get_number(t, src, path, "a_max", m.a_max);
    m.b_max = get_number(t, src, path, "b_max", m.b_max);
    m.mode = parse_mode(t, src, path);
    return m;
  }
  if (name == "dubins") {
    reject_unknown(t, src, path, {"v", "w_max", "mode"});
    Dubins m;
    m.v = get_number(t, src, path, "v", m.v);
    m.w_max = get_number(t, src, path, "w_max", m.w_max);
    m.mode = parse_mode(t, src, path);
    return m;
  }
  if (name == "unicycle") {
    reject_unknown(t, src, path, {"v_min", "v_max", "w_max", "mode"});
    Unicycle m;
    m.v_min = get_number(t, src, path, "v_min", m.v_min);
    m.v_max = get_number(t, src, path, "v_max", m.v_max);
    m.w_max = get_number(t, src, path, "w_max", m.w_max);
    m.mode = parse_mode(t, src, path);
    if (!(m.v_min <= m.v_max)) bad(src, path + "v_min", "expected v_min <= v_max");
    return m;
  }
  if (name == "custom") {
    reject_unknown(t, src, path, {"mode", "alpha", "samples_per_axis"});
    CustomLevelSetOptions o;
    const std::string a = get_string(t, src, path, "alpha", "state");
    if (a == "auto") o.alpha = CustomAlpha::kAuto;
    else if (a == "state") o.alpha = CustomAlpha::kState;
    else if (a == "costate") o.alpha = CustomAlpha::kCostate;
    else bad(src, path + "alpha", "found '" + a + "', expected 'state', 'costate' or 'auto'");
    const double n = get_number(t, src, path, "samples_per_axis", 5.0);
    if (!(n >= 2 && n <= 64 && n == std::floor(n)))
      bad(src, path + "samples_per_axis", "found " + std::to_string(n) + ", expected an integer 2..64");
    o.samples_per_axis = static_cast<std::size_t>(n);
    const ControlMode mode = parse_mode(t, src, path);
    if (!custom)
      bad(src, "model", "'custom' flies the spec's [model] table (name = \"custom\"), found none");
    try {
      return make_custom_levelset_model(*custom, mode, o);
    } catch (const Error& e) {
      bad(src, "model", e.what());
    }
  }
  bad(src, "model", "found '" + name + "', expected one of air3d, dubins, unicycle, custom");
}

Shape parse_shape(const toml::table& t, const Grid& g, const std::string& src,
                  const std::string& path) {
  reject_unknown(t, src, path, {"shape", "center", "radius", "ignore", "lo", "hi"});
  Shape s;
  const std::string kind = get_string(t, src, path, "shape", std::nullopt);
  const std::size_t d = g.ndim();
  if (kind == "cylinder" || kind == "sphere") {
    s.kind = kind == "cylinder" ? Shape::Kind::kCylinder : Shape::Kind::kSphere;
    s.center = get_numbers(t, src, path, "center", d, true);
    s.radius = get_number(t, src, path, "radius", std::nullopt);
    if (!(s.radius > 0)) bad(src, path + "radius", "expected a radius > 0");
    s.ignore.assign(d, false);
    if (const toml::node* n = t.get("ignore")) {
      if (s.kind != Shape::Kind::kCylinder)
        bad(src, path + "ignore", "only a cylinder ignores axes");
      const toml::array* a = n->as_array();
      if (!a) bad(src, path + "ignore", "expected an array of axis names");
      for (const auto& e : *a) {
        auto name = e.value<std::string>();
        std::size_t k = 0;
        while (name && k < d && g.axis(k).name != *name) ++k;
        if (!name || k == d) bad(src, path + "ignore", "expected names of the grid's axes");
        s.ignore[k] = true;
      }
    }
  } else if (kind == "box") {
    s.kind = Shape::Kind::kBox;
    s.lo = get_numbers(t, src, path, "lo", d, true);
    s.hi = get_numbers(t, src, path, "hi", d, true);
    for (std::size_t k = 0; k < d; ++k)
      if (!(s.lo[k] < s.hi[k])) bad(src, path + "lo", "expected lo < hi on every axis");
  } else {
    bad(src, path + "shape", "found '" + kind + "', expected cylinder, sphere or box");
  }
  return s;
}

// Enum parsers throw kInvalidArgument; in a spec the same message is a kInvalidSpec.
template <class F>
auto in_spec(F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    throw Error(ErrorCode::kInvalidSpec, e.what());
  }
}

}  // namespace

std::vector<double> Shape::evaluate(const Grid& g) const { return evaluate(g, 0, g.size()); }

std::vector<double> Shape::evaluate(const Grid& g, std::size_t first, std::size_t count) const {
  std::vector<double> v(count);
  std::vector<double> x(g.ndim());
  for (std::size_t f = 0; f < count; ++f) {
    g.node_coordinates(first + f, x);
    if (kind == Kind::kBox) {
      // Rectangle by corners (ToolboxLS): max over axes of the distance outside each slab.
      double m = -std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < x.size(); ++k) m = std::max({m, lo[k] - x[k], x[k] - hi[k]});
      v[f] = m;
    } else {
      double r2 = 0;
      for (std::size_t k = 0; k < x.size(); ++k)
        if (kind == Kind::kSphere || !ignore[k]) r2 += (x[k] - center[k]) * (x[k] - center[k]);
      v[f] = std::sqrt(r2) - radius;
    }
  }
  return v;
}

LevelSetSpec parse_levelset_spec(const toml::table& t, const std::string& src,
                                 std::size_t slab_first, std::size_t slab_nodes,
                                 const hjb::CompiledModel* custom) {
  reject_unknown(t, src, "",
                 {"model", "model_params", "axes", "target", "obstacles", "scheme", "dissipation",
                  "integrator", "set", "brt_method", "precision", "cfl", "final_time",
                  "output_times", "time_to_reach", "unreached", "threads"});
  LevelSetSpec spec;
  spec.source = src;
  const toml::array* axes = t.get_as<toml::array>("axes");
  if (!axes || axes->empty()) bad(src, "axes", "missing, expected an array of axis tables");
  std::vector<Axis> ax;
  std::vector<Boundary> bc;
  for (std::size_t k = 0; k < axes->size(); ++k) {
    const toml::table* a = (*axes)[k].as_table();
    const std::string path = "axes[" + std::to_string(k) + "].";
    if (!a) bad(src, "axes[" + std::to_string(k) + "]", "expected a table");
    reject_unknown(*a, src, path, {"name", "lo", "hi", "n", "periodic", "boundary", "unit"});
    Axis x;
    x.name = get_string(*a, src, path, "name", std::nullopt);
    x.lo = get_number(*a, src, path, "lo", std::nullopt);
    x.hi = get_number(*a, src, path, "hi", std::nullopt);
    const double n = get_number(*a, src, path, "n", std::nullopt);
    if (!(n >= 4 && n == std::floor(n) && n < 1e9))
      bad(src, path + "n", "expected an integer >= 4");
    x.n = static_cast<std::size_t>(n);
    x.periodic = a->get("periodic") ? a->get("periodic")->value_or(false) : false;
    x.unit = get_string(*a, src, path, "unit", "");
    const std::string b =
        get_string(*a, src, path, "boundary", x.periodic ? "periodic" : "extrapolate_away");
    bc.push_back(
        in_spec([&] { return parse_boundary(b, src + ": levelset." + path + "boundary"); }));
    ax.push_back(x);
  }
  try {
    spec.problem.grid = Grid(ax);
  } catch (const Error& e) {
    bad(src, "axes", e.what());
  }
  spec.problem.boundary = bc;
  const Grid& g = spec.problem.grid;

  spec.model = parse_model(get_string(t, src, "", "model", std::nullopt),
                           t.get_as<toml::table>("model_params"), src, custom);
  if (const Custom* c = std::get_if<Custom>(&spec.model)) {
    try {
      check_custom_grid(*c, g);
    } catch (const Error& e) {
      bad(src, "axes", e.what());
    }
  }
  const toml::table* target = t.get_as<toml::table>("target");
  if (!target) bad(src, "target", "missing, expected a table with a shape");
  if (slab_first + slab_nodes > g.size()) bad(src, "axes", "the slab lies outside the grid");
  const std::size_t first = slab_nodes ? slab_first : 0, count = slab_nodes ? slab_nodes : g.size();
  spec.problem.slab_first = slab_first;
  spec.problem.slab_nodes = slab_nodes;
  spec.problem.target = parse_shape(*target, g, src, "target.").evaluate(g, first, count);
  if (const toml::node* obs = t.get("obstacles")) {
    const toml::array* list = obs->as_array();
    if (!list) bad(src, "obstacles", "expected an array of shape tables");
    for (std::size_t k = 0; k < list->size(); ++k) {
      const toml::table* o = (*list)[k].as_table();
      const std::string path = "obstacles[" + std::to_string(k) + "].";
      if (!o) bad(src, "obstacles[" + std::to_string(k) + "]", "expected a table");
      const std::vector<double> v = parse_shape(*o, g, src, path).evaluate(g, first, count);
      // Several obstacles: their union, the pointwise minimum of the implicit functions.
      if (spec.problem.obstacle.empty())
        spec.problem.obstacle = v;
      else
        for (std::size_t i = 0; i < v.size(); ++i)
          spec.problem.obstacle[i] = std::min(spec.problem.obstacle[i], v[i]);
    }
  }

  LevelSetOptions& o = spec.options;
  const std::string pre = src + ": levelset.";
  o.scheme = in_spec(
      [&] { return parse_scheme(get_string(t, src, "", "scheme", "weno5"), pre + "scheme"); });
  o.dissipation = in_spec([&] {
    return parse_dissipation(get_string(t, src, "", "dissipation", "global"), pre + "dissipation");
  });
  o.integrator = in_spec([&] {
    return parse_integrator(get_string(t, src, "", "integrator", "rk3"), pre + "integrator");
  });
  o.set =
      in_spec([&] { return parse_set_kind(get_string(t, src, "", "set", "brt"), pre + "set"); });
  o.tube = in_spec([&] {
    return parse_tube_method(get_string(t, src, "", "brt_method", "restrict_update"),
                             pre + "brt_method");
  });
  o.precision = in_spec([&] {
    return parse_precision(get_string(t, src, "", "precision", "double"), pre + "precision");
  });
  o.cfl = get_number(t, src, "", "cfl", 0.75);
  o.final_time = get_number(t, src, "", "final_time", std::nullopt);
  o.output_times = get_numbers(t, src, "", "output_times", 0, false);
  if (const toml::node* n = t.get("time_to_reach")) {
    if (!n->is_boolean()) bad(src, "time_to_reach", "expected true or false");
    o.time_to_reach = n->value_or(false);
  }
  spec.unreached = get_number(t, src, "", "unreached", -1.0);  // finite: get_number checks
  const double threads = get_number(t, src, "", "threads", 0.0);
  if (!(threads >= 0 && threads == std::floor(threads) && threads < 4096))
    bad(src, "threads", "expected an integer >= 0");
  o.threads = static_cast<int>(threads);
  std::string why;
  if (!o.is_valid(&why)) throw Error(ErrorCode::kInvalidSpec, src + ": " + why);
  try {
    spec.problem.validate();
  } catch (const Error& e) {
    throw Error(ErrorCode::kInvalidSpec, src + ": " + e.what());
  }
  return spec;
}

LevelSetSpec parse_levelset_spec_text(std::string_view text, const std::string& src) {
  toml::table root;
  hjb::check_toml_depth(text, src);
  try {
    root = toml::parse(text, src);
  } catch (const toml::parse_error& e) {
    throw Error(ErrorCode::kInvalidSpec, src + ": " + std::string(e.description()));
  }
  const toml::table* section = root.get_as<toml::table>("levelset");
  if (!section) throw Error(ErrorCode::kInvalidSpec, src + ": missing the [levelset] section");
  return parse_levelset_spec(*section, src);
}

LevelSetResult run_levelset_spec(const LevelSetSpec& spec) {
  return std::visit([&](const auto& m) { return solve_levelset(m, spec.problem, spec.options); },
                    spec.model);
}

}  // namespace hjtab::levelset
