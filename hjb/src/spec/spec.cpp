// Build plans: TOML parsing, --set overrides, sweep expansion into situations, the grid, and the
// dispatch of each situation to its solver.
#include "hjtab/hjb/spec.hpp"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <toml++/toml.h>

#include "hjtab/hjb/spec_fields.hpp"
#include "hjtab/hjb/toml_limits.hpp"

namespace hjtab::hjb {

std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

namespace {

using detail::Fields;

toml::table parse_toml(const std::string& text, const std::string& source) {
  check_toml_depth(text, source);
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw Error(ErrorCode::kInvalidSpec,
                source + ":" + std::to_string(e.source().begin.line) + ": " +
                    std::string(e.description()));
  }
}

// Path segments of "a.b[2].c": ("a", -1), ("b", 2), ("c", -1).
struct Segment {
  std::string key;
  long index = -1;
};
std::vector<Segment> split_path(const std::string& path, const std::string& what) {
  std::vector<Segment> out;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) {
    Segment s;
    const auto b = part.find('[');
    s.key = part.substr(0, b);
    if (b != std::string::npos) {
      const auto e = part.find(']', b);
      try {
        s.index = e == std::string::npos ? -1 : std::stol(part.substr(b + 1, e - b - 1));
      } catch (const std::exception&) {
        s.index = -1;
      }
      if (s.index < 0)
        throw Error(ErrorCode::kInvalidSpec, what + ": bad index in key path '" + path + "'");
    }
    if (s.key.empty())
      throw Error(ErrorCode::kInvalidSpec, what + ": empty segment in key path '" + path + "'");
    out.push_back(s);
    if (out.size() > static_cast<std::size_t>(kMaxTomlDepth))  // each part is a nested table
      throw Error(ErrorCode::kInvalidSpec, what + ": key path '" + path.substr(0, 40) +
                                               "...' has more than " +
                                               std::to_string(kMaxTomlDepth) + " parts");
  }
  if (out.empty()) throw Error(ErrorCode::kInvalidSpec, what + ": empty key path");
  return out;
}

// Sets root[path] = value, creating missing tables; an index must name an existing element.
void set_path(toml::table& root, const std::string& path, const toml::node& value,
              const std::string& what) {
  const auto segs = split_path(path, what);
  toml::table* t = &root;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const bool last = k + 1 == segs.size();
    const Segment& s = segs[k];
    if (s.index < 0) {
      if (last) {
        value.visit([&](auto&& v) { t->insert_or_assign(s.key, v); });
        return;
      }
      if (!t->contains(s.key)) t->insert(s.key, toml::table{});
      t = t->get(s.key)->as_table();
      if (!t) throw Error(ErrorCode::kInvalidSpec, what + ": '" + s.key + "' in '" + path +
                                                       "' is not a table");
      continue;
    }
    toml::array* a = t->contains(s.key) ? t->get(s.key)->as_array() : nullptr;
    if (!a || static_cast<std::size_t>(s.index) >= a->size())
      throw Error(ErrorCode::kInvalidSpec, what + ": '" + path + "' indexes past the array '" +
                                               s.key + "'");
    toml::node& e = *a->get(static_cast<std::size_t>(s.index));
    if (last) {
      value.visit([&](auto&& v) { a->replace(a->cbegin() + s.index, v); });
      return;
    }
    t = e.as_table();
    if (!t) throw Error(ErrorCode::kInvalidSpec, what + ": '" + path + "' is not a table path");
  }
}

// "key.path=value": the value is TOML (numbers, arrays, quoted strings); a bare word is a string.
void apply_override(toml::table& root, const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(ErrorCode::kInvalidArgument,
                "--set '" + text + "': expected key.path=value, e.g. model.vmax=1.5");
  const std::string key = text.substr(0, eq), value = text.substr(eq + 1);
  toml::table parsed;
  const std::string shown_key = key.size() > 80 ? key.substr(0, 80) + "..." : key;  // one line
  check_toml_depth("v = " + value, "--set '" + shown_key + "'");
  try {
    parsed = toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", value}};
  }
  const std::string shown = text.size() > 80 ? text.substr(0, 80) + "..." : text;
  set_path(root, key, *parsed.get("v"), "--set '" + shown + "'");
}

