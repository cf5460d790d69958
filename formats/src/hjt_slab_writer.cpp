// Slab-parallel .hjt writing: offsets from section lengths, each rank's payload bytes at their
// place, XXH64 streaming states relayed in slab order, the header written last by rank 0.
#define XXH_STATIC_LINKING_ONLY  // XXH64_state_t as plain bytes, to relay it between ranks
#include <xxhash.h>

#include <cstring>
#include <stdexcept>

#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt_slabs.hpp"

namespace hjtab::formats {

namespace fs = std::filesystem;
using Bytes = std::vector<unsigned char>;

namespace {

class AtomicSlabFile final : public SlabFile {
 public:
  explicit AtomicSlabFile(const fs::path& target) : file_(target) {}
  void write_all(std::uint64_t offset, const unsigned char* data, std::size_t n) override {
    write(offset, data, n);
  }
  void write(std::uint64_t offset, const unsigned char* data, std::size_t n) override {
    if (n) file_.write_at(offset, {data, n});
  }
  void commit() override { file_.commit(); }

 private:
  AtomicFile file_;
};

std::size_t value_size(std::uint32_t codec) {
  if (codec == HJT_CODEC_RAW_F64) return sizeof(double);
  if (codec == HJT_CODEC_RAW_F32) return sizeof(float);
  throw Error(ErrorCode::kUnsupported,
              "slab writer: VALUES codec " + std::to_string(codec) + " is not a raw codec");
}

// The two streaming states of one section (stored bytes, source bytes) as relayed bytes.
struct Chain {
  XXH64_state_t out, source;
};

}  // namespace

std::unique_ptr<SlabFile> open_atomic_slab_file(const fs::path& target) {
  return std::make_unique<AtomicSlabFile>(target);
}

void write_slab_container(SlabRelay& comm, const SlabFileOpener& open, const fs::path& path,
                          const std::vector<HjtSection>& sections, std::size_t grid_nodes,
                          std::size_t first, std::size_t count, const SlabFill& fill,
                          const std::vector<std::uint64_t>& source_hashes) {
  const bool root = comm.rank() == 0, last = comm.rank() + 1 == comm.size();
  // Rank 0 knows every section's length (VALUES: grid nodes x value size); all ranks place them.
  Bytes table;
  if (root) {
    std::vector<hjt_section_entry> e(sections.size());
    for (std::size_t i = 0; i < sections.size(); ++i) {
      const HjtSection& s = sections[i];
      std::uint64_t length = s.payload.size(), hash = XXH64(s.payload.data(), length, 0);
      if (s.type == HJT_SECTION_VALUES) length = grid_nodes * value_size(s.codec), hash = 0;
      e[i] = {
          s.type,
          s.codec,
          s.situation,
          0,
          0,
          length,
          s.type == HJT_SECTION_VALUES ? length : (s.decoded_length ? s.decoded_length : length),
          hash};
    }
    table.resize(e.size() * sizeof(hjt_section_entry));
    if (!table.empty()) std::memcpy(table.data(), e.data(), table.size());
  }
  comm.broadcast(table, 0);
  std::vector<hjt_section_entry> entries(table.size() / sizeof(hjt_section_entry));
  if (!entries.empty()) std::memcpy(entries.data(), table.data(), table.size());
  const std::uint64_t file_size = place_sections(entries);
  auto next_offset = [&](std::size_t i) {
    return i + 1 < entries.size() ? entries[i + 1].offset : file_size;
  };
  static const unsigned char zeros[HJT_ALIGNMENT] = {};

  std::unique_ptr<SlabFile> file = open(path);
  std::vector<std::uint64_t> digests, source_digests;
  Bytes out, source, relay(sizeof(Chain));
  std::size_t j = 0;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    hjt_section_entry& e = entries[i];
    if (e.type != HJT_SECTION_VALUES) continue;
    const std::size_t size = value_size(e.codec);
    out.clear();
    source.clear();
    // One rank's failure here (a checkpoint it cannot read) must end the job, not leave the
    // others in the next collective: a RankError of the same class, which an MPI build turns into
    // MPI_Abort with that class's exit code (anything else aborts there too, as internal).
    try {
      fill(j, out, source);
    } catch (const Error& error) {
      throw RankError(error.code(), path.string() + ": rank " + std::to_string(comm.rank()) + ": " +
                                        error.what());
    }
    if (out.size() != count * size)
      throw std::runtime_error("slab writer: a slab of " + std::to_string(out.size()) +
                               " bytes, expected " + std::to_string(count * size));
    file->write_all(e.offset + first * size, out.data(), out.size());
    if (last) {  // the padding after the payload, so the file reaches its length without holes
      const std::uint64_t end = e.offset + e.length;
      file->write(end, zeros, static_cast<std::size_t>(next_offset(i) - end));
    }
    Chain c;
    if (root) {
      XXH64_reset(&c.out, 0);
      XXH64_reset(&c.source, 0);
    } else {
      comm.receive_left(relay);
      if (relay.size() != sizeof c) throw std::runtime_error("slab writer: a torn checksum relay");
      std::memcpy(&c, relay.data(), sizeof c);
    }
    XXH64_update(&c.out, out.data(), out.size());
    XXH64_update(&c.source, source.data(), source.size());
    std::memcpy(relay.data(), &c, sizeof c);
    comm.send_right(relay);
    if (last) {
      digests.push_back(XXH64_digest(&c.out));
      source_digests.push_back(XXH64_digest(&c.source));
    }
    ++j;
  }
  // The last rank holds every VALUES checksum; every rank checks the sources, rank 0 the header.
  Bytes sums(2 * j * sizeof(std::uint64_t));
  if (last && j) {
    std::memcpy(sums.data(), digests.data(), j * sizeof(std::uint64_t));
    std::memcpy(sums.data() + j * sizeof(std::uint64_t), source_digests.data(),
                j * sizeof(std::uint64_t));
  }
  comm.broadcast(sums, comm.size() - 1);
  digests.resize(j);
  source_digests.resize(j);
  std::memcpy(digests.data(), sums.data(), j * sizeof(std::uint64_t));
  std::memcpy(source_digests.data(), sums.data() + j * sizeof(std::uint64_t),
              j * sizeof(std::uint64_t));
  for (std::size_t s = 0; s < source_hashes.size() && s < j; ++s)
    if (source_hashes[s] != source_digests[s])
      throw Error(ErrorCode::kFormat,
                  path.string() + ": the checkpoint of VALUES section " + std::to_string(s) +
                      " has checksum " + std::to_string(source_digests[s]) + ", its header says " +
                      std::to_string(source_hashes[s]) + "; delete it and run again");
  if (root) {
    j = 0;
    for (hjt_section_entry& e : entries)
      if (e.type == HJT_SECTION_VALUES) e.hash = digests[j++];
    const Bytes head = container_head(entries, file_size);
    file->write(0, head.data(), head.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (entries[i].type == HJT_SECTION_VALUES) continue;
      const Bytes& p = sections[i].payload;
      file->write(entries[i].offset, p.data(), p.size());
      const std::uint64_t end = entries[i].offset + p.size();
      file->write(end, zeros, static_cast<std::size_t>(next_offset(i) - end));
    }
  }
  file->commit();
}

}  // namespace hjtab::formats
