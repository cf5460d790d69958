// Writing .hjt containers: section payloads, 64-byte alignment, XXH64 hashes, the metadata JSON.
#include <xxhash.h>
#include <zstd.h>

#include <chrono>
#include <cstring>
#include <ctime>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/text_checks.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/version.hpp"
#include "metadata_dictionary.hpp"

namespace hjtab::formats {

namespace {

using Bytes = std::vector<unsigned char>;

template <typename T>
void append(Bytes& out, const T& v) {
  const auto* p = reinterpret_cast<const unsigned char*>(&v);
  out.insert(out.end(), p, p + sizeof(T));
}

void append_name(Bytes& out, const std::string& s, std::size_t width) {
  Bytes field(width, 0);
  std::memcpy(field.data(), s.data(), std::min(s.size(), width));
  out.insert(out.end(), field.begin(), field.end());
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json parse_object(const std::string& text, const std::string& what) {
  check_json_depth(text, what + " metadata");
  nlohmann::json j = nlohmann::json::parse(text.empty() ? "{}" : text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw Error(ErrorCode::kInvalidArgument, what + " metadata is not a JSON object: " + text.substr(0, 80));
  return j;
}

}  // namespace

std::uint64_t place_sections(std::vector<hjt_section_entry>& entries) {
  if (entries.size() > HJT_MAX_SECTIONS) throw Error(ErrorCode::kInvalidArgument, "too many sections");
  auto align = [](std::uint64_t x) { return (x + HJT_ALIGNMENT - 1) / HJT_ALIGNMENT * HJT_ALIGNMENT; };
  std::uint64_t offset = align(sizeof(hjt_file_header) + entries.size() * sizeof(hjt_section_entry));
  for (hjt_section_entry& e : entries) {
    e.offset = offset;
    offset = align(offset + e.length);
  }
  return offset;
}

std::vector<unsigned char> container_head(const std::vector<hjt_section_entry>& entries,
                                          std::uint64_t file_size) {
  const std::uint64_t table_offset = sizeof(hjt_file_header);
  hjt_file_header h{};
  std::memcpy(h.magic, HJT_MAGIC_BYTES, HJT_MAGIC_SIZE);
  h.format_major = HJT_FORMAT_MAJOR;
  h.format_minor = HJT_FORMAT_MINOR;
  h.endian_tag = HJT_ENDIAN_TAG;
  h.header_size = sizeof(hjt_file_header);
  h.section_entry_size = sizeof(hjt_section_entry);
  h.section_count = static_cast<std::uint32_t>(entries.size());
  h.section_table_offset = table_offset;
  h.file_size = file_size;
  const auto* table_bytes = reinterpret_cast<const unsigned char*>(entries.data());
  const std::size_t table_size = entries.size() * sizeof(hjt_section_entry);
  h.header_hash = XXH64(&h, sizeof h, XXH64(table_bytes, table_size, 0));
  const std::uint64_t first = entries.empty() ? (table_offset + HJT_ALIGNMENT - 1) / HJT_ALIGNMENT * HJT_ALIGNMENT
                                              : entries[0].offset;
  Bytes head(static_cast<std::size_t>(first), 0);
  std::memcpy(head.data(), &h, sizeof h);
  if (table_size) std::memcpy(head.data() + table_offset, table_bytes, table_size);
  return head;
}

namespace {
void write_sections(const std::filesystem::path& path, const std::vector<HjtSection>& sections,
                    bool verify) {
  std::vector<hjt_section_entry> entries(sections.size());
  for (std::size_t i = 0; i < sections.size(); ++i) {
    const HjtSection& s = sections[i];
    entries[i] = {s.type, s.codec, s.situation, 0, 0, s.payload.size(),
                  s.decoded_length ? s.decoded_length : s.payload.size(), XXH64(s.payload.data(), s.payload.size(), 0)};
  }
  const std::uint64_t file_size = place_sections(entries);
  const Bytes head = container_head(entries, file_size);
  AtomicFile out(path);
  out.write(head);
  std::uint64_t written = head.size();
  static const unsigned char zeros[HJT_ALIGNMENT] = {};
  for (std::size_t i = 0; i < sections.size(); ++i) {
    out.write(sections[i].payload);
    written += sections[i].payload.size();
    const std::uint64_t next = i + 1 < sections.size() ? entries[i + 1].offset : file_size;
    out.write({zeros, static_cast<std::size_t>(next - written)});
    written = next;
  }
  // The runtime's own open (layout, every field, every checksum) before the file takes the name,
  // so no writer can produce a file the vehicle refuses, nor replace a good one with it.
  if (!verify) return out.commit();
  out.commit([&](const std::filesystem::path& temp) {
    hjt_status status = HJT_OK;
    char detail[256] = {};
    hjt_table* t = hjt_open_ex(temp.c_str(), &status, detail, sizeof detail);
    if (!t)
      throw Error(ErrorCode::kInvalidArgument,
                  path.string() + ": not written, the runtime would refuse it: " +
                      hjt_status_message(status) + " (" + detail + ")");
    hjt_close(t);
  });
}
}  // namespace

void write_container(const std::filesystem::path& path, const std::vector<HjtSection>& sections) {
  write_sections(path, sections, false);
}

void write_checked_container(const std::filesystem::path& path,
                             const std::vector<HjtSection>& sections) {
  write_sections(path, sections, true);
}

std::vector<HjtSection> table_set_head_sections(const HjtSetHead& set, const HjtWriteOptions& options) {
  const std::size_t count = set.parameters.size();
  if (count == 0) throw Error(ErrorCode::kInvalidArgument, "cannot write an empty table set");
  if (set.situation_metadata.size() != count)
    throw Error(ErrorCode::kInvalidArgument, "table set head: " + std::to_string(set.situation_metadata.size()) +
                                                 " situation metadata for " + std::to_string(count) + " situations");
  const Grid& grid = set.grid;
  std::vector<HjtSection> sections;

  nlohmann::json meta;
  meta["format"] = {{"name", "hjt"}, {"major", HJT_FORMAT_MAJOR}, {"minor", HJT_FORMAT_MINOR}};
  nlohmann::json axes = nlohmann::json::array();
  for (const Axis& a : grid.axes())
    axes.push_back({{"name", a.name}, {"lo", a.lo}, {"hi", a.hi}, {"n", a.n}, {"periodic", a.periodic},
                    {"unit", a.unit}, {"spacing", a.spacing()}});
  meta["grid"] = {{"axes", axes}, {"outside_slope", set.outside_slope}};
  meta["value_type"] = options.value_type == ValueType::kFloat64 ? "float64" : "float32";
  meta["parameter_names"] = set.parameter_names;
  nlohmann::json situations = nlohmann::json::array();
  for (std::size_t k = 0; k < count; ++k) {
    nlohmann::json params = nlohmann::json::object();
    for (std::size_t j = 0; j < set.parameter_names.size(); ++j) params[set.parameter_names[j]] = set.parameters[k][j];
    situations.push_back({{"index", k}, {"parameters", params},
                          {"metadata", parse_object(set.situation_metadata[k], "situation " + std::to_string(k))}});
  }
  meta["situations"] = situations;
  meta["metadata"] = parse_object(set.metadata_json, "table set");
  meta["provenance"] = {{"library", "hjtab"}, {"version", kVersion}, {"command", options.command}, {"created", utc_now()}};
  const std::string text = meta.dump(1);
  sections.push_back({HJT_SECTION_METADATA, HJT_CODEC_NONE, HJT_NO_SITUATION, Bytes(text.begin(), text.end()), 0});

  Bytes g;
  append(g, hjt_grid_header{static_cast<std::uint32_t>(grid.ndim()), 0, set.outside_slope});
  for (const Axis& a : grid.axes()) {
    append(g, a.lo);
    append(g, a.hi);
    append(g, static_cast<std::uint32_t>(a.n));
    append(g, static_cast<std::uint32_t>(a.periodic ? HJT_AXIS_PERIODIC : 0u));
    append_name(g, a.name, HJT_NAME_SIZE);
    append_name(g, a.unit, HJT_UNIT_SIZE);
  }
  sections.push_back({HJT_SECTION_GRID, HJT_CODEC_NONE, HJT_NO_SITUATION, std::move(g), 0});

  Bytes s;
  append(s, hjt_situations_header{static_cast<std::uint32_t>(count), static_cast<std::uint32_t>(set.parameter_names.size())});
  for (const auto& name : set.parameter_names) append_name(s, name, HJT_NAME_SIZE);
  for (std::size_t k = 0; k < count; ++k)
    for (double p : set.parameters[k]) append(s, p);
  sections.push_back({HJT_SECTION_SITUATIONS, HJT_CODEC_NONE, HJT_NO_SITUATION, std::move(s), 0});

  for (std::size_t k = 0; k < count; ++k)
    sections.push_back({HJT_SECTION_VALUES,
                        options.value_type == ValueType::kFloat64 ? std::uint32_t{HJT_CODEC_RAW_F64}
                                                                  : std::uint32_t{HJT_CODEC_RAW_F32},
                        static_cast<std::uint32_t>(k), {}, 0});
  return sections;
}

std::vector<HjtSection> table_set_sections(const TableSet& set, const HjtWriteOptions& options) {
  HjtSetHead head{set.grid(), set.parameter_names(), {}, {}, set.metadata_json, set.outside_slope};
  for (std::size_t k = 0; k < set.size(); ++k) {
    head.parameters.push_back(set.parameters(k));
    head.situation_metadata.push_back(set.table(k).metadata_json);
  }
  std::vector<HjtSection> sections = table_set_head_sections(head, options);
  std::size_t k = 0;
  for (HjtSection& sec : sections) {
    if (sec.type != HJT_SECTION_VALUES) continue;
    const auto& v = set.table(k++).values;
    if (options.value_type == ValueType::kFloat64) {
      sec.payload.resize(v.size() * sizeof(double));
      std::memcpy(sec.payload.data(), v.data(), sec.payload.size());
    } else {
      sec.payload.resize(v.size() * sizeof(float));
      for (std::size_t i = 0; i < v.size(); ++i) {
        const auto f = static_cast<float>(v[i]);
        std::memcpy(sec.payload.data() + i * sizeof f, &f, sizeof f);
      }
    }
  }
  return sections;
}

void pack_metadata(HjtSection& metadata) {
  if (metadata.type != HJT_SECTION_METADATA || metadata.codec != HJT_CODEC_NONE) return;
  const std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> cctx(ZSTD_createCCtx(), &ZSTD_freeCCtx);
  if (!cctx) throw Error(ErrorCode::kIo, "METADATA: cannot allocate a zstd context");
  Bytes packed(ZSTD_compressBound(metadata.payload.size()));
  // The frame records its content size (the reader checks it against decoded_length) and no
  // dictionary ID (a raw-content dictionary, as the text lacks the zstd dictionary magic, has
  // none: the codec names it).
  ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_compressionLevel, 19);
  ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_contentSizeFlag, 1);
  ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_checksumFlag, 0);  // the section hash covers it
  ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_dictIDFlag, 0);
  const auto& dict = detail::kMetadataDictionary;
  if (ZSTD_isError(ZSTD_CCtx_loadDictionary(cctx.get(), dict.data(), dict.size())))
    throw Error(ErrorCode::kInvalidArgument, "METADATA: zstd refused the metadata dictionary");
  const std::size_t n = ZSTD_compress2(cctx.get(), packed.data(), packed.size(), metadata.payload.data(),
                                       metadata.payload.size());
  if (ZSTD_isError(n)) throw Error(ErrorCode::kInvalidArgument, std::string("METADATA: zstd: ") + ZSTD_getErrorName(n));
  if (n >= metadata.payload.size()) return;  // tiny metadata: the text itself is smaller
  packed.resize(n);
  metadata.decoded_length = metadata.payload.size();
  metadata.payload = std::move(packed);
  metadata.codec = HJT_CODEC_ZSTD;
}

void write_hjt(const std::filesystem::path& path, const TableSet& set, const HjtWriteOptions& options) {
  write_checked_container(path, table_set_sections(set, options));
}

void write_hjt(const std::filesystem::path& path, const Table& table, const HjtWriteOptions& options) {
  TableSet set(table.grid, {});
  set.add({}, table);
  write_hjt(path, set, options);
}

}  // namespace hjtab::formats
