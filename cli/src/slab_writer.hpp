// A .hjt container written by slabs: every rank writes its nodes of every VALUES payload at the
// offsets all ranks compute from the section lengths; XXH64 states travel rank to rank.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/distributed/slab.hpp"

namespace hjtab::cli {

using SlabFileOpener =
    std::function<std::unique_ptr<hjb::SlabFile>(const std::filesystem::path& target)>;

// One process: a formats::AtomicFile.
std::unique_ptr<hjb::SlabFile> open_serial_slab_file(const std::filesystem::path& target);

// This rank's bytes of the j-th VALUES section (nodes first .. first + count, stored codec), and
// optionally the bytes they came from (`source`) whose XXH64 over all ranks must equal
// source_hashes[j] (a checkpoint read back: its checksum is checked while it is copied).
using SlabFill = std::function<void(std::size_t j, std::vector<unsigned char>& out,
                                    std::vector<unsigned char>& source)>;

// Collective. `sections` (rank 0; ignored elsewhere) are formats::table_set_sections of the set
// with empty value tables: METADATA, GRID, SITUATIONS with payloads, VALUES without. The file
// equals write_container of the complete sections byte for byte. Throws hjtab::Error on every
// rank alike when a source checksum differs.
void write_slab_container(hjb::SlabComm& comm, const SlabFileOpener& open,
                          const std::filesystem::path& path,
                          const std::vector<formats::HjtSection>& sections, std::size_t grid_nodes,
                          std::size_t first, std::size_t count, const SlabFill& fill,
                          const std::vector<std::uint64_t>& source_hashes = {});

// The head of a one-situation checkpoint (OUT.parts/situation-K.hjt), read without its values.
struct PartHead {
  std::uint64_t values_offset = 0, values_hash = 0;
  std::string situation_metadata;  // the VALUES table's metadata JSON (checksum checked)
};
// False when the file is missing, damaged or not a float64 checkpoint of `grid`.
bool read_part_head(const std::filesystem::path& path, const Grid& grid, PartHead& head);
// Bytes [offset, offset + n) of a file (throws hjtab::Error naming it).
void read_bytes(const std::filesystem::path& path, std::uint64_t offset, std::size_t n,
                std::vector<unsigned char>& out);

// Peak resident memory of this process (VmHWM) in bytes, 0 where /proc is missing.
double peak_resident_bytes();

}  // namespace hjtab::cli
