// The pieces of the level-set build entry that the decomposed (slab) build shares: reading a
// situation's [levelset] section on the spec's [grid], and the table stored for a solve.
#pragma once
#include <string>

#include "hjtab/hjb/distributed/slab.hpp"
#include "hjtab/hjb/levelset/spec.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::hjb::detail {

// The [levelset] section of one situation's TOML; its axes default to [grid]'s and, with `grid`
// given, must equal it.
// With `slab` (a decomposed solve), target and obstacles are evaluated on this rank's slabs only.
hjb::levelset::LevelSetSpec read_levelset_situation(const std::string& situation_toml,
                                               const std::string& source, const Grid* grid,
                                               SlabComm* slab = nullptr);

// V at the final time, or the time to reach when the section asks for it, with the summary.
Table levelset_table(const hjb::levelset::LevelSetSpec& spec, const hjb::levelset::LevelSetResult& r);
// That table's metadata (the summary, what is stored).
std::string levelset_metadata(const hjb::levelset::LevelSetSpec& spec,
                              const hjb::levelset::LevelSetResult& r);

}  // namespace hjtab::hjb::detail
