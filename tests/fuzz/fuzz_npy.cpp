// libFuzzer target: arbitrary bytes through formats::parse_npy and the value conversion; every
// input is either parsed consistently or refused with hjtab::Error.
#include <cstdint>
#include <cstdlib>

#include "hjtab/error.hpp"
#include "hjtab/formats/npy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto a = hjtab::formats::parse_npy({data, size}, "fuzz.npy");
    if (a.data.size() != a.count() * a.item_size) std::abort();  // the parser's own invariant
    if (a.kind == 'S') {
      if (a.count() == 1) (void)a.to_text();
    } else if (a.count() <= (1u << 20)) {
      (void)a.to_doubles();
    }
  } catch (const hjtab::Error&) {
  }
  return 0;
}
