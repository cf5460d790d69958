// The .hjt container (docs/format.md): a generic section writer, and TableSet <-> .hjt.
// Reading goes through the runtime's validating reader, so offline tools and the vehicle agree.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "hjtab/hjtab.h"
#include "hjtab/tables/table.hpp"

namespace hjtab::formats {

struct HjtSection {
  std::uint32_t type = 0;   // HJT_SECTION_*
  std::uint32_t codec = 0;  // HJT_CODEC_*
  std::uint32_t situation = 0xFFFFFFFFu;
  std::vector<unsigned char> payload;
  std::uint64_t decoded_length = 0;  // 0 means payload.size()
};

enum class ValueType { kFloat64, kFloat32 };

struct HjtWriteOptions {
  ValueType value_type = ValueType::kFloat64;
  std::string command;         // recorded in the provenance
};

// Writes sections into a container at `path` (temporary file, then rename). Offsets are 64-aligned.
void write_container(const std::filesystem::path& path, const std::vector<HjtSection>& sections);

// The METADATA, GRID, SITUATIONS and VALUES sections of a TableSet, for writers that add or
// replace sections (compressed VALUES, clouds) before write_container.
std::vector<HjtSection> table_set_sections(const TableSet& set, const HjtWriteOptions& options = {});

void write_hjt(const std::filesystem::path& path, const TableSet& set, const HjtWriteOptions& options = {});
void write_hjt(const std::filesystem::path& path, const Table& table, const HjtWriteOptions& options = {});

// Opens a .hjt through the runtime (all checks, every checksum); throws hjtab::Error with the
// runtime's status and detail, naming the file.
using HjtHandle = std::unique_ptr<hjt_table, void (*)(hjt_table*)>;
HjtHandle open_hjt(const std::filesystem::path& path);

// Reads and validates a .hjt (every checksum); throws hjtab::Error naming the file and the field.
TableSet read_hjt(const std::filesystem::path& path);

}  // namespace hjtab::formats
