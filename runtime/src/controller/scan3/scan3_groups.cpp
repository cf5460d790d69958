// Heading groups of an SE(2) cloud (scan3_groups.h), built once at controller create.
#include "controller/scan3/scan3_groups.h"

#include <cstdlib>

namespace hjtab::runtime::detail {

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

struct Planar {
  double x, y;
};

int by_xy(const void* a, const void* b) {
  const Planar& p = *static_cast<const Planar*>(a);
  const Planar& q = *static_cast<const Planar*>(b);
  if (p.x != q.x) return p.x < q.x ? -1 : 1;
  return p.y < q.y ? -1 : (p.y > q.y ? 1 : 0);
}

double cross(const Planar& o, const Planar& a, const Planar& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Andrew's monotone chain: the hull of p[0..n) into h (room for 2n + 1), its vertex count. Only
// points strictly turning stay, so a run of collinear points keeps its two ends.
std::uint32_t hull(Planar* p, std::uint32_t n, Planar* h) {
  std::qsort(p, n, sizeof(Planar), by_xy);
  if (n < 3) {
    for (std::uint32_t i = 0; i < n; ++i) h[i] = p[i];
    return n;
  }
  std::uint32_t m = 0;
  for (std::uint32_t i = 0; i < n; ++i) {  // lower chain
    while (m >= 2 && cross(h[m - 2], h[m - 1], p[i]) <= 0) --m;
    h[m++] = p[i];
  }
  for (std::uint32_t i = n - 1, lower = m + 1; i-- > 0;) {  // upper chain
    while (m >= lower && cross(h[m - 2], h[m - 1], p[i]) <= 0) --m;
    h[m++] = p[i];
  }
  return m - 1;  // the last vertex repeats the first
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
  // Hulls: at most all points plus one repeat per group.
  g.hull_start = static_cast<std::uint32_t*>(std::malloc((groups + 1) * sizeof(std::uint32_t)));
  g.hull_x = static_cast<double*>(std::malloc((P + groups) * sizeof(double)));
  g.hull_y = static_cast<double*>(std::malloc((P + groups) * sizeof(double)));
  auto* pts = static_cast<Planar*>(std::malloc(P * sizeof(Planar)));
  auto* h = static_cast<Planar*>(std::malloc((2 * P + 1) * sizeof(Planar)));
  if (!g.hull_start || !g.hull_x || !g.hull_y || !pts || !h) {
    std::free(e), std::free(pts), std::free(h), heading_groups_free(g);
    return false;
  }
  std::uint32_t hv = 0;
  for (std::uint32_t q2 = 0, i = 0; q2 < groups; ++q2) {
    const std::uint32_t m = g.size[q2];
    for (std::uint32_t s = 0; s < m; ++s) pts[s] = {ex[e[i + s].j], ey[e[i + s].j]};
    const std::uint32_t nh = hull(pts, m, h);
    g.hull_start[q2] = hv;
    for (std::uint32_t s = 0; s < nh; ++s, ++hv) g.hull_x[hv] = h[s].x, g.hull_y[hv] = h[s].y;
    i += m;
  }
  g.hull_start[groups] = hv;
  std::free(e), std::free(pts), std::free(h);
  return true;
}

std::uint32_t planar_hull(const double* x, const double* y, std::uint32_t n, double* hx,
                          double* hy) {
  auto* pts = static_cast<Planar*>(std::malloc((n ? n : 1) * sizeof(Planar)));
  auto* h = static_cast<Planar*>(std::malloc((2 * n + 1) * sizeof(Planar)));
  std::uint32_t m = 0;
  if (pts && h) {
    for (std::uint32_t j = 0; j < n; ++j) pts[j] = {x[j], y[j]};
    m = hull(pts, n, h);
    for (std::uint32_t j = 0; j < m; ++j) hx[j] = h[j].x, hy[j] = h[j].y;
  }
  std::free(pts), std::free(h);
  return m;
}

void heading_groups_free(HeadingGroups& g) {
  std::free(g.start), std::free(g.size), std::free(g.heading);
  std::free(g.dims), std::free(g.cost), std::free(g.index);
  std::free(g.hull_start), std::free(g.hull_x), std::free(g.hull_y);
  g = HeadingGroups{};
}

}  // namespace hjtab::runtime::detail
