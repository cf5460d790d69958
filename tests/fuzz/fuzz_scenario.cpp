// libFuzzer target: arbitrary text as a closed-loop scenario through sim::parse_scenario.
// Anything but a scenario with vehicles or hjtab::Error fails.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto sc = hjtab::sim::parse_scenario(
        std::string(reinterpret_cast<const char*>(data), size), "fuzz.toml");
    if (sc.vehicles.empty()) std::abort();  // [table] may be empty: plan_build refuses it later
  } catch (const hjtab::Error&) {
  }
  return 0;
}
