// Table validation and TableSet bookkeeping (one grid, named situation parameters).
#include "hjtab/tables/table.hpp"

#include <cmath>
#include <limits>

#include "hjtab/error.hpp"

namespace hjtab {

Table::Table(Grid g, std::vector<double> v, std::string metadata)
    : grid(std::move(g)), values(std::move(v)), metadata_json(std::move(metadata)) {
  validate();
}

void Table::validate() const {
  if (values.size() != grid.size())
    throw Error(ErrorCode::kInvalidArgument, "table has " + std::to_string(values.size()) +
                                                 " values, its grid has " + std::to_string(grid.size()) + " nodes");
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw Error(ErrorCode::kInvalidArgument, "table value at node " + std::to_string(i) + " is not finite");
}

TableSet::TableSet(Grid grid, std::vector<std::string> parameter_names)
    : grid_(std::move(grid)), parameter_names_(std::move(parameter_names)) {
  for (const auto& name : parameter_names_)
    if (name.empty() || name.size() > 32)
      throw Error(ErrorCode::kInvalidArgument, "situation parameter name '" + name + "' must have 1 .. 32 bytes");
}

void TableSet::add(std::vector<double> parameters, Table table) {
  if (parameters.size() != parameter_names_.size())
    throw Error(ErrorCode::kInvalidArgument, "situation has " + std::to_string(parameters.size()) +
                                                 " parameters, the set names " + std::to_string(parameter_names_.size()));
  for (double p : parameters)
    if (!std::isfinite(p)) throw Error(ErrorCode::kInvalidArgument, "situation parameter is not finite");
  if (!(table.grid == grid_)) throw Error(ErrorCode::kInvalidArgument, "situation table is not on the set's grid");
  table.validate();
  parameters_.push_back(std::move(parameters));
  tables_.push_back(std::move(table));
}

std::size_t TableSet::nearest(std::span<const double> parameters) const {
  if (tables_.empty()) throw Error(ErrorCode::kInvalidArgument, "table set is empty");
  std::size_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < parameters_.size(); ++k) {
    double d2 = 0.0;
    for (std::size_t j = 0; j < parameters_[k].size(); ++j) {
      const double d = parameters_[k][j] - parameters[j];
      d2 += d * d;
    }
    if (d2 < best_d2) best_d2 = d2, best = k;
  }
  return best;
}

}  // namespace hjtab
