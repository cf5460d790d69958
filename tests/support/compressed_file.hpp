// Writes a one-situation .hjt whose VALUES section holds a compressed payload (tests, benchmarks).
#pragma once
#include <filesystem>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::test {

inline void write_compressed(const std::filesystem::path& path, const Table& table, const compress::Encoded& e) {
  TableSet set(table.grid, {});
  set.add({}, table);
  auto sections = formats::table_set_sections(set);
  for (auto& s : sections)
    if (s.type == HJT_SECTION_VALUES) {
      s.codec = e.codec_id;
      s.payload = e.payload;
      s.decoded_length = table.values.size() * sizeof(double);
    }
  formats::write_container(path, sections);
}

}  // namespace hjtab::test
