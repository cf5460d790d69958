// The TILED coding order and predictor (SZ3-style multilevel interpolation), shared by the
// compress/ encoder and the runtime's reference decoder (tiled_decode.cpp batches it by rows).
#pragma once
#include <cmath>
#include <cstdint>

#include "hjtab/hjt_layout.h"

namespace hjtab::coding {

// Level-wise steps (as SZ3/QoZ): coarse nodes, few and predicting all others, get a finer step,
// step / min(alpha^level, beta). The tile byte's bits 1-2 pick (alpha, beta); bit 0 is cubic.
inline constexpr int kStepSchemes = 4;
inline constexpr double kStepAlpha[kStepSchemes] = {1.0, 1.25, 1.5, 2.0};
inline constexpr double kStepBeta[kStepSchemes] = {1.0, 2.0, 4.0, 8.0};
inline constexpr int kMaxLevels = 34;

inline void level_steps(double step, int scheme, double* steps) {
  double f = 1.0;
  for (int l = 0; l < kMaxLevels; ++l) {
    steps[l] = step / (f < kStepBeta[scheme] ? f : kStepBeta[scheme]);
    f *= kStepAlpha[scheme];
  }
}

// Predictors, the low bits of a tile's mode byte: linear, cubic (quadratic near the tile edge),
// and ENO (cubic where both sides agree, else the one-sided quadratic of smaller curvature,
// which does not smear a kink of the value function over its neighbours).
inline constexpr int kPredLinear = 0, kPredCubic = 1, kPredEno = 2, kPredictors = 3;

// Axes along which a tile wraps around: marked periodic (`periodic`, bit k for axis k), covered
// whole by the tile, 2^j >= 2 nodes (then every coarse node a prediction needs exists modulo
// the axis).
inline std::uint32_t wrap_mask(std::uint32_t ndim, const std::uint32_t* ext, const std::uint32_t* n,
                               std::uint32_t periodic) {
  std::uint32_t m = 0;
  for (std::uint32_t k = 0; k < ndim; ++k)
    if (((periodic >> k) & 1u) && ext[k] == n[k] && n[k] >= 2 && (n[k] & (n[k] - 1)) == 0)
      m |= 1u << k;
  return m;
}

// The prediction of one node from its neighbours a, b (at -h, +h along the axis) and a3, b3
// (at -3h, +3h), as far as they exist (hasb, left: a3, right: b3); sets diff (cubic or quadratic
// minus linear) and has (diff is defined). The encoder and decoder call this same code.
template <int Predictor>
inline double predict(double a, double b, double a3, double b3, bool hasb, bool left, bool right,
                      double& diff, bool& has) {
  double pred;
  diff = 0.0;
  has = false;
  if (hasb) {
    pred = 0.5 * (a + b);
    if (left && right) {
      const double dl = a3 - 2.0 * a + b, dr = a - 2.0 * b + b3;  // second differences per side
      diff = -(dl + dr) * 0.0625;                                 // cubic - linear
      has = true;
      if (Predictor == kPredCubic) {
        pred += diff;
      } else if (Predictor == kPredEno) {  // selects without branches: the choice is data-dependent
        const double adl = std::fabs(dl), adr = std::fabs(dr);
        const bool smooth = (adl + adr <= 0.0) | ((adl < 2.0 * adr) & (adr < 2.0 * adl));
        pred += smooth ? diff : -0.125 * (adl < adr ? dl : dr);  // one-sided quadratic
      }
    } else if (left || right) {
      const double q = left ? (6.0 * a + 3.0 * b - a3) * 0.125 : (3.0 * a + 6.0 * b - b3) * 0.125;
      diff = q - pred;
      has = true;
      if (Predictor != kPredLinear) pred = q;
    }
  } else if (left) {
    pred = 1.5 * a - 0.5 * a3;
  } else {
    pred = a;
  }
  return pred;
}

// The traversal's pieces, shared by interp_order_p and the runtime's row-batched decoder
// (tiled_decode.cpp), which must visit the very same nodes in the very same order.

// The coarsest lattice's stride S = 2^top: the smallest power of two spanning the box (and, along
// a wrapping axis, its wrap node).
inline std::uint32_t coarsest_stride(std::uint32_t ndim, const std::uint32_t* e, std::uint32_t wrap,
                                     int& top) {
  std::uint32_t need = 1;
  for (std::uint32_t k = 0; k < ndim; ++k) {
    const std::uint32_t nk = (wrap >> k) & 1u ? e[k] : e[k] - 1;
    need = nk > need ? nk : need;
  }
  std::uint32_t s = 1;
  top = 0;
  while (s < need) s <<= 1, ++top;
  return s;
}

// The nodes of pass (h, k): index along axes < k a multiple of h, along k an odd multiple of h,
// along axes > k a multiple of 2h.
inline void pass_lattice(std::uint32_t ndim, std::uint32_t h, std::uint32_t k, std::uint32_t* start,
                         std::uint32_t* step) {
  for (std::uint32_t j = 0; j < ndim; ++j) {
    start[j] = j == k ? h : 0;
    step[j] = j < k ? h : 2 * h;
  }
}

// Rows along the last axis of the lattice start + step * j: row(off of the row's first node)
// for each row, the odometer over the other axes in row-major order (idx holds their indices).
template <class Row>
inline void for_each_row(std::uint32_t ndim, const std::uint32_t* e, const std::int64_t* str,
                         const std::uint32_t* start, const std::uint32_t* step, std::uint32_t* idx,
                         Row&& row) {
  const std::uint32_t last = ndim - 1;
  for (std::uint32_t k = 0; k < ndim; ++k) {
    if (start[k] >= e[k]) return;
    idx[k] = start[k];
  }
  for (;;) {
    std::int64_t off = 0;
    for (std::uint32_t k = 0; k < last; ++k) off += idx[k] * str[k];
    row(off + std::int64_t{start[last]} * str[last]);
    std::uint32_t k = last;
    while (k-- > 0) {
      idx[k] += step[k];
      if (idx[k] < e[k]) break;
      idx[k] = start[k];
    }
    if (k == static_cast<std::uint32_t>(-1)) return;
  }
}

// The stencil of a node at index i along axis k (half-stride h, extent ek, stride sk, wrapping
// when wk): offsets of a, b, a3, b3 and which exist.
struct Stencil {
  std::int64_t oa, ob, oa3, ob3;
  bool hasb, left, right;
};
inline Stencil node_stencil(std::uint32_t i, std::uint32_t h, std::uint32_t ek, bool wk,
                            std::int64_t sk) {
  const std::int64_t d = std::int64_t{h} * sk;
  if (wk && (i < 3 * h || i + 3 * h >= ek)) {  // near the seam: indices modulo the 2^j extent
    const std::uint32_t mask = ek - 1;
    auto rel = [&](std::uint32_t m) {
      return (static_cast<std::int64_t>((i + m * h) & mask) - std::int64_t{i}) * sk;
    };
    return {rel(static_cast<std::uint32_t>(-1)), rel(1u), rel(static_cast<std::uint32_t>(-3)),
            rel(3u), true, true, true};
  }
  return {-d, d, -3 * d, 3 * d, i + h < ek, i >= 3 * h, i + 3 * h < ek};
}

// Visits every node of a box with extents e[0..ndim) whose values live at v[sum idx_k * str_k].
// For each node in coding order it computes the prediction from already visited nodes and stores
// v[off] = code(off, prediction, level, diff, has_diff). Level 0 is the finest half-stride;
// anchors get the top level. diff (cubic or quadratic minus linear, when has_diff) measures the
// local curvature change, a kink detector both coder sides can compute: it selects contexts.
// Along the axes of `wrap` neighbours are taken modulo the extent.
template <int Predictor, class Code>
void interp_order_p(std::uint32_t ndim, const std::uint32_t* e, const std::int64_t* str,
                    std::uint32_t wrap, double* v, Code&& code) {
  int top;
  const std::uint32_t s = coarsest_stride(ndim, e, wrap, top);
  std::uint32_t start[HJT_MAX_DIMS], step[HJT_MAX_DIMS], idx[HJT_MAX_DIMS];
  const std::uint32_t last = ndim - 1;
  auto rows = [&](auto&& row) { for_each_row(ndim, e, str, start, step, idx, row); };
  // Anchors: the nodes on the coarsest lattice, each predicted by the previous one.
  for (std::uint32_t k = 0; k < ndim; ++k) start[k] = 0, step[k] = s;
  double prev = 0.0;
  const std::int64_t anchor_inner = std::int64_t{s} * str[last];
  rows([&](std::int64_t off) {
    for (std::uint32_t i = 0; i < e[last]; i += s, off += anchor_inner)
      prev = v[off] = code(off, prev, top + 1, 0.0, false);
  });
  for (std::uint32_t h = s / 2, level = top - 1; h >= 1; h /= 2, --level) {
    const int lev = static_cast<int>(level);
    for (std::uint32_t k = 0; k < ndim; ++k) {
      pass_lattice(ndim, h, k, start, step);
      const std::int64_t d = std::int64_t{h} * str[k];
      const bool wk = (wrap >> k) & 1u;
      const std::uint32_t ek = e[k];
      const std::int64_t inner = std::int64_t{step[last]} * str[last];
      auto stencil = [&](std::uint32_t i) { return node_stencil(i, h, ek, wk, str[k]); };
      auto node = [&](std::int64_t off, const Stencil& t) {
        const double a = v[off + t.oa];
        const double b = t.hasb ? v[off + t.ob] : 0.0;
        const double a3 = t.left ? v[off + t.oa3] : 0.0;
        const double b3 = t.hasb && t.right ? v[off + t.ob3] : 0.0;
        double diff;
        bool has;
        const double pred = predict<Predictor>(a, b, a3, b3, t.hasb, t.left, t.right, diff, has);
        v[off] = code(off, pred, lev, diff, has);
      };
      if (k != last) {  // i is fixed along a row: one stencil per row
        rows([&](std::int64_t off) {
          const Stencil t = stencil(idx[k]);
          if (t.oa == -d && t.ob == d && t.oa3 == -3 * d && t.ob3 == 3 * d && t.hasb && t.left &&
              t.right) {
            for (std::uint32_t i = 0; i < e[last]; i += step[last], off += inner) {
              const double a = v[off - d], b = v[off + d], a3 = v[off - 3 * d],
                           b3 = v[off + 3 * d];
              double diff;
              bool has;
              const double pred = predict<Predictor>(a, b, a3, b3, true, true, true, diff, has);
              v[off] = code(off, pred, lev, diff, has);
            }
          } else {
            for (std::uint32_t i = 0; i < e[last]; i += step[last], off += inner) node(off, t);
          }
        });
      } else {  // the row runs along k: edge nodes take their stencil, interior ones the full one
        rows([&](std::int64_t off) {
          std::uint32_t i = h;
          for (; i < ek && i < 3 * h; i += 2 * h, off += d * 2) node(off, stencil(i));
          for (; i + 3 * h < ek; i += 2 * h, off += d * 2) {
            const double a = v[off - d], b = v[off + d], a3 = v[off - 3 * d], b3 = v[off + 3 * d];
            double diff;
            bool has;
            const double pred = predict<Predictor>(a, b, a3, b3, true, true, true, diff, has);
            v[off] = code(off, pred, lev, diff, has);
          }
          for (; i < ek; i += 2 * h, off += d * 2) node(off, stencil(i));
        });
      }
    }
    if (h == 1) break;
  }
}

template <class Code>
void interp_order(std::uint32_t ndim, const std::uint32_t* e, const std::int64_t* str,
                  int predictor, std::uint32_t wrap, double* v, Code&& code) {
  switch (predictor) {
    case kPredCubic:
      return interp_order_p<kPredCubic>(ndim, e, str, wrap, v, code);
    case kPredEno:
      return interp_order_p<kPredEno>(ndim, e, str, wrap, v, code);
    default:
      return interp_order_p<kPredLinear>(ndim, e, str, wrap, v, code);
  }
}

}  // namespace hjtab::coding
