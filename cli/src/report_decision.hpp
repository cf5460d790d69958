// The AS-MPC decision row of the report's error budget (issue 25): on sampled states, how often
// the runtime controller's step picks another cloud point, and by how much its score J moves,
// between the exact, the raw and the compressed table of a situation.
#pragma once
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hjtab/tables/table.hpp"

namespace hjtab::cli {

struct DecisionArgs {
  std::size_t states = 200;         // sampled states per situation (before the in-target ones go)
  double horizon = 1.0;             // Delta of the cloud [s]
  std::vector<std::size_t> levels;  // cloud levels per control axis; empty: the spec's solver controls
  double tol_fraction = 0.1;        // compression of a raw file: this x the solve-error estimate
  double tol_relative = 1e-3;       // ... or, without an estimate, this x the value range
  std::string codec = "tiled";
  std::uint64_t seed = 1;           // the states are hjb::report::random_points(grid, states, seed + 3)
};

// The tables a situation's decisions are compared on (empty values: not available).
//   exact:      the refined solve of the interpolation study (`fine`, on its finer grid);
//   raw:        the table as solved: as read when the file stores it uncompressed, else solved
//               again from the stored spec on the table's grid;
//   compressed: the file's decoded table when it is stored lossy, else the raw table encoded with
//               `codec` at tol_fraction x the budget's solve estimate (`budget_rows`).
// Returns one entry per situation: the states used, how each table was made, and per pair
// (raw/exact, compressed/exact, compressed/raw) the count and rate of changed argmins and the
// max / mean |J_a - J_b| of the steps' minima. `scratch`: a folder for the temporary files.
nlohmann::json decision_section(const std::string& source, const TableSet& set,
                                const nlohmann::json& file_compression, const nlohmann::json& budget_rows,
                                const std::map<std::size_t, Table>& fine, const DecisionArgs& args,
                                const std::string& scratch,
                                const std::function<void(const std::string&)>& progress);

}  // namespace hjtab::cli
