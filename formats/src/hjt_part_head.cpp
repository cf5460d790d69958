// The head of a one-situation checkpoint (.hjt) read without its values: layout, header and
// METADATA checksums, and the grid, so a resumed build can trust it before copying its values.
#include <xxhash.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt_slabs.hpp"
#include "hjtab/formats/text_checks.hpp"

namespace hjtab::formats {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

void read_bytes(const fs::path& path, std::uint64_t offset, std::size_t n, Bytes& out) {
  std::ifstream in(path, std::ios::binary);
  out.resize(n);
  if (!in || !in.seekg(static_cast<std::streamoff>(offset)) ||
      !in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n)))
    throw Error(ErrorCode::kIo, path.string() + ": cannot read " + std::to_string(n) +
                                    " bytes at offset " + std::to_string(offset));
}

bool read_part_head(const fs::path& path, const Grid& grid, PartHead& head) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  try {
    Bytes b;
    read_bytes(path, 0, sizeof(hjt_file_header), b);
    hjt_file_header h;
    std::memcpy(&h, b.data(), sizeof h);
    if (std::memcmp(h.magic, HJT_MAGIC_BYTES, HJT_MAGIC_SIZE) != 0 ||
        h.endian_tag != HJT_ENDIAN_TAG || h.section_count != 4 ||
        h.section_entry_size != sizeof(hjt_section_entry) || h.file_size != fs::file_size(path))
      return false;
    std::vector<hjt_section_entry> e(h.section_count);
    Bytes t;
    read_bytes(path, h.section_table_offset, e.size() * sizeof(hjt_section_entry), t);
    std::memcpy(e.data(), t.data(), t.size());
    const std::uint64_t want = h.header_hash;
    h.header_hash = 0;
    if (XXH64(&h, sizeof h, XXH64(t.data(), t.size(), 0)) != want) return false;
    // The layout table_set_sections writes: METADATA, GRID, SITUATIONS, one float64 VALUES.
    if (e[0].type != HJT_SECTION_METADATA || e[1].type != HJT_SECTION_GRID ||
        e[3].type != HJT_SECTION_VALUES || e[3].codec != HJT_CODEC_RAW_F64 ||
        e[3].length != grid.size() * sizeof(double))
      return false;
    Bytes g;
    read_bytes(path, e[1].offset, e[1].length, g);
    const HjtSetHead probe{grid, {}, {{}}, {"{}"}, "{}", 0.0};
    if (g != table_set_head_sections(probe)[1].payload) return false;
    Bytes m;
    read_bytes(path, e[0].offset, e[0].length, m);
    if (XXH64(m.data(), m.size(), 0) != e[0].hash) return false;
    // A checkpoint too deep to parse safely is solved again, like any unreadable one.
    check_json_depth({reinterpret_cast<const char*>(m.data()), m.size()}, path.string());
    const auto meta = nlohmann::json::parse(m.begin(), m.end());
    head.situation_metadata = meta.at("situations").at(0).at("metadata").dump();
    head.values_offset = e[3].offset;
    head.values_hash = e[3].hash;
    return true;
  } catch (const std::exception&) {
    return false;  // a part we cannot read is solved again
  }
}

}  // namespace hjtab::formats
