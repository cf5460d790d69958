// The error budget of `hjtab report` (issue 25): per situation, the solve-error estimate, the
// interpolation error, the compression error and the attainable-set error side by side.
#pragma once
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "hjtab/tables/table.hpp"

namespace hjtab::cli {

// From the report's other sections (`r`: "interpolation", "compression", "attainable") and one
// Richardson estimate per situation (hjb::report::estimate_solve_error, two coarser solves).
// A missing piece is null with a "note" saying why.
nlohmann::json budget_section(const TableSet& set, const nlohmann::json& r,
                              const std::function<void(const std::string&)>& progress);

}  // namespace hjtab::cli
