// libFuzzer target: arbitrary bytes as a v5 .mat file through formats::read_mat, via a scratch
// file since matio opens a path. Anything but a consistent set or hjtab::Error fails. v7.3 files
// are skipped: they are HDF5, whose library is not safe on hostile files (tests/fuzz/known/).
#include <cstdint>
#include <cstdlib>

#include "hjtab/error.hpp"
#include "hjtab/formats/mat.hpp"
#include "scratch_file.hpp"

// Declared sizes over 64 MiB are refused by the reader, as --max-memory 64M would (F9).
constexpr std::uint64_t kMaxMemory = std::uint64_t{64} << 20;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const hjtab::fuzz::ScratchFile file("fuzz.mat");
  if (size >= 128 && data[124] + data[125] == 2 && data[124] * data[125] == 0) return 0;  // 0x0200
  try {
    const auto set = hjtab::formats::read_mat(file.write(data, size), "data", kMaxMemory);
    if (set.size() == 0) std::abort();
    for (std::size_t k = 0; k < set.size(); ++k)
      if (set.table(k).values.size() != set.grid().size()) std::abort();
  } catch (const hjtab::Error&) {
  }
  return 0;
}
