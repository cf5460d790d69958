// The Richardson solve-error estimate recomputed in tests from tables `hjtab build` solved on the
// grids with 2x and 4x the spacing (docs/compression.md, "--tol auto"), and the unicycle tables
// both tests solve.
#pragma once
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <string>

#include "hjtab/tables/table.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace hjtab::test {

// examples/unicycle_target.toml built on an nx x ny x npsi grid, two target positions.
inline std::string build_unicycle(const TempDir& dir, int nx, int ny, int npsi) {
  const std::string t = (dir / ("u" + std::to_string(nx) + ".hjt")).string();
  const auto r = run_command(cli() + " build " + std::string(HJTAB_SOURCE_DIR) + "/examples/unicycle_target.toml -o " + t +
                             " -q --threads 2 --set 'grid.axes[0].n=" + std::to_string(nx) + "' --set 'grid.axes[1].n=" +
                             std::to_string(ny) + "' --set 'grid.axes[2].n=" + std::to_string(npsi) +
                             "' --set 'sweep[0].values=[1.0, 2.0]'");
  INFO(r.out);
  REQUIRE(r.exit_code == 0);
  return t;
}

// max |a - b| over the nodes of grid `over`, node index i * fa of `a`'s grid and i * fb of `b`'s.
inline double max_node_diff(const Grid& over, const Table& a, std::size_t fa, const Table& b, std::size_t fb) {
  std::vector<std::size_t> i(over.ndim()), ia(over.ndim()), ib(over.ndim());
  double m = 0;
  for (std::size_t n = 0; n < over.size(); ++n) {
    over.multi_index(n, i);
    for (std::size_t d = 0; d < i.size(); ++d) ia[d] = i[d] * fa, ib[d] = i[d] * fb;
    const double diff = std::fabs(a.values[a.grid.flat_index(ia)] - b.values[b.grid.flat_index(ib)]);
    if (std::isfinite(diff)) m = std::max(m, diff);
  }
  return m;
}

struct Richardson {
  double observed_order, order, estimate;
};

// V_h - V ~ (V_h - V_2h) / (2^p - 1), p = log2 of the successive differences at the 4h nodes,
// clamped to [0.5, 2].
inline Richardson richardson(const Table& t, const Table& t2, const Table& t4) {
  const double d_h = max_node_diff(t2.grid, t, 2, t2, 1);
  const double p_obs = std::log2(max_node_diff(t4.grid, t2, 2, t4, 1) / max_node_diff(t4.grid, t, 4, t2, 2));
  const double p = std::clamp(p_obs, 0.5, 2.0);
  return {p_obs, p, d_h / (std::pow(2.0, p) - 1.0)};
}

}  // namespace hjtab::test
