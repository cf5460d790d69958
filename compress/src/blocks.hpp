// Cutting a grid into boxes (tiles, blocks) in row-major box order, as the runtime indexes them.
#pragma once
#include <cstdint>
#include <cstring>
#include <vector>

#include "hjtab/hjt_layout.h"
#include "hjtab/tables/grid.hpp"

namespace hjtab::compress::detail {

struct Box {
  std::uint32_t origin[HJT_MAX_DIMS];
  std::uint32_t ext[HJT_MAX_DIMS];
  std::uint64_t nodes;
  std::uint64_t offset;  // flat index of the origin in the grid
};

// want[k]: the box edge wanted along axis k (clipped to the axis); edges[k] receives it.
inline std::vector<Box> cut_boxes(const Grid& grid, const std::uint32_t* want,
                                  std::uint32_t* edges) {
  const std::size_t d = grid.ndim();
  std::uint32_t count[HJT_MAX_DIMS];
  std::uint64_t total = 1;
  for (std::size_t k = 0; k < d; ++k) {
    const auto n = static_cast<std::uint32_t>(grid.axis(k).n);
    edges[k] = want[k] < n ? want[k] : n;
    count[k] = (n + edges[k] - 1) / edges[k];
    total *= count[k];
  }
  std::vector<Box> boxes(total);
  std::uint32_t b[HJT_MAX_DIMS] = {};
  for (auto& box : boxes) {
    box.nodes = 1;
    box.offset = 0;
    for (std::size_t k = 0; k < d; ++k) {
      box.origin[k] = b[k] * edges[k];
      const auto n = static_cast<std::uint32_t>(grid.axis(k).n);
      box.ext[k] = n - box.origin[k] < edges[k] ? n - box.origin[k] : edges[k];
      box.nodes *= box.ext[k];
      box.offset += box.origin[k] * grid.stride(k);
    }
    for (std::size_t k = d; k-- > 0;)
      if (++b[k] < count[k])
        break;
      else
        b[k] = 0;
  }
  return boxes;
}

// Copies a box's values out of the grid array, row-major inside the box.
inline std::vector<double> gather(const Grid& grid, const Box& box, const double* v) {
  std::vector<double> out(box.nodes);
  const std::size_t d = grid.ndim();
  std::uint32_t i[HJT_MAX_DIMS] = {};
  for (std::uint64_t n = 0; n < box.nodes; ++n) {
    std::uint64_t off = box.offset;
    for (std::size_t k = 0; k < d; ++k) off += i[k] * grid.stride(k);
    out[n] = v[off];
    for (std::size_t k = d; k-- > 0;)
      if (++i[k] < box.ext[k])
        break;
      else
        i[k] = 0;
  }
  return out;
}

inline std::vector<Box> cut_boxes(const Grid& grid, std::uint32_t edge, std::uint32_t* edges) {
  std::uint32_t want[HJT_MAX_DIMS];
  for (auto& w : want) w = edge;
  return cut_boxes(grid, want, edges);
}

// Appends v's bytes (resize + memcpy: GCC 12 misreads the range insert into an empty vector as
// an overflow, -Wstringop-overflow).
template <typename T>
void put(std::vector<unsigned char>& out, const T& v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof v);
  std::memcpy(out.data() + at, &v, sizeof v);
}

}  // namespace hjtab::compress::detail
