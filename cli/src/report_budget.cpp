// Gathers the report's error measurements per situation into one budget; only the solve-error
// estimate is computed here, the rest is read from the sections that measured it.
#include "report_budget.hpp"

#include <cmath>

#include "hjtab/error.hpp"
#include "hjtab/hjb/report/solve_error.hpp"

namespace hjtab::cli {
namespace {

using nlohmann::json;

json finite(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// The entry of `list` whose "situation" is k, or null.
json entry_for(const json& list, std::size_t k) {
  if (!list.is_array()) return nullptr;
  for (const auto& e : list)
    if (e.is_object() && e.value("situation", std::size_t(-1)) == k) return e;
  return nullptr;
}

json solve_error(const TableSet& set, std::size_t k) {
  try {
    const auto e = hjb::report::estimate_solve_error(set, k);
    return {{"method", e.method},         {"estimate", e.estimate},
            {"order", e.order},           {"observed_order", finite(e.observed_order)},
            {"max_diff_h_2h", e.diff_h_2h}, {"max_diff_2h_4h", finite(e.diff_2h_4h)},
            {"nodes_2h", e.nodes_2h},     {"nodes_4h", e.nodes_4h}};
  } catch (const Error& err) {
    return {{"note", err.what()}};
  }
}

}  // namespace

json budget_section(const TableSet& set, const json& r,
                    const std::function<void(const std::string&)>& progress) {
  json rows = json::array();
  // The attainable study is run once, for situation 0's parameters: its finest alphabet at its
  // longest horizon is the row the budget shows.
  json attainable = nullptr;
  if (r.contains("attainable") && r["attainable"].contains("rows"))
    for (const auto& q : r["attainable"]["rows"])
      if (attainable.is_null() || q["horizon"].get<double>() > attainable["horizon"].get<double>() ||
          (q["horizon"] == attainable["horizon"] &&
           q["alphabet_size"].get<double>() > attainable["alphabet_size"].get<double>()))
        attainable = q;
  for (std::size_t k = 0; k < set.size(); ++k) {
    progress("budget: solve-error estimate of situation " + std::to_string(k + 1) + "/" +
             std::to_string(set.size()) + " (two coarser solves)");
    json row = {{"situation", k}, {"parameters", set.parameters(k)}, {"solve", solve_error(set, k)}};
    const json in = entry_for(r["interpolation"]["situations"], k);
    row["interpolation"] = in.is_null() ? json(nullptr)
                                        : json{{"multilinear_max", in["multilinear"]["max"]},
                                               {"simplex_max", in["simplex"]["max"]},
                                               {"bound_max", in["bound"]["max"]}};
    const json cs = entry_for(r["compression"]["situations"], k);
    row["compression_study"] = cs.is_null() ? json(nullptr)
                                            : json{{"tolerance", cs["tolerance"]}, {"node_max", cs["node_max"]}};
    json cf = nullptr;
    if (r["compression"].contains("file_compression"))
      cf = entry_for(r["compression"]["file_compression"]["situations"], k);
    row["compression_file"] = cf.is_null() ? json(nullptr)
                                           : json{{"codec", cf["codec"]},
                                                  {"tolerance", cf["tolerance"]},
                                                  {"measured_max_error", cf["measured_max_error"]},
                                                  {"tol_argument", cf.value("tol_argument", json(nullptr))}};
    row["attainable"] = k == 0 && !attainable.is_null()
                            ? json{{"horizon", attainable["horizon"]},
                                   {"alphabet_size", attainable["alphabet_size"]},
                                   {"bound", attainable["bound"]},
                                   {"hausdorff", attainable["hausdorff"]}}
                            : json(nullptr);
    rows.push_back(row);
  }
  return {{"situations", rows},
          {"note", "solve: Richardson estimate of max|V_h - V| from solves at 2h and 4h "
                   "(docs/compression.md, --tol auto); interpolation, compression and attainable "
                   "sets: the maxima of sections 1-3; the attainable set is studied for situation "
                   "0's parameters only"}};
}

}  // namespace hjtab::cli
