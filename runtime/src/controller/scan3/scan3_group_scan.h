// What the heading-group scans share (scan3_grouped_avx512.cpp, scan3_grouped.cpp): a group's
// heading cell and weight, its planar cell bounds from its hull, and V read straight from the array.
#pragma once
#include <cstdint>

#include "controller/scan3/scan3_groups.h"
#include "controller/scan3/scan3_kernel.h"

namespace hjtab::runtime::detail {

// The kernel's cell function on one axis: truncation, capped at the last cell.
inline double group_cell(const KAxis& x, double t) {
  const double cd = static_cast<double>(static_cast<std::int64_t>(t));
  return cd > x.cell_max ? x.cell_max : cd;
}

// Group q's heading cell and weight (the point kernel's sums for axis 2: one input, c = 0).
inline void group_heading(const KArgs& k, const HeadingGroups& g, std::uint32_t q, double& c2,
                          double& w2) {
  const double t2 = k.ax[2].a + k.ax[2].b * g.heading[q];
  c2 = group_cell(k.ax[2], t2);
  w2 = t2 - c2;
}

// Cells bounding group q from its hull vertices: a point's t is a convex combination of theirs
// up to rounding, which the margin covers; the kernel's cell function is monotone in t.
inline void hull_bounds(const KArgs& k, const HeadingGroups& g, std::uint32_t q, double lo[2],
                        double hi[2]) {
  constexpr double kSlack = 1e-9;  // cells; rounding of t is ~1e-16 of |t| < 1e6
  for (int a = 0; a < 2; ++a) {
    const KAxis& x = k.ax[a];
    const double* ux = k.hx;
    const double* uy = k.hy;
    double tl = INFINITY, th = -INFINITY;
    for (std::uint32_t i = g.hull_start[q]; i < g.hull_start[q + 1]; ++i) {
      const double t = x.a + x.b * ux[i] + x.c * uy[i];
      tl = t < tl ? t : tl, th = t > th ? t : th;
    }
    lo[a] = group_cell(x, tl - kSlack), hi[a] = group_cell(x, th + kSlack);
  }
}

// V at grouped point j read from the array: heading blended first, then axes 0 and 1.
template <typename T>
inline double group_direct_value(const KArgs& k, const T* v, std::uint32_t j, std::int64_t c2,
                                 double w2) {
  auto mix = [](double a, double b, double t) { return a + t * (b - a); };
  double w[2], cd[2];
  for (int a = 0; a < 2; ++a) {
    const double t = k.ax[a].a + k.ax[a].b * k.gx[j] + k.ax[a].c * k.gy[j];
    cd[a] = group_cell(k.ax[a], t);
    w[a] = t - cd[a];
  }
  const T* p =
      v + static_cast<std::int64_t>(cd[0]) * k.s0 + static_cast<std::int64_t>(cd[1]) * k.s1 + c2;
  auto node = [&](std::int64_t o) {
    return mix(static_cast<double>(p[o]), static_cast<double>(p[o + 1]), w2);
  };
  return mix(mix(node(0), node(k.s0), w[0]), mix(node(k.s1), node(k.s0 + k.s1), w[0]), w[1]);
}

}  // namespace hjtab::runtime::detail
