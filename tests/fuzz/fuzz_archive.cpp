// libFuzzer target: the Boost archive loader; the first byte picks text, XML or binary, the rest
// is the archive. Anything but a loaded set or hjtab::Error (a crash, another exception) fails.
#include <cstdint>
#include <cstdlib>

#include "hjtab/error.hpp"
#include "hjtab/formats/archive.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto kind = static_cast<hjtab::formats::ArchiveKind>(data[0] % 3);
  try {
    const auto set = hjtab::formats::load_archive_bytes({data + 1, size - 1}, kind, "fuzz.archive");
    if (set.size() == 0 || set.table(0).values.size() != set.grid().size()) std::abort();
  } catch (const hjtab::Error&) {
  }
  return 0;
}
