// The level-set solves of a 3-state Custom model (one dimension per file: compile time).
#include "custom_solve_impl.hpp"

namespace hjtab::hjb::levelset::detail {
template LevelSetResult solve_custom<3>(const std::shared_ptr<const CustomTables>&,
                                         const LevelSetProblem&, const LevelSetOptions&);
template LevelSetResult solve_custom_slab<3>(const std::shared_ptr<const CustomTables>&,
                                              const LevelSetProblem&, const LevelSetOptions&,
                                              hjb::SlabComm&, hjb::SlabLayout*);
}  // namespace hjtab::hjb::levelset::detail
