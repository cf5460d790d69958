// The seed's Proposition 3 estimator on the Kuhn (Freudenthal) simplex of a cell: the d + 1 nodes
// reached from the cell's lower corner by stepping the axes in order of decreasing fraction. With
// the one gradient the simplex's edges give, every V_i = V(x_i) + grad . (x - x_i) equals the
// linear interpolant at x, so the inverse-distance blend of the V_i is that interpolant: computed
// here with its barycentric weights 1 - w(1), w(1) - w(2), ..., w(d) (w sorted, decreasing).
#pragma once
#include <cstdint>

#include "controller/scan_internal.h"

namespace hjtab::runtime::detail {

// rank[k]: the place of axis k in decreasing order of w (equal fractions: the lower axis first).
// Branch-free: the comparisons do not depend on earlier ones.
template <int D>
inline void kuhn_ranks(const double* w, std::uint32_t* rank) {
  for (int k = 0; k < D; ++k) {
    std::uint32_t r = 0;
    for (int j = 0; j < D; ++j) r += j < k ? (w[j] >= w[k]) : (w[j] > w[k]);
    rank[k] = r;
  }
}

// The estimate on the raw values v of the cell whose lower corner is `base`: step[k] is the index
// offset from the lower to the upper node on axis k (it wraps on a periodic axis: unsigned sums),
// w[k] the fraction. D + 1 reads.
template <typename T, int D>
inline double kuhn_simplex(const T* v, std::uint64_t base, const std::uint64_t* step,
                           const double* w) {
  std::uint32_t rank[D];
  kuhn_ranks<D>(w, rank);
  double sw[D];
  std::uint64_t sd[D];
  for (int k = 0; k < D; ++k) sw[rank[k]] = w[k], sd[rank[k]] = step[k];
  double sum = (1.0 - sw[0]) * static_cast<double>(v[base]);
  std::uint64_t idx = base;
  for (int i = 0; i < D; ++i) {
    idx += sd[i];
    sum += (i + 1 < D ? sw[i] - sw[i + 1] : sw[i]) * static_cast<double>(v[idx]);
  }
  return sum;
}

// Situation s of the controller's table at table coordinates q (clamped to the grid; the caller
// adds the outside term): raw values read directly, compressed ones node by node through the codec.
double simplex_value(const hjt_controller* c, std::uint32_t s, const double* q);

// The step's scan with the simplex estimator on a raw table with one situation in the blend:
// scores every point of frame f and takes the argmin (lowest index on ties). False when it does
// not apply (then nothing is written and the caller scans generically).
bool simplex_scan(const hjt_controller* c, const Frame& f, const double* cost, Best& best);

}  // namespace hjtab::runtime::detail
