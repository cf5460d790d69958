// A .hjt held in memory as header + sections, so a test can set any field (header, section entry,
// payload bytes) and get the file back with valid XXH64 section hashes and header hash: crafted
// files then reach the checks behind the checksums, as an attacker's would.
#pragma once
#include <xxhash.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "hjtab/hjt_layout.h"

namespace hjtab::test {

struct HjtPart {
  hjt_section_entry entry;
  std::vector<unsigned char> payload;
};

// The header hash as the runtime checks it: the header with header_hash = 0, seeded by the
// section table's hash.
inline std::uint64_t hjt_header_hash(const hjt_file_header& h, const unsigned char* table,
                                     std::size_t table_bytes) {
  hjt_file_header z = h;
  z.header_hash = 0;
  return XXH64(&z, sizeof z, XXH64(table, table_bytes, 0));
}

// Recomputes header_hash in place (after poking raw header or section-table bytes).
inline void rehash_header(std::vector<unsigned char>& b) {
  hjt_file_header h;
  std::memcpy(&h, b.data(), sizeof h);
  const std::size_t table = std::size_t{h.section_count} * sizeof(hjt_section_entry);
  if (h.section_table_offset > b.size() || table > b.size() - h.section_table_offset)
    return;  // no table to hash
  h.header_hash = hjt_header_hash(h, b.data() + h.section_table_offset, table);
  std::memcpy(b.data(), &h, sizeof h);
}

class HjtPatch {
 public:
  hjt_file_header header{};
  std::vector<HjtPart> parts;

  // Splits a well-formed file (as the project's writer makes it) into its parts.
  explicit HjtPatch(const std::vector<unsigned char>& b) {
    if (b.size() < sizeof header) throw std::invalid_argument("not a .hjt file");
    std::memcpy(&header, b.data(), sizeof header);
    for (std::uint32_t i = 0; i < header.section_count; ++i) {
      HjtPart p;
      std::memcpy(&p.entry, b.data() + header.section_table_offset + i * sizeof p.entry,
                  sizeof p.entry);
      p.payload.assign(b.begin() + static_cast<std::ptrdiff_t>(p.entry.offset),
                       b.begin() + static_cast<std::ptrdiff_t>(p.entry.offset + p.entry.length));
      parts.push_back(std::move(p));
    }
  }

  // The nth section of a type.
  HjtPart& section(std::uint32_t type, std::uint32_t nth = 0) {
    for (HjtPart& p : parts)
      if (p.entry.type == type && nth-- == 0) return p;
    throw std::out_of_range("no such section");
  }

  template <typename T>
  static void poke(HjtPart& p, std::size_t offset, T value) {
    if (offset + sizeof value > p.payload.size()) throw std::out_of_range("poke past the payload");
    std::memcpy(p.payload.data() + offset, &value, sizeof value);
  }
  template <typename T>
  static T peek(const HjtPart& p, std::size_t offset) {
    T v;
    std::memcpy(&v, p.payload.data() + offset, sizeof v);
    return v;
  }

  // The file: payloads placed at 64-aligned offsets after the table, each entry's length and hash
  // set from its payload (and decoded_length for codec NONE; the rest kept as set), then the
  // header hash. Poke the result and call rehash_header for a table the writer would not make.
  std::vector<unsigned char> bytes() const {
    auto align = [](std::uint64_t x) {
      return (x + HJT_ALIGNMENT - 1) / HJT_ALIGNMENT * HJT_ALIGNMENT;
    };
    hjt_file_header h = header;
    h.section_count = static_cast<std::uint32_t>(parts.size());
    h.section_table_offset = sizeof h;
    std::vector<hjt_section_entry> table;
    std::uint64_t at = align(sizeof h + parts.size() * sizeof(hjt_section_entry));
    for (const HjtPart& p : parts) {
      hjt_section_entry e = p.entry;
      e.offset = at;
      e.length = p.payload.size();
      e.hash = XXH64(p.payload.data(), p.payload.size(), 0);
      if (e.codec == HJT_CODEC_NONE) e.decoded_length = e.length;  // as the writer sets it
      table.push_back(e);
      at = align(at + p.payload.size());
    }
    h.file_size = at;
    std::vector<unsigned char> b(at, 0);
    const std::size_t table_bytes = table.size() * sizeof(hjt_section_entry);
    if (table_bytes) std::memcpy(b.data() + sizeof h, table.data(), table_bytes);
    for (std::size_t i = 0; i < parts.size(); ++i)
      if (!parts[i].payload.empty())
        std::memcpy(b.data() + table[i].offset, parts[i].payload.data(), parts[i].payload.size());
    h.header_hash = hjt_header_hash(h, b.data() + sizeof h, table_bytes);
    std::memcpy(b.data(), &h, sizeof h);
    return b;
  }
};

// A GRID payload with the given axes (no validation: tests make absurd ones on purpose).
struct RawAxis {
  double lo, hi;
  std::uint32_t n;
  std::uint32_t flags = 0;
};
inline std::vector<unsigned char> grid_payload(const std::vector<RawAxis>& axes,
                                               double outside_slope = 1.0) {
  std::vector<unsigned char> g(sizeof(hjt_grid_header) + axes.size() * sizeof(hjt_axis_record), 0);
  const hjt_grid_header gh{static_cast<std::uint32_t>(axes.size()), 0, outside_slope};
  std::memcpy(g.data(), &gh, sizeof gh);
  for (std::size_t k = 0; k < axes.size(); ++k) {
    hjt_axis_record a{};
    a.lo = axes[k].lo;
    a.hi = axes[k].hi;
    a.n = axes[k].n;
    a.flags = axes[k].flags;
    a.name[0] = static_cast<char>('a' + k);
    std::memcpy(g.data() + sizeof gh + k * sizeof a, &a, sizeof a);
  }
  return g;
}

}  // namespace hjtab::test
