// Rebuilds a situation's spec from the TableSet metadata (JSON back to TOML), with a finer grid.
#include "hjtab/hjb/report/refine.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/spec.hpp"

namespace hjtab::hjb::report {
namespace {

void toml_value(std::ostringstream& out, const nlohmann::json& v) {
  if (v.is_object()) {
    out << "{ ";
    bool first = true;
    for (const auto& [key, item] : v.items()) {
      out << (first ? "" : ", ") << nlohmann::json(key).dump() << " = ";
      toml_value(out, item);
      first = false;
    }
    out << " }";
  } else if (v.is_array()) {
    out << "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      out << (i ? ", " : "");
      toml_value(out, v[i]);
    }
    out << "]";
  } else if (v.is_number_float()) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", v.get<double>());
    std::string s = buf;
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML floats need a dot
    out << s;
  } else {
    out << v.dump();  // integers, booleans, strings (JSON escapes are TOML basic-string escapes)
  }
}

}  // namespace

Grid refined_grid(const Grid& grid, std::size_t factor) {
  std::vector<Axis> axes = grid.axes();
  for (Axis& a : axes) a.n = a.periodic ? a.n * factor : (a.n - 1) * factor + 1;
  return Grid(axes);
}

Grid coarsened_grid(const Grid& grid, std::size_t factor) {
  std::vector<Axis> axes = grid.axes();
  for (Axis& a : axes) {
    const std::size_t cells = a.periodic ? a.n : a.n - 1;
    if (factor < 1 || cells % factor != 0 || cells / factor < (a.periodic ? 3u : 1u))
      throw Error(ErrorCode::kUnsupported, "axis " + a.name + " has " + std::to_string(cells) +
                                               " cells: not coarsened by " + std::to_string(factor));
    a.n = a.periodic ? cells / factor : cells / factor + 1;
  }
  return Grid(axes);
}

Table solve_refined(const TableSet& set, std::size_t k, std::size_t factor,
                    const SolveObserver& observer) {
  return solve_on_grid(set, k, refined_grid(set.grid(), factor), observer);
}

Table solve_on_grid(const TableSet& set, std::size_t k, const Grid& fine,
                    const SolveObserver& observer) {
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(set.metadata_json);
  } catch (const nlohmann::json::exception&) {
    throw Error(ErrorCode::kFormat, "report: the table set metadata is not JSON");
  }
  if (!meta.is_object() || !meta.contains("model"))
    throw Error(ErrorCode::kUnsupported,
                "report: the metadata holds no [model] spec (not written by hjtab build)");
  nlohmann::json sweeps = meta.value("sweep", nlohmann::json::array());
  for (const char* key :
       {"sweep", "source", "situations", "threads", "grid", "hjtab", "provenance"})
    meta.erase(key);
  nlohmann::json axes = nlohmann::json::array();
  for (const Axis& a : fine.axes())
    axes.push_back({{"name", a.name},
                    {"lo", a.lo},
                    {"hi", a.hi},
                    {"n", a.n},
                    {"periodic", a.periodic},
                    {"unit", a.unit}});
  meta["grid"] = {{"axes", axes}};
  std::ostringstream text;
  for (const auto& [key, item] : meta.items()) {
    text << nlohmann::json(key).dump() << " = ";
    toml_value(text, item);
    text << "\n";
  }
  std::vector<std::string> overrides;
  const std::vector<double>& p = set.parameters(k);
  if (sweeps.size() != p.size())
    throw Error(ErrorCode::kFormat, "report: metadata lists " + std::to_string(sweeps.size()) +
                                        " sweeps, situation " + std::to_string(k) + " has " +
                                        std::to_string(p.size()) + " parameters");
  for (std::size_t j = 0; j < p.size(); ++j) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", p[j]);
    std::string v = buf;
    if (v.find_first_of(".eEn") == std::string::npos) v += ".0";
    overrides.push_back(sweeps[j].value("key", std::string()) + "=" + v);
  }
  const BuildPlan plan = plan_build(text.str(), "report (refined spec)", overrides);
  return solve_situation(plan, 0, observer);
}

}  // namespace hjtab::hjb::report
