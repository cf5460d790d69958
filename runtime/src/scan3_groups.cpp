// Heading groups of an SE(2) cloud (scan3_groups.h), built once at controller create.
#include "scan3_groups.h"

#include <cstdlib>

namespace hjtab::detail {

namespace {

struct Entry {
  double psi, r2;
  std::uint32_t j;
};

// By heading, then planar radius, then index: groups are runs of equal headings, each compact.
int by_heading(const void* a, const void* b) {
  const Entry& x = *static_cast<const Entry*>(a);
  const Entry& y = *static_cast<const Entry*>(b);
  if (x.psi != y.psi) return x.psi < y.psi ? -1 : 1;
  if (x.r2 != y.r2) return x.r2 < y.r2 ? -1 : 1;
  return x.j < y.j ? -1 : (x.j > y.j ? 1 : 0);
}

}  // namespace

bool heading_groups_build(const CloudView& v, std::uint32_t cloud, std::uint32_t psi_dim,
                          HeadingGroups& g) {
  g = HeadingGroups{};
  const std::uint32_t P = v.h.point_count, n = v.h.state_dim;
  const double* psi = v.endpoints(cloud, psi_dim);
  const double* ex = v.endpoints(cloud, v.h.se2_axes[0]);
  const double* ey = v.endpoints(cloud, v.h.se2_axes[1]);
  auto* e = static_cast<Entry*>(std::malloc(P * sizeof(Entry)));
  if (!e) return false;
  for (std::uint32_t j = 0; j < P; ++j) e[j] = {psi[j], ex[j] * ex[j] + ey[j] * ey[j], j};
  std::qsort(e, P, sizeof(Entry), by_heading);
  std::uint32_t groups = 0;
  for (std::uint32_t i = 0; i < P; ++i) groups += i == 0 || e[i].psi != e[i - 1].psi;
  if (groups == 0 || P / groups < 16) return std::free(e), true;
  // Runs of equal headings: [i, end).
  auto run_end = [&](std::uint32_t i) {
    std::uint32_t k = i + 1;
    while (k < P && e[k].psi == e[i].psi) ++k;
    return k;
  };
  std::uint32_t padded = 0;
  for (std::uint32_t i = 0; i < P;) {
    const std::uint32_t k = run_end(i);
    padded += (k - i + 7) / 8 * 8, i = k;
  }
  g.start = static_cast<std::uint32_t*>(std::malloc((groups + 1) * sizeof(std::uint32_t)));
  g.size = static_cast<std::uint32_t*>(std::malloc(groups * sizeof(std::uint32_t)));
  g.heading = static_cast<double*>(std::malloc(groups * sizeof(double)));
  g.dims = static_cast<double*>(std::malloc(std::uint64_t{n} * padded * sizeof(double)));
  g.cost = static_cast<double*>(std::malloc(padded * sizeof(double)));
  g.index = static_cast<double*>(std::malloc(padded * sizeof(double)));
  if (!g.start || !g.size || !g.heading || !g.dims || !g.cost || !g.index) {
    std::free(e), heading_groups_free(g);
    return false;
  }
  const double* cost = v.cost(cloud);
  std::uint32_t q = 0, at = 0;
  for (std::uint32_t i = 0; i < P; ++q) {
    const std::uint32_t k = run_end(i), m = k - i;
    g.start[q] = at, g.size[q] = m, g.heading[q] = e[i].psi;
    const std::uint32_t end = at + (m + 7) / 8 * 8;
    for (std::uint32_t s = at; s < end; ++s) {
      const std::uint32_t j = e[i + (s - at < m ? s - at : m - 1)].j;
      for (std::uint32_t d = 0; d < n; ++d) g.dims[std::uint64_t{d} * padded + s] = v.endpoints(cloud, d)[j];
      g.cost[s] = cost[j];
      g.index[s] = j;
    }
    at = end, i = k;
  }
  g.start[groups] = at;
  g.count = groups, g.padded = padded;
  std::free(e);
  return true;
}

void heading_groups_free(HeadingGroups& g) {
  std::free(g.start), std::free(g.size), std::free(g.heading);
  std::free(g.dims), std::free(g.cost), std::free(g.index);
  g = HeadingGroups{};
}

}  // namespace hjtab::detail
