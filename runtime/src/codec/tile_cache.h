// Values of the cached codecs (TILED, ZFP with HJTAB_RUNTIME_ZFP) through a decoded-tile cache.
#pragma once
#include <cstdint>

#include "table/table_internal.h"

namespace hjtab::runtime::detail {

// The value of node g of a cached situation (its tile looked up, decoded on a miss).
double cached_node(const hjt_table* t, hjt_cache* cache, std::uint32_t situation,
                   const std::uint32_t* g);

}  // namespace hjtab::runtime::detail
