// libFuzzer target: arbitrary text as a build spec through hjb::plan_build (semi-Lagrangian and
// level-set validation included). Also checks the pre-parse depth bound against toml++: it
// refuses exactly the valid TOML whose tree is deeper than kMaxTomlDepth.
#include <toml++/toml.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/hjb/toml_limits.hpp"

namespace {

long depth(const toml::node& n) {
  long d = 0;
  if (const toml::table* t = n.as_table()) {
    for (auto&& [k, v] : *t) d = std::max(d, depth(v));
    return d + 1;
  }
  if (const toml::array* a = n.as_array()) {
    for (const toml::node& v : *a) d = std::max(d, depth(v));
    return d + 1;
  }
  return 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bool refused = false;
  try {
    hjtab::hjb::check_toml_depth(text, "fuzz.toml");
  } catch (const hjtab::Error&) {
    refused = true;  // inputs are at most a few KB: toml++ still parses them safely
  }
  try {
    const toml::table root = toml::parse(std::string_view(text), std::string_view("fuzz.toml"));
    const bool deep = depth(root) - 1 > hjtab::hjb::kMaxTomlDepth;
    if (deep != refused) std::abort();  // the bound missed a level, or counted one too many
  } catch (const toml::parse_error&) {
    return 0;
  }
  if (refused) return 0;
  try {
    const auto plan = hjtab::hjb::plan_build(text, "fuzz.toml");
    if (plan.situations.empty() || plan.grid.size() == 0) std::abort();
  } catch (const hjtab::Error&) {
  }
  return 0;
}
