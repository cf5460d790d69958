// Layered TILED (HJT_TILED_LAYERED): the coarse layer's geometry and the coding order of a
// brick's other nodes, shared by the compress/ encoder and the runtime's brick decoders.
#pragma once
#include <cstdint>

#include "hjtab/coding/interp_order.h"

namespace hjtab::coding {

// Along a periodic axis of even n the coarse layer (indices 2i) is periodic too and predictions
// wrap around the axis; along any other axis they stop at its ends.
inline bool layered_wraps(std::uint32_t n, bool periodic) { return periodic && n % 2 == 0; }
inline std::uint32_t coarse_extent(std::uint32_t n, bool periodic) {
  return layered_wraps(n, periodic) ? n / 2 : (n + 1) / 2;
}

// One brick and what its predictions may read besides its own nodes.
struct BrickGeometry {
  std::uint32_t ndim;
  std::uint32_t origin[HJT_MAX_DIMS];  // first node per axis (even: brick edges are even)
  std::uint32_t ext[HJT_MAX_DIMS];     // nodes per axis (the last brick of an axis is clipped)
  std::uint32_t n[HJT_MAX_DIMS];       // grid nodes per axis
  std::uint32_t wrap;                  // axes along which predictions wrap (layered_wraps)
  const double* coarse;                // the decoded coarse layer, row-major
  std::int64_t cstr[HJT_MAX_DIMS];     // its strides (the last is 1)
};

// Where neighbour i + m (m odd) of a node at local index i along axis k lies: kInBrick (at: its
// local index), kInCoarse (at: its coarse index; it is a coarse node only when the node's indices
// along the axes before k are even) or kNone (off a non-wrapping axis).
enum BrickSource { kNone = 0, kInBrick = 1, kInCoarse = 2 };
inline BrickSource brick_neighbor(const BrickGeometry& g, std::uint32_t k, std::uint32_t i, int m,
                                  std::int64_t& at) {
  const std::int64_t n = g.n[k];
  const bool w = (g.wrap >> k) & 1u;
  std::int64_t jg = std::int64_t{g.origin[k]} + i + m;
  if (w) {  // |m| <= 3: a few steps of n, no division (this runs for every edge node)
    while (jg < 0) jg += n;
    while (jg >= n) jg -= n;
  } else if (jg < 0 || jg >= n) {
    return kNone;
  }
  std::int64_t jl = jg - g.origin[k];
  if (w && jl < 0) jl += n;
  if (jl >= 0 && jl < g.ext[k]) {
    at = jl;
    return kInBrick;
  }
  at = jg / 2;
  return kInCoarse;
}

// The coarse offset of the node at local indices idx (axes other than `skip` and the last) with
// the last axis at the brick's first node.
inline std::int64_t coarse_row(const BrickGeometry& g, const std::uint32_t* idx,
                               std::uint32_t skip) {
  const std::uint32_t last = g.ndim - 1;
  std::int64_t o = std::int64_t{g.origin[last] / 2} * g.cstr[last];
  for (std::uint32_t j = 0; j < last; ++j)
    if (j != skip) o += std::int64_t{(g.origin[j] + idx[j]) / 2} * g.cstr[j];
  return o;
}

// Whether the neighbours along axis k of nodes at local indices idx outside the brick are coarse
// nodes: the nodes' indices along the axes before k are even (local parity = grid parity).
inline bool coarse_beyond(const std::uint32_t* idx, std::uint32_t k) {
  bool even = true;
  for (std::uint32_t j = 0; j < k; ++j) even = even && idx[j] % 2 == 0;
  return even;
}

// Copies the brick's coarse nodes (all local indices even) from the coarse layer into v.
inline void fill_coarse_nodes(const BrickGeometry& g, double* v, const std::int64_t* str) {
  std::uint32_t start[HJT_MAX_DIMS], step[HJT_MAX_DIMS], idx[HJT_MAX_DIMS];
  const std::uint32_t last = g.ndim - 1;
  for (std::uint32_t k = 0; k < g.ndim; ++k) start[k] = 0, step[k] = 2;
  const std::int64_t inner = 2 * str[last];
  for_each_row(g.ndim, g.ext, str, start, step, idx, [&](std::int64_t off) {
    const double* c = g.coarse + coarse_row(g, idx, last);
    for (std::uint32_t i = 0; i < g.ext[last]; i += 2, off += inner) v[off] = *c++;
  });
}

// The stencil of a brick node: the four neighbours' values (0 where absent) and which exist, as
// predict<> takes them (a, at -1, always exists: local indices of pass nodes are odd).
struct BrickStencil {
  const double* p[4];  // -1, +1, -3, +3: the value of the row's first node's neighbour
  std::int64_t step[4];
  bool has[4];
};

// The four neighbours' places along axis k of the nodes at index i (brick_neighbor).
struct NeighbourPlaces {
  BrickSource src[4];  // -1, +1, -3, +3
  std::int64_t at[4];
};
inline NeighbourPlaces neighbour_places(const BrickGeometry& g, std::uint32_t k, std::uint32_t i) {
  NeighbourPlaces n;
  const int m[4] = {-1, 1, -3, 3};
  for (int q = 0; q < 4; ++q) n.src[q] = brick_neighbor(g, k, i, m[q], n.at[q]);
  return n;
}

// The stencil along axis k of the row whose first node is at local indices idx and offset off
// (row nodes `inner` apart in v; their coarse neighbours 1 apart), from the places of
// neighbour_places(g, k, idx[k]): for passes along k < last.
inline BrickStencil row_stencil(const BrickGeometry& g, std::uint32_t k, const std::uint32_t* idx,
                                const NeighbourPlaces& n, const double* v, std::int64_t off,
                                const std::int64_t* str, std::int64_t inner) {
  BrickStencil s;
  const bool coarse = coarse_beyond(idx, k);
  std::int64_t crow = 0;
  bool crow_set = false;
  for (int q = 0; q < 4; ++q) {
    s.has[q] = n.src[q] == kInBrick || (n.src[q] == kInCoarse && coarse);
    s.p[q] = nullptr;
    s.step[q] = 0;
    if (n.src[q] == kInBrick) {
      s.p[q] = v + off + (n.at[q] - idx[k]) * str[k];
      s.step[q] = inner;
    } else if (s.has[q]) {
      if (!crow_set) crow = coarse_row(g, idx, k), crow_set = true;
      s.p[q] = g.coarse + crow + n.at[q] * g.cstr[k];
      s.step[q] = 1;
    }
  }
  return s;
}

// The stencil along the last axis of a node whose neighbours lie at `n` (neighbour_places at its
// index), in a row whose local index 0 is at offset row of v; crow: the coarse layer at the
// row's coarse index 0 along the last axis (used only when `coarse`, see coarse_beyond).
[[gnu::always_inline]] inline BrickStencil last_axis_stencil(const NeighbourPlaces& n,
                                                             bool coarse, const double* crow,
                                                             const double* v, std::int64_t row,
                                                             const std::int64_t* str,
                                                             std::uint32_t last) {
  BrickStencil s;
  for (int q = 0; q < 4; ++q) {
    s.has[q] = n.src[q] == kInBrick || (n.src[q] == kInCoarse && coarse);
    s.step[q] = 0;
    s.p[q] = n.src[q] == kInBrick ? v + row + n.at[q] * str[last]
             : s.has[q]           ? crow + n.at[q]
                                  : nullptr;
  }
  return s;
}

// The coarse layer at coarse index 0 along the last axis of the row at idx (coarse_row puts the
// last axis at the brick's first node).
inline const double* coarse_row_start(const BrickGeometry& g, const std::uint32_t* idx) {
  const std::uint32_t last = g.ndim - 1;
  return g.coarse + coarse_row(g, idx, last) - g.origin[last] / 2;
}

// predict<P> of the node j of a stencil's row.
template <int P>
inline double brick_predict(const BrickStencil& s, std::int64_t j, double& diff, bool& has) {
  const double a = s.p[0][j * s.step[0]];
  const double b = s.has[1] ? s.p[1][j * s.step[1]] : 0.0;
  const double a3 = s.has[2] ? s.p[2][j * s.step[2]] : 0.0;
  const double b3 = s.has[1] && s.has[3] ? s.p[3][j * s.step[3]] : 0.0;
  return predict<P>(a, b, a3, b3, s.has[1], s.has[2], s.has[3], diff, has);
}

// Visits a brick's non-coarse nodes in coding order: for each axis k, the nodes odd along k,
// even along the axes after k (any along those before), row by row as interp_order's finest
// level, and stores v[off] = code(off, prediction, k, diff, has_diff). The coarse nodes must be
// in v already (fill_coarse_nodes). A neighbour outside the brick is used when it is a coarse
// node; the brick's other neighbours are in other bricks and not used.
template <int P, class Code>
void brick_order_p(const BrickGeometry& g, double* v, const std::int64_t* str, Code&& code) {
  std::uint32_t start[HJT_MAX_DIMS], step[HJT_MAX_DIMS], idx[HJT_MAX_DIMS];
  const std::uint32_t last = g.ndim - 1;
  for (std::uint32_t k = 0; k < g.ndim; ++k) {
    pass_lattice(g.ndim, 1, k, start, step);
    const std::int64_t inner = std::int64_t{step[last]} * str[last];
    for_each_row(g.ndim, g.ext, str, start, step, idx, [&](std::int64_t off) {
      const int kk = static_cast<int>(k);
      if (k != last) {
        const BrickStencil s =
            row_stencil(g, k, idx, neighbour_places(g, k, idx[k]), v, off, str, inner);
        std::int64_t j = 0;
        for (std::uint32_t i = 0; i < g.ext[last]; i += 2, ++j, off += inner) {
          double diff;
          bool has;
          const double pred = brick_predict<P>(s, j, diff, has);
          v[off] = code(off, pred, kk, diff, has);
        }
      } else {
        const std::int64_t row = off - str[last];  // the row's local index 0
        const bool coarse = coarse_beyond(idx, last);
        const double* crow = coarse_row_start(g, idx);
        for (std::uint32_t i = 1; i < g.ext[last]; i += 2, off += inner) {
          const BrickStencil s =
              last_axis_stencil(neighbour_places(g, last, i), coarse, crow, v, row, str, last);
          double diff;
          bool has;
          const double pred = brick_predict<P>(s, 0, diff, has);
          v[off] = code(off, pred, kk, diff, has);
        }
      }
    });
  }
}

template <class Code>
void brick_order(const BrickGeometry& g, int predictor, double* v, const std::int64_t* str,
                 Code&& code) {
  switch (predictor) {
    case kPredCubic:
      return brick_order_p<kPredCubic>(g, v, str, code);
    case kPredEno:
      return brick_order_p<kPredEno>(g, v, str, code);
    default:
      return brick_order_p<kPredLinear>(g, v, str, code);
  }
}

}  // namespace hjtab::coding
