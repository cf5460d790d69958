// [levelset] spec section: TOML -> LevelSetSpec with hjb's strict field reader (every bad field
// named as in SL specs and scenarios), shapes, and the solve through the compile-time model
// registry (std::variant over the models).
#include "hjtab/hjb/levelset/spec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hjtab/error.hpp"
#include "hjtab/hjb/levelset/solver.hpp"
#include "hjtab/hjb/spec_fields.hpp"
#include "hjtab/hjb/toml_limits.hpp"

namespace hjtab::hjb::levelset {
namespace {

using hjb::Fields;

// A table's reader; an absent table reads as empty, so every field takes its default.
Fields section(const toml::table* t, const std::string& path, const std::string& source) {
  static const toml::table kEmpty;
  return Fields(t ? *t : kEmpty, path, source);
}

// An enum field by its accepted spellings (options.cpp), `def` when absent.
template <class E>
E enum_field(Fields& f, const std::string& key, const std::string& def,
             E (*parse)(std::string_view, std::string_view)) {
  return parse(f.one_of(key, spellings(E{}), def), f.field(key));
}

ControlMode read_mode(Fields& f) {
  return f.one_of("mode", {"min", "max"}, "min") == "max" ? ControlMode::kMax : ControlMode::kMin;
}

AnyModel read_model(const Fields& top, const std::string& name, const toml::table* p,
                    const hjb::CompiledModel* custom) {
  Fields f = section(p, top.field("model_params"), top.source());
  if (name == "air3d") {
    f.allow({"v_a", "v_b", "a_max", "b_max", "mode"});
    Air3D m;
    m.v_a = f.number("v_a", m.v_a);
    m.v_b = f.number("v_b", m.v_b);
    m.a_max = f.number("a_max", m.a_max, 0.0);
    m.b_max = f.number("b_max", m.b_max, 0.0);
    m.mode = read_mode(f);
    f.finish();
    return m;
  }
  if (name == "dubins") {
    f.allow({"v", "w_max", "mode"});
    Dubins m;
    m.v = f.number("v", m.v);
    m.w_max = f.number("w_max", m.w_max, 0.0);
    m.mode = read_mode(f);
    f.finish();
    return m;
  }
  if (name == "unicycle") {
    f.allow({"v_min", "v_max", "w_max", "mode"});
    Unicycle m;
    m.v_min = f.number("v_min", m.v_min);
    m.v_max = f.number("v_max", m.v_max);
    m.w_max = f.number("w_max", m.w_max, 0.0);
    m.mode = read_mode(f);
    f.finish();
    if (!(m.v_min <= m.v_max))
      f.fail("v_min", std::to_string(m.v_min), "v_min <= v_max = " + std::to_string(m.v_max));
    return m;
  }
  // name == "custom" (the caller has checked the name)
  f.allow({"mode", "alpha", "samples_per_axis"});
  CustomLevelSetOptions o;
  const std::string a = f.one_of("alpha", {"state", "costate", "auto"}, "state");
  o.alpha = a == "auto" ? CustomAlpha::kAuto : a == "costate" ? CustomAlpha::kCostate
                                                              : CustomAlpha::kState;
  o.samples_per_axis = f.count("samples_per_axis", 5, 2, 64);
  const ControlMode mode = read_mode(f);
  f.finish();
  if (!custom)
    top.refuse("model", "'custom' flies the spec's [model] table (name = \"custom\"), found none");
  try {
    return make_custom_levelset_model(*custom, mode, o);
  } catch (const Error& e) {
    top.refuse("model", e.what());
  }
}

Shape read_shape(Fields& f, const Grid& g) {
  f.allow({"shape", "center", "radius", "ignore", "lo", "hi"});
  Shape s;
  if (!f.has("shape")) f.fail("shape", "nothing", "\"cylinder\", \"sphere\" or \"box\"");
  const std::string kind = f.one_of("shape", {"cylinder", "sphere", "box"}, "");
  const std::size_t d = g.ndim();
  auto required = [&](const std::string& key) {
    if (!f.has(key))
      f.fail(key, "nothing", "an array of " + std::to_string(d) + " numbers (one per axis)");
    return f.numbers(key, {}, d);
  };
  if (kind == "cylinder" || kind == "sphere") {
    s.kind = kind == "cylinder" ? Shape::Kind::kCylinder : Shape::Kind::kSphere;
    s.center = required("center");
    s.radius = f.required_number("radius", 0.0, INFINITY, true);
    s.ignore.assign(d, false);
    // A sphere's ignore is left to finish(): an unknown key there (only a cylinder ignores axes).
    if (const toml::node* n = s.kind == Shape::Kind::kCylinder ? f.node("ignore") : nullptr) {
      const toml::array* a = n->as_array();
      std::string names;
      for (std::size_t k = 0; k < d; ++k) names += (k ? ", \"" : "\"") + g.axis(k).name + "\"";
      const std::string what = "an array of the grid's axis names (" + names + ")";
      if (!a) f.fail("ignore", Fields::show(*n), what);
      for (const auto& e : *a) {
        auto name = e.value<std::string>();
        std::size_t k = 0;
        while (name && k < d && g.axis(k).name != *name) ++k;
        if (!name || k == d) f.fail("ignore", Fields::show(*n), what);
        s.ignore[k] = true;
      }
    }
  } else {
    s.kind = Shape::Kind::kBox;
    s.lo = required("lo");
    s.hi = required("hi");
    for (std::size_t k = 0; k < d; ++k)
      if (!(s.lo[k] < s.hi[k]))
        f.fail("hi", Fields::show(*f.node("hi")), "hi > lo on every axis (axis " +
                                                      std::to_string(k) + ": lo = " +
                                                      std::to_string(s.lo[k]) + ")");
  }
  f.finish();  // a box's center or a sphere's lo: keys of another shape
  return s;
}

std::vector<Axis> read_axes(Fields& f, std::vector<Boundary>& bc) {
  const toml::array* axes = f.array("axes");
  if (!axes || axes->empty())
    f.fail("axes", axes ? "[]" : "nothing", "an array of axis tables {name, lo, hi, n}");
  std::vector<Axis> ax;
  for (std::size_t k = 0; k < axes->size(); ++k) {
    const std::string at = "axes[" + std::to_string(k) + "]";
    const toml::table* t = (*axes)[k].as_table();
    if (!t) f.fail(at, Fields::show((*axes)[k]), "a table {name, lo, hi, n}");
    Fields a(*t, f.field(at), f.source());
    a.allow({"name", "lo", "hi", "n", "periodic", "boundary", "unit"});
    Axis x;
    x.name = a.required_string("name");
    x.lo = a.required_number("lo");
    x.hi = a.required_number("hi");
    x.n = a.required_count("n", 4, 999999999);
    x.periodic = a.boolean("periodic", false);
    x.unit = a.string("unit", "");
    bc.push_back(
        enum_field(a, "boundary", x.periodic ? "periodic" : "extrapolate_away", parse_boundary));
    a.finish();
    ax.push_back(x);
  }
  return ax;
}

void read_options(Fields& f, LevelSetSpec& spec) {
  LevelSetOptions& o = spec.options;
  o.scheme = enum_field(f, "scheme", "weno5", parse_scheme);
  o.dissipation = enum_field(f, "dissipation", "global", parse_dissipation);
  o.integrator = enum_field(f, "integrator", "rk3", parse_integrator);
  o.set = enum_field(f, "set", "brt", parse_set_kind);
  o.tube = enum_field(f, "brt_method", "restrict_update", parse_tube_method);
  o.precision = enum_field(f, "precision", "double", parse_precision);
  o.cfl = f.number("cfl", 0.75, 0.0, 1.0, true);
  o.final_time = f.required_number("final_time", 0.0, INFINITY, true);
  o.output_times = f.numbers("output_times", {});
  for (std::size_t i = 0; i < o.output_times.size(); ++i) {
    const double t = o.output_times[i];
    const std::string at = "output_times[" + std::to_string(i) + "]";
    if (!(t >= 0.0 && t <= o.final_time))
      f.fail(at, std::to_string(t), "0 <= t <= final_time = " + std::to_string(o.final_time));
    if (i > 0 && !(t > o.output_times[i - 1]))
      f.fail(at, std::to_string(t),
             "a time after output_times[" + std::to_string(i - 1) + "] = " +
                 std::to_string(o.output_times[i - 1]) + " (strictly ascending)");
  }
  o.time_to_reach = f.boolean("time_to_reach", false);
  spec.unreached = f.number("unreached", -1.0);
  o.threads = static_cast<int>(f.count("threads", 0, 0, 4095));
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
  Fields f(t, "levelset", src);
  f.allow({"model", "model_params", "axes", "target", "obstacles", "scheme", "dissipation",
           "integrator", "set", "brt_method", "precision", "cfl", "final_time", "output_times",
           "time_to_reach", "unreached", "threads"});
  LevelSetSpec spec;
  spec.source = src;
  std::vector<Boundary> bc;
  const std::vector<Axis> ax = read_axes(f, bc);
  try {
    spec.problem.grid = Grid(ax);
  } catch (const Error& e) {
    f.refuse("axes", e.what());
  }
  spec.problem.boundary = bc;
  const Grid& g = spec.problem.grid;

  if (!f.has("model"))
    f.fail("model", "nothing", "one of \"air3d\", \"dubins\", \"unicycle\", \"custom\"");
  const std::string name = f.one_of("model", {"air3d", "dubins", "unicycle", "custom"}, "");
  spec.model = read_model(f, name, f.table("model_params"), custom);
  if (const Custom* c = std::get_if<Custom>(&spec.model)) {
    try {
      check_custom_grid(*c, g);
    } catch (const Error& e) {
      f.refuse("axes", e.what());
    }
  }
  const toml::table* target = f.table("target");
  if (!target) f.fail("target", "nothing", "a [levelset.target] table with a shape");
  if (slab_first + slab_nodes > g.size()) f.refuse("axes", "the slab lies outside the grid");
  const std::size_t first = slab_nodes ? slab_first : 0, count = slab_nodes ? slab_nodes : g.size();
  spec.problem.slab_first = slab_first;
  spec.problem.slab_nodes = slab_nodes;
  Fields tf(*target, f.field("target"), src);
  spec.problem.target = read_shape(tf, g).evaluate(g, first, count);
  if (const toml::array* list = f.array("obstacles")) {
    for (std::size_t k = 0; k < list->size(); ++k) {
      const std::string at = "obstacles[" + std::to_string(k) + "]";
      const toml::table* o = (*list)[k].as_table();
      if (!o) f.fail(at, Fields::show((*list)[k]), "a shape table");
      Fields of(*o, f.field(at), src);
      const std::vector<double> v = read_shape(of, g).evaluate(g, first, count);
      // Several obstacles: their union, the pointwise minimum of the implicit functions.
      if (spec.problem.obstacle.empty())
        spec.problem.obstacle = v;
      else
        for (std::size_t i = 0; i < v.size(); ++i)
          spec.problem.obstacle[i] = std::min(spec.problem.obstacle[i], v[i]);
    }
  }
  read_options(f, spec);
  f.finish();
  std::string why;  // the reader has checked every option; this is the options' own backstop
  if (!spec.options.is_valid(&why)) throw Error(ErrorCode::kInvalidSpec, src + ": " + why);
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

}  // namespace hjtab::hjb::levelset
