// The SL solvers for custom models of 4 states (the shapes of HJTAB_CUSTOM_SHAPES_D4).
#include "hjtab/hjb/custom/sl_instances.hpp"

namespace hjtab::hjb {
HJTAB_CUSTOM_SHAPES_D4(HJTAB_CUSTOM_SL_INSTANTIATE)
}  // namespace hjtab::hjb