Grid parse_grid(const toml::table& root, const std::string& source) {
  Fields top(root, "", source);
  const toml::table* g = top.table("grid");
  if (!g) top.fail("grid", "nothing", "a [grid] table with axes = [...]");
  Fields f(*g, "grid", source);
  const toml::array* axes = f.array("axes");
  if (!axes || axes->empty()) f.fail("axes", "nothing", "an array of axis tables {name, lo, hi, n}");
  std::vector<Axis> out;
  for (std::size_t k = 0; k < axes->size(); ++k) {
    const toml::table* t = axes->get(k)->as_table();
    if (!t) f.fail("axes[" + std::to_string(k) + "]", Fields::show(*axes->get(k)), "a table");
    Fields a(*t, "grid.axes[" + std::to_string(k) + "]", source);
    Axis ax;
    ax.name = a.string("name", "x" + std::to_string(k));
    ax.lo = a.required_number("lo");
    ax.hi = a.required_number("hi");
    if (!(ax.hi > ax.lo)) a.fail("hi", std::to_string(ax.hi), "a number > lo = " + std::to_string(ax.lo));
    ax.periodic = a.boolean("periodic", false);
    ax.n = a.count("n", 0, ax.periodic ? 1 : 2);
    if (ax.n == 0) a.fail("n", "nothing", "a node count (integer >= 2)");
    ax.unit = a.string("unit", "");
    a.finish();
    try {
      ax.validate();  // spacing and sizes, refused here with the spec's field
    } catch (const Error& e) {
      throw Error(ErrorCode::kInvalidSpec, source + ": field '" + a.path() + "': " + e.what());
    }
    out.push_back(ax);
  }
  f.finish();
  try {
    return Grid(std::move(out));
  } catch (const Error& e) {
    throw Error(ErrorCode::kInvalidSpec, source + ": field 'grid.axes': " + e.what());
  }
}

std::string to_json(const toml::table& t) {
  std::ostringstream s;
  s << toml::json_formatter{t};
  return s.str();
}

}  // namespace

std::string format_bytes(double bytes) {
  static const char* const kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  std::size_t u = 0;
  while (bytes >= 1024 && u + 1 < std::size(kUnits)) bytes /= 1024, ++u;
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(u == 0 ? 0 : 1);
  s << bytes << " " << kUnits[u];
  return s.str();
}

