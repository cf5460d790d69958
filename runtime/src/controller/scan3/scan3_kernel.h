// The 3-D scan kernel's arguments (scan3.cpp sets them up, scan3_kernels.cpp runs them): forms in
// node-index units of the array read (the raw table or a patch), strides, weights.
#pragma once
#include <cstdint>

#include "controller/scan_internal.h"

namespace hjtab::runtime::detail {

struct KAxis {
  double a, b, c;  // t = a + b e1 + c e2 in node-index units of the array read
  const double* e1;
  const double* e2;
  double top, cell_max;  // memory clamp [0, top], cells 0..cell_max
  double glo, ghi, h;    // the grid's box in the same units (outside distance), spacing
};

struct HeadingGroups;

struct KArgs {
  KAxis ax[3];
  std::int64_t s0, s1;  // strides of axes 0 and 1 (axis 2 is contiguous)
  double ds0, ds1;      // the same as doubles (index arithmetic in double lanes is exact)
  const double* cost;
  double cw, vw, slope;
  std::uint32_t P;
  // SE(2) clouds with shared headings: the groups and their planar inputs (ax[0].e1, .e2 in group
  // order); null where the step scans point by point.
  const HeadingGroups* grp = nullptr;
  const double* gx = nullptr;
  const double* gy = nullptr;
  const double* hx = nullptr;  // the groups' hull vertices in the same two inputs
  const double* hy = nullptr;
};

// Scores every point (argmin, lowest index on ties; each score into `scores` when non-null) and
// the chosen point's V. `out`: some point may lie outside the grid (clamp plus slope); without
// it the caller guarantees every point inside [0, top] on every axis.
Best scan3_run(const hjt_controller* c, const KArgs& k, const double* v, const Frame& f, bool out,
               double* scores);
Best scan3_run(const hjt_controller* c, const KArgs& k, const float* v, const Frame& f, bool out,
               double* scores);
// The kernel the scan runs: 0 portable, 1 AVX2, 2 AVX-512F; set from the CPU at start
// (scan3_max_level). Only the test-support target (hjtab::runtime_testing) steps it down.
extern int g_scan3_level;
int scan3_max_level();

// The point kernels' per-point inputs: e1, e2 of each axis (in[0..5]) and the running cost (in[6]).
inline void kernel_inputs(const KArgs& k, const double* in[7]) {
  for (int a = 0; a < 3; ++a) in[2 * a] = k.ax[a].e1, in[2 * a + 1] = k.ax[a].e2;
  in[6] = k.cost;
}

// The last, partial lane block: points [j0, P) of each input copied into pad, the last point
// repeated to N lanes, tail pointed at them; returns how many lanes are real.
template <int N>
inline std::uint32_t pad_tail(const double* const* in, std::uint32_t j0, std::uint32_t P,
                              double (&pad)[7][N], const double* tail[7]) {
  const std::uint32_t valid = P - j0;
  for (int q = 0; q < 7; ++q) {
    for (std::uint32_t l = 0; l < N; ++l) pad[q][l] = in[q][j0 + (l < valid ? l : valid - 1)];
    tail[q] = pad[q];
  }
  return valid;
}

// The scalar tail of a lane block: lane l (point index(l)) gets its obstacle penalties and is
// stored when Store; lanes from `valid` on score +inf.
template <bool Store, int N, typename Index>
inline void finish_lanes(const hjt_controller* c, const Frame& f, bool obstacles, double* sc,
                         std::uint32_t valid, Index index, double* scores) {
  for (std::uint32_t l = 0; l < valid; ++l) {
    const std::uint32_t j = index(l);
    if (obstacles)
      sc[l] += penalties(c, f.ox.a + f.ox.b * f.ox.e1[j] + f.ox.c * f.ox.e2[j],
                         f.oy.a + f.oy.b * f.oy.e1[j] + f.oy.c * f.oy.e2[j]);
    if (Store) scores[j] = sc[l];
  }
  for (std::uint32_t l = valid; l < N; ++l) sc[l] = INFINITY;
}

// The argmin over N lanes' best values and point indices (lowest index on ties).
template <int N = 8>
inline Best best_of_lanes(const double* bv, const double* bj) {
  Best best;
  for (int l = 0; l < N; ++l) {
    const auto jj = static_cast<std::uint32_t>(bj[l]);
    if (bv[l] < best.value || (bv[l] == best.value && jj < best.index))
      best.value = bv[l], best.index = jj;
  }
  return best;
}

// Shapes of the three forms: generic; SE(2) (axes 0, 1 rotate the same pair, axis 2 has one
// input and c = 0); one input each with c = 0 (translation clouds). A dropped term c e2 is
// +-0 there, so every shape gives the generic sums.
enum Shape { kShapeGeneric = 0, kShapeSe2 = 1, kShapeSingle = 2 };
inline int kernel_shape(const KArgs& k) {
  const KAxis* a = k.ax;
  if (a[0].e1 == a[0].e2 && a[1].e1 == a[1].e2 && a[2].e1 == a[2].e2 && a[0].c == 0 &&
      a[1].c == 0 && a[2].c == 0)
    return kShapeSingle;
  if (a[0].e1 == a[1].e1 && a[0].e2 == a[1].e2 && a[2].e1 == a[2].e2 && a[2].c == 0)
    return kShapeSe2;
  return kShapeGeneric;
}

// The portable heading-group kernel (scan3_grouped.cpp), for k.grp != null, inside the grid.
Best scan3_grouped(const hjt_controller* c, const KArgs& k, const double* v, const Frame& f,
                   double* scores);
Best scan3_grouped(const hjt_controller* c, const KArgs& k, const float* v, const Frame& f,
                   double* scores);

// The AVX-512F heading-group kernel (scan3_grouped_avx512.cpp) for k.grp != null, inside the grid.
Best scan3_grouped_avx512(const hjt_controller* c, const KArgs& k, const double* v, const Frame& f,
                          double* scores);
Best scan3_grouped_avx512(const hjt_controller* c, const KArgs& k, const float* v, const Frame& f,
                          double* scores);

// The AVX-512F kernel (scan3_avx512.cpp) and whether this CPU runs it.
bool scan3_avx512_available();
Best scan3_avx512(const hjt_controller* c, const KArgs& k, const double* v, const Frame& f,
                  bool out, double* scores);
Best scan3_avx512(const hjt_controller* c, const KArgs& k, const float* v, const Frame& f, bool out,
                  double* scores);

}  // namespace hjtab::runtime::detail
