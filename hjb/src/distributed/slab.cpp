// Slab partition, halo bounds and the one-process SlabComm (periodic wrap onto itself).
#include "hjtab/hjb/distributed/slab.hpp"

#include <algorithm>
#include <string>

#include "hjtab/error.hpp"

namespace hjtab::hjb {

std::size_t SlabLayout::local(std::size_t g) const {
  const long off = static_cast<long>(g) - static_cast<long>(begin) + static_cast<long>(halo);
  long k = off;
  if (periodic) {
    const long n = static_cast<long>(n0);
    k = ((off % n) + n) % n;
  }
  if (k < 0 || static_cast<std::size_t>(k) >= window()) return kNone;
  return static_cast<std::size_t>(k);
}

SlabLayout partition_slabs(std::size_t n0, std::size_t slab, int rank, int size, bool periodic) {
  if (size < 1 || rank < 0 || rank >= size)
    throw Error(ErrorCode::kInvalidArgument,
                "slab partition: rank " + std::to_string(rank) + " of " + std::to_string(size));
  const std::size_t p = static_cast<std::size_t>(size), r = static_cast<std::size_t>(rank);
  const std::size_t base = n0 / p, extra = n0 % p;
  if (base == 0)
    throw Error(ErrorCode::kInvalidArgument,
                "--decompose: the first grid axis has " + std::to_string(n0) +
                    " nodes, fewer than " + std::to_string(size) +
                    " ranks; use fewer ranks or put a longer axis first");
  SlabLayout l;
  l.n0 = n0;
  l.slab = slab;
  l.begin = r * base + std::min(r, extra);
  l.end = l.begin + base + (r < extra ? 1 : 0);
  l.periodic = periodic;
  l.rank = rank;
  l.size = size;
  l.min_owned = base;
  return l;
}

void set_halo(SlabLayout& layout, std::size_t halo, const char* solver) {
  if (layout.size > 1 && halo > layout.min_owned)
    throw Error(ErrorCode::kInvalidArgument,
                std::string("--decompose (") + solver + "): the halo needs " +
                    std::to_string(halo) + " slabs of the first axis but a rank owns only " +
                    std::to_string(layout.min_owned) + " of its " + std::to_string(layout.n0) +
                    " nodes; use fewer ranks or a finer first axis");
  layout.halo = halo;
}

void SerialSlabComm::exchange(double* window, const SlabLayout& l) {
  if (!l.periodic || l.halo == 0) return;
  const std::size_t h = l.halo, s = l.slab, own = l.owned();
  for (std::size_t j = 0; j < h; ++j) {
    // Left halo j is global slab n0 - h + j, right halo j is global slab j (both mod n0).
    const std::size_t left_src = h + (own - h % own + j) % own;
    const std::size_t right_src = h + j % own;
    std::copy(window + left_src * s, window + (left_src + 1) * s, window + j * s);
    std::copy(window + right_src * s, window + (right_src + 1) * s, window + (h + own + j) * s);
  }
}

}  // namespace hjtab::hjb
