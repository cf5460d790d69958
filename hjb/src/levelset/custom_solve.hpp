// The per-dimension solves of a Custom model: declared here, defined in custom_solve_impl.hpp
// and instantiated once per D in custom_solve_<D>.cpp (each a separate compile).
#pragma once
#include <cstddef>
#include <memory>

#include "custom_tables.hpp"
#include "hjtab/hjb/distributed/slab.hpp"

namespace hjtab::hjb::levelset::detail {

template <std::size_t D>
LevelSetResult solve_custom(const std::shared_ptr<const CustomTables>& tables,
                            const LevelSetProblem& prob, const LevelSetOptions& opt);
template <std::size_t D>
LevelSetResult solve_custom_slab(const std::shared_ptr<const CustomTables>& tables,
                                 const LevelSetProblem& prob, const LevelSetOptions& opt,
                                 hjb::SlabComm& comm, hjb::SlabLayout* layout_out);

}  // namespace hjtab::hjb::levelset::detail
