// The SL solvers for custom models of 5 states (the shapes of HJTAB_CUSTOM_SHAPES_D5).
#include "hjtab/hjb/custom/sl_instances.hpp"

namespace hjtab::hjb {
HJTAB_CUSTOM_SHAPES_D5(HJTAB_CUSTOM_SL_INSTANTIATE)
}  // namespace hjtab::hjb
