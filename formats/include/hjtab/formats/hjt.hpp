// The .hjt container (docs/format.md): a generic section writer, and TableSet <-> .hjt.
// Reading goes through the runtime's validating reader, so offline tools and the vehicle agree.
#pragma once
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "hjtab/hjt_layout.h"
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
// Writes what it is given, also what the runtime refuses (tests craft such files with it).
void write_container(const std::filesystem::path& path, const std::vector<HjtSection>& sections);
// write_container that first opens the written temporary with the runtime (hjt_open_ex: layout,
// fields, checksums) and refuses with kInvalidArgument, naming the runtime's detail, before the
// rename; an existing file at `path` then stays as it was. write_hjt and the CLI use this one.
void write_checked_container(const std::filesystem::path& path,
                             const std::vector<HjtSection>& sections);

// For writers that write payloads themselves (MPI-IO, one slab per rank): sets each entry's offset
// (64-aligned, after the section table, in order) from its length and returns the file size.
std::uint64_t place_sections(std::vector<hjt_section_entry>& entries);
// The header (header_hash included) and section table of placed entries with their hashes,
// zero-padded up to the first payload: the bytes write_container puts before the payloads.
std::vector<unsigned char> container_head(const std::vector<hjt_section_entry>& entries,
                                          std::uint64_t file_size);

// The METADATA, GRID, SITUATIONS and VALUES sections of a TableSet, for writers that add or
// replace sections (compressed VALUES, clouds) before write_container.
std::vector<HjtSection> table_set_sections(const TableSet& set, const HjtWriteOptions& options = {});

// What table_set_sections needs of a set besides its values, for writers that write the values
// themselves by slabs (no process holds a whole table).
struct HjtSetHead {
  Grid grid;
  std::vector<std::string> parameter_names;
  std::vector<std::vector<double>> parameters;   // one per situation
  std::vector<std::string> situation_metadata;  // one JSON object per situation
  std::string metadata_json = "{}";
  double outside_slope = 0.0;
};
// table_set_sections of such a set: the same METADATA, GRID and SITUATIONS, and its VALUES
// sections with their codec and an empty payload.
std::vector<HjtSection> table_set_head_sections(const HjtSetHead& head,
                                                const HjtWriteOptions& options = {});

// Replaces a METADATA section's JSON text by its zstd frame (codec HJT_CODEC_ZSTD, level 19, the
// "hjt-metadata-1" dictionary; docs/format.md), kept only when smaller. For compressed files,
// whose metadata would otherwise be a sizeable part of the file; metadata_text reads it back.
void pack_metadata(HjtSection& metadata);

void write_hjt(const std::filesystem::path& path, const TableSet& set, const HjtWriteOptions& options = {});
void write_hjt(const std::filesystem::path& path, const Table& table, const HjtWriteOptions& options = {});

// Opens a .hjt through the runtime (all checks, every checksum); throws hjtab::Error with the
// runtime's status and detail, naming the file.
using HjtHandle = std::unique_ptr<hjt_table, void (*)(hjt_table*)>;
HjtHandle open_hjt(const std::filesystem::path& path);

// Copies of an open .hjt's sections as they are stored (payload bytes, codec, situation), in
// file order; `type` != 0 keeps that section type only (e.g. HJT_SECTION_CLOUD).
std::vector<HjtSection> copy_sections(const hjt_table* table, std::uint32_t type = 0);

// The METADATA JSON text of an open .hjt, the whole of it (docs/format.md "METADATA payload"),
// where read_hjt keeps only its "metadata" object; `name` names the file in errors.
std::string metadata_text(const hjt_table* table, const std::string& name);
// metadata_text of the file at `path` (opened with open_hjt).
std::string read_metadata_text(const std::filesystem::path& path);

// Reads and validates a .hjt (every checksum); throws hjtab::Error naming the file and the field.
// max_memory: bytes the decoded values may take (0: the machine's memory), checked before they are
// allocated, so a small compressed file that declares a huge grid is refused with the numbers.
TableSet read_hjt(const std::filesystem::path& path, std::uint64_t max_memory = 0);

}  // namespace hjtab::formats
