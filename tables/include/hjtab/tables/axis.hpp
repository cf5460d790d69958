// Axis: one grid dimension (name, bounds, node count, periodicity, unit).
// A periodic axis excludes hi (spacing (hi-lo)/n, as helperOC/OptimizedDP); others include it.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace hjtab {

struct Axis {
  std::string name;
  double lo = 0.0;
  double hi = 1.0;
  std::size_t n = 2;
  bool periodic = false;
  std::string unit;

  double spacing() const { return (hi - lo) / static_cast<double>(periodic ? n : n - 1); }
  double coordinate(std::size_t i) const { return lo + static_cast<double>(i) * spacing(); }
  std::vector<double> coordinates() const;
  // Throws hjtab::Error naming the axis and the offending field.
  void validate() const;

  bool operator==(const Axis&) const = default;
};

}  // namespace hjtab
