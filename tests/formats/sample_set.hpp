// A small TableSet with awkward values (denormal, -0, large), periodic axis, parameters, metadata.
#pragma once
#include <cmath>
#include <cstring>
#include <random>

#include "hjtab/tables/table.hpp"

namespace hjtab::test {

inline TableSet sample_set(std::uint32_t seed, std::size_t situations = 3, std::string param = "current") {
  Grid g({{"x", -1.5, 2.5, 5, false, "m"}, {"y", 0, 10, 4, false, "m"}, {"psi", 0, 2 * M_PI, 6, true, "rad"}});
  TableSet set(g, {param});
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0, 1e3);
  for (std::size_t k = 0; k < situations; ++k) {
    std::vector<double> v(g.size());
    for (auto& x : v) x = n(rng);
    v[0] = 5e-324;
    v[1] = -0.0;
    v[2] = 1.0 / 3.0;
    set.add({0.25 * static_cast<double>(k)}, Table(g, v, "{\"iterations\":" + std::to_string(10 + k) + "}"));
  }
  set.metadata_json = R"({"model":"unicycle","solver":{"tol":1e-06}})";
  set.outside_slope = 3.25;
  return set;
}

// Bitwise equality of everything a TableSet holds.
inline bool same_bits(const TableSet& a, const TableSet& b) {
  if (a.size() != b.size() || !(a.grid() == b.grid()) || a.parameter_names() != b.parameter_names() ||
      a.metadata_json != b.metadata_json || a.outside_slope != b.outside_slope)
    return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a.parameters(k) != b.parameters(k) || a.table(k).metadata_json != b.table(k).metadata_json) return false;
    if (std::memcmp(a.table(k).values.data(), b.table(k).values.data(), a.table(k).values.size() * 8) != 0) return false;
  }
  return true;
}

}  // namespace hjtab::test
