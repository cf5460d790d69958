// libFuzzer target: arbitrary bytes as an .h5 file through formats::read_h5 (libhdf5 opens a path,
// so each input goes through a scratch file). Anything but a consistent set or hjtab::Error fails.
#include <cstdint>
#include <cstdlib>

#include "hjtab/error.hpp"
#include "hjtab/formats/hdf5.hpp"
#include "scratch_file.hpp"

// Declared sizes over 64 MiB are refused by the reader, as --max-memory 64M would (F9).
constexpr std::uint64_t kMaxMemory = std::uint64_t{64} << 20;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hjtab::fuzz::ScratchFile file("fuzz.h5");
  try {
    const auto set = hjtab::formats::read_h5(file.write(data, size), "", kMaxMemory);
    if (set.size() == 0) std::abort();
    for (std::size_t k = 0; k < set.size(); ++k)
      if (set.table(k).values.size() != set.grid().size()) std::abort();
  } catch (const hjtab::Error&) {
  }
  return 0;
}
