// The 3-D scan kernel's arguments (scan3.cpp sets them up, scan3_kernels.cpp runs them): forms in
// node-index units of the array read (the raw table or a patch), strides, weights.
#pragma once
#include <cstdint>

#include "scan_internal.h"

namespace hjtab::detail {

struct KAxis {
  double a, b, c;  // t = a + b e1 + c e2 in node-index units of the array read
  const double* e1;
  const double* e2;
  double top, cell_max;  // memory clamp [0, top], cells 0..cell_max
  double glo, ghi, h;    // the grid's box in the same units (outside distance), spacing
};

struct KArgs {
  KAxis ax[3];
  std::int64_t s0, s1;  // strides of axes 0 and 1 (axis 2 is contiguous)
  double ds0, ds1;      // the same as doubles (index arithmetic in double lanes is exact)
  const double* cost;
  double cw, vw, slope;
  std::uint32_t P;
};

// Scores every point (argmin, lowest index on ties; each score into `scores` when non-null) and
// the chosen point's V. `out`: some point may lie outside the grid (clamp plus slope); without
// it the caller guarantees every point inside [0, top] on every axis.
Best scan3_run(const hjt_controller* c, const KArgs& k, const double* v, const Frame& f, bool out,
               double* scores);
Best scan3_run(const hjt_controller* c, const KArgs& k, const float* v, const Frame& f, bool out,
               double* scores);
// Turns the AVX2 kernel on (where the CPU has it) or off; returns the previous setting.
bool scan3_use_avx2(bool on);

}  // namespace hjtab::detail
