// Model registry helpers: the spec names of the shipped models.
#include "hjtab/hjb/models.hpp"

#include <algorithm>

namespace hjtab::hjb {

bool is_model_name(std::string_view name) {
  return std::find(kModelNames.begin(), kModelNames.end(), name) != kModelNames.end();
}

}  // namespace hjtab::hjb
