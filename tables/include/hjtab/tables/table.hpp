// Table: one value function on a grid, with free-form JSON metadata (solver summary, units).
// TableSet: one Table per typified situation, all on one grid, indexed by named parameters.
#pragma once
#include <string>
#include <vector>

#include "hjtab/tables/grid.hpp"

namespace hjtab {

struct Table {
  Grid grid;
  std::vector<double> values;        // grid.size() entries, row-major
  std::string metadata_json = "{}";  // a JSON object; parsed by formats/ and cli/, kept opaque here

  Table() = default;
  Table(Grid g, std::vector<double> v, std::string metadata = "{}");
  double operator()(std::span<const double> x) const { return grid.interpolate(values, x); }
  void validate() const;  // values match the grid and are finite; throws hjtab::Error
};

class TableSet {
 public:
  TableSet() = default;
  TableSet(Grid grid, std::vector<std::string> parameter_names);

  const Grid& grid() const { return grid_; }
  const std::vector<std::string>& parameter_names() const { return parameter_names_; }
  std::size_t size() const { return tables_.size(); }
  const Table& table(std::size_t k) const { return tables_.at(k); }
  Table& table(std::size_t k) { return tables_.at(k); }
  const std::vector<double>& parameters(std::size_t k) const { return parameters_.at(k); }

  // Adds a situation; its table must be on this set's grid and give one value per parameter name.
  void add(std::vector<double> parameters, Table table);
  // Index of the situation whose parameters are nearest (Euclidean) to `parameters`.
  std::size_t nearest(std::span<const double> parameters) const;

  std::string metadata_json = "{}";  // model, solver settings, provenance; opaque here
  // Out-of-domain policy for queries: clamp to the box, add outside_slope x distance to it.
  double outside_slope = 0.0;

 private:
  Grid grid_;
  std::vector<std::string> parameter_names_;
  std::vector<std::vector<double>> parameters_;
  std::vector<Table> tables_;
};

}  // namespace hjtab
