// Memory estimates checked before a reader allocates what a file declares, so a small file that
// declares a huge array is refused with the numbers instead of failing with std::bad_alloc.
#pragma once
#include <cstdint>
#include <string>

namespace hjtab::formats {

// A reader holds about this many float64 copies of an array at once while converting (read
// buffer, table, output encoding); measured: a 20000^2 .h5 -> .npy convert peaked at 9.4 GB.
inline constexpr double kConvertCopies = 3.0;

// The machine's physical memory in bytes (sysconf), the default limit.
std::uint64_t physical_memory_bytes();

// Throws hjtab::Error (kUnsupported) "<file>: <what> needs about X GiB, more than the memory
// limit of Y GiB (--max-memory)" when `bytes` exceeds `limit` (0: physical_memory_bytes()).
void check_memory(const std::string& file, const std::string& what, double bytes,
                  std::uint64_t limit);

// "1.5 GiB", "12 MiB", "800 bytes".
std::string format_bytes(double bytes);

// Parses "4G", "512M", "100000", "1.5T" (powers of 1024); throws kInvalidArgument naming `what`.
std::uint64_t parse_bytes(const std::string& text, const std::string& what);

}  // namespace hjtab::formats
