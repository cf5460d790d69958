// The portable scan over heading groups (any CPU; scan3_grouped_avx512.cpp is the AVX-512F one):
// per group the heading is blended once into a window of planar nodes in a small array, and each
// point reads its four bilinear corners from there instead of eight table nodes.
#include "controller/scan3/scan3_group_scan.h"

namespace hjtab::runtime::detail {

namespace {

constexpr std::int64_t kWindow = 64;  // planar nodes a window holds (512 bytes, in L1)

template <typename T, bool Store>
Best grouped(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, double* scores) {
  const HeadingGroups& g = *k.grp;
  const bool obstacles = c->obstacle_count > 0 && f.planar;
  const KAxis &X = k.ax[0], &Y = k.ax[1];
  auto mix = [](double a, double b, double t) { return a + t * (b - a); };
  double win[kWindow];
  Best best;
  for (std::uint32_t q = 0; q < g.count; ++q) {
    double c2, w2, lo[2], hi[2];
    group_heading(k, g, q, c2, w2);
    hull_bounds(k, g, q, lo, hi);
    const auto x0 = static_cast<std::int64_t>(lo[0]), y0 = static_cast<std::int64_t>(lo[1]);
    const std::int64_t w = static_cast<std::int64_t>(hi[0]) - x0 + 2;
    const std::int64_t h = static_cast<std::int64_t>(hi[1]) - y0 + 2;
    const auto ic2 = static_cast<std::int64_t>(c2);
    const bool windowed = w * h <= kWindow;
    if (windowed)
      for (std::int64_t dy = 0; dy < h; ++dy) {
        const T* node = v + x0 * k.s0 + (y0 + dy) * k.s1 + ic2;
        for (std::int64_t dx = 0; dx < w; ++dx, node += k.s0)
          win[dy * w + dx] = mix(static_cast<double>(node[0]), static_cast<double>(node[1]), w2);
      }
    const std::uint32_t b = g.start[q], end = b + g.size[q];
    for (std::uint32_t j = b; j < end; ++j) {
      double val;
      if (windowed) {
        const double t0 = X.a + X.b * k.gx[j] + X.c * k.gy[j];
        const double t1 = Y.a + Y.b * k.gx[j] + Y.c * k.gy[j];
        const double c0 = group_cell(X, t0), c1 = group_cell(Y, t1);
        const double* p = win + (static_cast<std::int64_t>(c1) - y0) * w + (static_cast<std::int64_t>(c0) - x0);
        const double w0 = t0 - c0;
        val = mix(mix(p[0], p[1], w0), mix(p[w], p[w + 1], w0), t1 - c1);
      } else {
        val = group_direct_value(k, v, j, ic2, w2);
      }
      double s = k.cw * g.cost[j] + k.vw * val;
      const auto jj = static_cast<std::uint32_t>(g.index[j]);
      finish_lanes<Store, 1>(c, f, obstacles, &s, 1, [&](std::uint32_t) { return jj; }, scores);
      if (s < best.value || (s == best.value && jj < best.index)) best.value = s, best.index = jj;
    }
  }
  return best;
}

template <typename T>
Best pick(const hjt_controller* c, const KArgs& k, const T* v, const Frame& f, double* scores) {
  return scores ? grouped<T, true>(c, k, v, f, scores) : grouped<T, false>(c, k, v, f, scores);
}

}  // namespace

Best scan3_grouped(const hjt_controller* c, const KArgs& k, const double* v, const Frame& f,
                   double* scores) {
  return pick(c, k, v, f, scores);
}
Best scan3_grouped(const hjt_controller* c, const KArgs& k, const float* v, const Frame& f,
                   double* scores) {
  return pick(c, k, v, f, scores);
}

}  // namespace hjtab::runtime::detail
