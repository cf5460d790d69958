// A .hjt written by slabs (every rank its nodes of every VALUES payload, at offsets all ranks
// compute from the section lengths; XXH64 states relayed rank to rank), and the head of a
// one-situation checkpoint read without its values. formats/ knows no MPI: the ranks' relay and
// the shared file are the two small interfaces below (pipeline/ adapts hjb::SlabComm,
// distributed/ implements SlabFile over MPI-IO).
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hjtab/formats/hjt.hpp"

namespace hjtab::formats {

// What the slab writer needs of the ranks; every rank calls each operation in the same order.
class SlabRelay {
 public:
  virtual ~SlabRelay() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  virtual void broadcast(std::vector<unsigned char>& bytes,
                         int root) = 0;                              // root's bytes everywhere
  virtual void receive_left(std::vector<unsigned char>& bytes) = 0;  // from rank - 1 (rank > 0)
  virtual void send_right(
      const std::vector<unsigned char>& bytes) = 0;  // to rank + 1 (not the last)
};

// One file written by every rank at its own offsets: a temporary beside the target that commit()
// renames onto it, so a crash leaves no half-written target.
class SlabFile {
 public:
  virtual ~SlabFile() = default;
  // Collective: every rank calls it the same number of times (n may be 0).
  virtual void write_all(std::uint64_t offset, const unsigned char* data, std::size_t n) = 0;
  virtual void write(std::uint64_t offset, const unsigned char* data,
                     std::size_t n) = 0;  // this rank
  virtual void commit() = 0;  // collective: flush to storage, close, rename onto the target
};

using SlabFileOpener =
    std::function<std::unique_ptr<SlabFile>(const std::filesystem::path& target)>;

// One process: an AtomicFile.
std::unique_ptr<SlabFile> open_atomic_slab_file(const std::filesystem::path& target);

// This rank's bytes of the j-th VALUES section (nodes first .. first + count, stored codec), and
// optionally the bytes they came from (`source`) whose XXH64 over all ranks must equal
// source_hashes[j] (a checkpoint read back: its checksum is checked while it is copied).
using SlabFill = std::function<void(std::size_t j, std::vector<unsigned char>& out,
                                    std::vector<unsigned char>& source)>;

// Collective. `sections` (rank 0; ignored elsewhere) are table_set_head_sections of the set:
// METADATA, GRID, SITUATIONS with payloads, VALUES without. The file equals write_container of
// the complete sections byte for byte. Throws hjtab::Error on every rank alike when a source
// checksum differs, hjtab::RankError when this rank's fill fails.
void write_slab_container(SlabRelay& ranks, const SlabFileOpener& open,
                          const std::filesystem::path& path,
                          const std::vector<HjtSection>& sections, std::size_t grid_nodes,
                          std::size_t first, std::size_t count, const SlabFill& fill,
                          const std::vector<std::uint64_t>& source_hashes = {});

// The head of a one-situation float64 .hjt (a build checkpoint), read without its values.
struct PartHead {
  std::uint64_t values_offset = 0, values_hash = 0;
  std::string situation_metadata;  // the VALUES table's metadata JSON (checksum checked)
};
// False when the file is missing, damaged or not a float64 one-situation file of `grid`.
bool read_part_head(const std::filesystem::path& path, const Grid& grid, PartHead& head);
// Bytes [offset, offset + n) of a file (throws hjtab::Error naming it).
void read_bytes(const std::filesystem::path& path, std::uint64_t offset, std::size_t n,
                std::vector<unsigned char>& out);

}  // namespace hjtab::formats
