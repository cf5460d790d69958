// The list of custom-model shapes, for the message of an unsupported one.
#include "hjtab/hjb/custom/custom_model.hpp"

namespace hjtab::hjb {

std::string custom_shapes_text() {
  std::string out;
#define HJTAB_CUSTOM_TEXT(D, C, Dd) \
  out += (out.empty() ? "" : ", ") + std::string("(") + #D + ", " + #C + ", " + #Dd + ")";
  HJTAB_CUSTOM_SHAPES(HJTAB_CUSTOM_TEXT)
#undef HJTAB_CUSTOM_TEXT
  return out;
}

}  // namespace hjtab::hjb
