// `hjtab report --closed-loop`: the Proposition 1 section (hjb/report/closed_loop) flown with the
// runtime's AS-MPC controller on clouds made from the table's own stored model.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hjtab/tables/table.hpp"

namespace hjtab::cli {

struct ClosedLoopArgs {
  std::vector<double> deltas{1.0, 0.5, 0.25, 0.125};
  std::vector<double> starts;        // flattened states; empty: `runs` random ones
  std::vector<std::size_t> levels;   // cloud Omega_eps; empty: the spec's solver controls
  std::size_t runs = 5, situation = 0;
  double max_time = 0;               // 0: 3 x the largest V(x0) + 10 s
  std::uint64_t seed = 1;
};

// The section's JSON ({"note": ...} with no rows when the table holds no build spec).
// `scratch` is a folder for the temporary table-with-cloud files (removed after use).
nlohmann::json closed_loop_section(const std::string& source, const TableSet& set,
                                   const ClosedLoopArgs& args, const std::string& scratch,
                                   const std::function<void(const std::string&)>& progress);

}  // namespace hjtab::cli
