// XXH64 (xxHash, 64-bit), the checksum of every .hjt payload; written here so the runtime needs no library.
#pragma once
#include <cstddef>
#include <cstdint>

namespace hjtab::runtime::detail {
std::uint64_t xxh64(const void* data, std::size_t length, std::uint64_t seed);
}