BuildPlan plan_build(const std::string& text, const std::string& source,
                     const std::vector<std::string>& overrides, double max_memory_bytes) {
  // An ifstream reads a directory as empty text: say what it is, not which field is missing.
  std::error_code ec;
  if (text.empty() && std::filesystem::is_directory(source, ec))
    throw Error(ErrorCode::kInvalidSpec,
                source + " is a directory, not a spec file: give the .toml file (e.g. " +
                    (std::filesystem::path(source) / "spec.toml").string() + ")");
  toml::table root = parse_toml(text, source);
  for (const auto& o : overrides) apply_override(root, o);
  BuildPlan plan;
  plan.source = source;
  {
    Fields top(root, "", source);
    plan.solver = top.string("solver", "semi_lagrangian");
  }
  // A level-set spec read by the default solver would fail on its missing [model]: say why.
  if (plan.solver != "levelset" && root.get("levelset") && !root.get("model"))
    throw Error(ErrorCode::kInvalidSpec,
                source + ": field 'model': found nothing, but a [levelset] table (solver = \"" +
                    plan.solver + "\" reads [model] and [problem]): no solver = \"levelset\" line?");
  const SolverEntry& solver = find_solver(plan.solver, source);
  plan.grid = parse_grid(root, source);

  // Sweeps: [[sweep]] key = "model.vmax", values = [...], optional name.
  struct Sweep {
    std::string key, name;
    std::vector<double> values;
    std::vector<bool> integer;  // the value was a TOML integer (kept one for integer fields)
    std::vector<std::int64_t> ints;
  };
  std::vector<Sweep> sweeps;
  if (const toml::node* n = root.get("sweep")) {
    const toml::array* a = n->as_array();
    if (!a) Fields(root, "", source).fail("sweep", Fields::show(*n), "an array of [[sweep]] tables");
    for (std::size_t k = 0; k < a->size(); ++k) {
      const toml::table* t = a->get(k)->as_table();
      if (!t) Fields(root, "", source).fail("sweep[" + std::to_string(k) + "]", "not a table", "a [[sweep]] table");
      Fields f(*t, "sweep[" + std::to_string(k) + "]", source);
      Sweep s;
      s.key = f.string("key", "");
      if (s.key.empty()) f.fail("key", "nothing", "the key path of a number, e.g. \"model.vmax\"");
      s.name = f.string("name", s.key);
      if (s.name.empty() || s.name.size() > 32)
        f.fail("name", "\"" + s.name + "\"", "a parameter name of 1 to 32 bytes");
      // The grid is read once for the whole set (every situation shares it), so a sweep there
      // would change nothing: refuse it rather than build copies of one table.
      if (s.key == "grid" || s.key.rfind("grid.", 0) == 0 || s.key.rfind("grid[", 0) == 0)
        f.fail("key", "\"" + s.key + "\"",
               "a key outside [grid]: all situations of a set share one grid (build one set per "
               "grid, or use --set " +
                   s.key + "=...)");
      for (std::size_t j = 0; j < sweeps.size(); ++j) {
        if (sweeps[j].key == s.key)
          f.fail("key", "\"" + s.key + "\"",
                 "a key no other sweep has (sweep[" + std::to_string(j) +
                     "] sweeps it already: the situations would repeat)");
        if (sweeps[j].name == s.name)
          f.fail("name", "\"" + s.name + "\"",
                 "a parameter name no other sweep has (sweep[" + std::to_string(j) + "] has it)");
      }
      s.values = f.numbers("values", {});
      if (s.values.empty()) f.fail("values", "nothing", "a non-empty array of numbers");
      for (const auto& e : *f.node("values")->as_array()) {
        s.integer.push_back(e.is_integer());
        s.ints.push_back(e.is_integer() ? *e.value<std::int64_t>() : 0);
      }
      f.finish();
      sweeps.push_back(std::move(s));
      plan.parameter_names.push_back(sweeps.back().name);
    }
  }
  toml::table base = root;
  base.erase("sweep");
  {
    toml::table meta = base;
    meta.erase("grid");
    meta.insert("source", source);
    if (const toml::node* n = root.get("sweep")) n->visit([&](auto&& v) { meta.insert("sweep", v); });
    plan.metadata_json = to_json(meta);
  }
  // The product of the sweep sizes, checked before it can wrap (2^64 + 4 would read as 4).
  std::size_t total = 1;
  for (std::size_t j = 0; j < sweeps.size(); ++j) {
    const std::size_t m = sweeps[j].values.size();
    if (total > kMaxSituations / m)
      throw Error(ErrorCode::kInvalidSpec,
                  source + ": field 'sweep[" + std::to_string(j) + "].values': found " +
                      std::to_string(m) + " values after " + std::to_string(total) +
                      " situations of the sweeps before it, expected at most " +
                      std::to_string(kMaxSituations) +
                      " situations in all (the most a .hjt set holds)");
    total *= m;
  }
  for (std::size_t k = 0; k < total; ++k) {
    toml::table t = base;
    SituationSpec sit;
    std::size_t rest = k;
    std::vector<std::size_t> pick(sweeps.size());
    for (std::size_t j = sweeps.size(); j-- > 0;) {
      pick[j] = rest % sweeps[j].values.size();
      rest /= sweeps[j].values.size();
    }
    for (std::size_t j = 0; j < sweeps.size(); ++j) {
      const double v = sweeps[j].values[pick[j]];
      const std::string what = source + ": sweep[" + std::to_string(j) + "].key";
      if (sweeps[j].integer[pick[j]])
        set_path(t, sweeps[j].key, toml::value<std::int64_t>(sweeps[j].ints[pick[j]]), what);
      else
        set_path(t, sweeps[j].key, toml::value<double>(v), what);
      sit.parameters.push_back(v);
    }
    std::ostringstream s;
    s << t;
    sit.toml = s.str();
    sit.hash = fnv1a64(sit.toml);
    if (max_memory_bytes > 0) {  // before validate: a solver may evaluate fields on the grid
      MemoryEstimate m = solver.memory(sit.toml, source, plan.grid);
      // The build keeps every situation's table (8 B a node) until the set is written.
      const double kept = static_cast<double>(total) * 8.0 * static_cast<double>(plan.grid.size());
      m.bytes += kept;
      if (!(m.bytes <= max_memory_bytes))
        throw Error(ErrorCode::kInvalidArgument,
                    source + ": situation " + std::to_string(k + 1) + " of " +
                        std::to_string(total) + ": the solve needs about " + format_bytes(m.bytes) +
                        " (" + m.detail + ", and " + std::to_string(total) +
                        " kept table(s) of 8 B a node), more than " + "--max-memory " +
                        format_bytes(max_memory_bytes));
    }
    solver.validate(sit.toml, source);
    plan.situations.push_back(std::move(sit));
  }
  return plan;
}

Table solve_situation(const BuildPlan& plan, std::size_t k, const SolveObserver& observer) {
  const SolverEntry& solver = find_solver(plan.solver, plan.source);
  Table t = solver.solve(plan.situations.at(k).toml, plan.source, plan.grid, observer);
  return t;
}

double set_outside_slope(const BuildPlan& plan, const TableSet& set) {
  std::vector<std::string> meta;
  for (std::size_t k = 0; k < set.size(); ++k) meta.push_back(set.table(k).metadata_json);
  return set_outside_slope(plan, meta);
}

double set_outside_slope(const BuildPlan& plan, const std::vector<std::string>& situation_metadata) {
  double slope = plan.outside_slope;
  for (const std::string& text : situation_metadata) {
    const auto meta = nlohmann::json::parse(text, nullptr, false);
    if (meta.is_object() && meta.contains("outside_slope") && meta["outside_slope"].is_number())
      slope = std::max(slope, meta["outside_slope"].get<double>());
  }
  return slope;
}

void stamp_situation(const BuildPlan& plan, std::size_t k, Table& table) {
  auto meta = nlohmann::json::parse(table.metadata_json);
  meta["spec_hash"] = std::to_string(plan.situations.at(k).hash);
  meta["parameters"] = nlohmann::json::object();
  for (std::size_t j = 0; j < plan.parameter_names.size(); ++j)
    meta["parameters"][plan.parameter_names[j]] = plan.situations[k].parameters[j];
  table.metadata_json = meta.dump();
}

}  // namespace hjtab::hjb
