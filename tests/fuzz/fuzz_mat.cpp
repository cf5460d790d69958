// libFuzzer target: arbitrary bytes as a .mat file (v5, or v7.3 which is HDF5) through
// formats::read_mat, via a scratch file since matio opens a path. Anything but a consistent set
// or hjtab::Error fails.
#include <cstdint>
#include <cstdlib>

#include "hjtab/error.hpp"
#include "hjtab/formats/mat.hpp"
#include "scratch_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hjtab::fuzz::ScratchFile file("fuzz.mat");
  try {
    const auto set = hjtab::formats::read_mat(file.write(data, size));
    if (set.size() == 0) std::abort();
    for (std::size_t k = 0; k < set.size(); ++k)
      if (set.table(k).values.size() != set.grid().size()) std::abort();
  } catch (const hjtab::Error&) {
  }
  return 0;
}
