// Opening a .hjt: map or borrow the bytes, then validate every field and checksum before any use.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "codec/codec_table.h"
#include "table/table_internal.h"
#include "table/xxh64.h"

namespace {

using hjtab::runtime::detail::xxh64;

constexpr std::uint64_t kMaxNodes = 1ULL << 40;  // far beyond any table that fits in memory
constexpr std::uint32_t kMaxSituations = HJT_MAX_SITUATIONS;
constexpr std::uint32_t kMaxParams = 64;

struct Report {
  hjt_status* status;
  char* detail;
  std::size_t detail_size;

  hjt_table* fail(hjt_status s, const char* fmt, ...) const __attribute__((format(printf, 3, 4))) {
    if (status) *status = s;
    if (detail && detail_size > 0) {
      va_list args;
      va_start(args, fmt);
      std::vsnprintf(detail, detail_size, fmt, args);
      va_end(args);
    }
    return nullptr;
  }
};

// What an open may still allocate (hjt_open_options.max_memory): every allocation is taken from
// it, from the declared sizes, before it is made.
struct Budget {
  std::uint64_t limit, used;

  bool take(std::uint64_t bytes, const char* what, const Report& r) {
    if (bytes <= limit - used) {
      used += bytes;
      return true;
    }
    r.fail(HJT_ERR_NO_MEMORY, "%s: %llu bytes, over the open's memory budget (%llu of %llu bytes left; hjt_open_options.max_memory)",
           what, static_cast<unsigned long long>(bytes), static_cast<unsigned long long>(limit - used),
           static_cast<unsigned long long>(limit));
    return false;
  }
};

const char* section_name(std::uint32_t type) {
  switch (type) {
    case HJT_SECTION_METADATA: return "METADATA";
    case HJT_SECTION_GRID: return "GRID";
    case HJT_SECTION_SITUATIONS: return "SITUATIONS";
    case HJT_SECTION_VALUES: return "VALUES";
    case HJT_SECTION_CLOUD: return "CLOUD";
  }
  return "unknown";
}

void copy_name(char* out, const char* in, std::size_t n) {
  std::memcpy(out, in, n);
  out[n] = '\0';  // a full-width name has no NUL of its own
}

void free_table(hjt_table* t) {
  if (!t) return;
  std::free(t->param_names);
  std::free(t->params);
  if (t->values)
    for (std::uint32_t k = 0; k < t->situation_count; ++k) hjtab::runtime::detail::free_compressed(t->values[k]);
  std::free(t->values);
  std::free(t->sections);
  hjtab::runtime::detail::cache_destroy(t->cache);
  if (t->mapping) munmap(t->mapping, t->mapping_size);
  std::free(t);
}

// Index of the first node of a RAW_F64 / RAW_F32 payload that is NaN or infinite; count if none.
std::uint64_t first_non_finite(const void* data, std::uint64_t count, std::uint64_t elem) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::uint64_t i = 0; i < count; ++i) {
    bool ok;
    if (elem == 8) {
      double v;
      std::memcpy(&v, p + i * 8, sizeof v);
      ok = std::isfinite(v);
    } else {
      float v;
      std::memcpy(&v, p + i * 4, sizeof v);
      ok = std::isfinite(v);
    }
    if (!ok) return i;
  }
  return count;
}

// Reads the GRID payload into the table; returns false (with the report filled) on a bad grid.
bool parse_grid(hjt_table* t, const unsigned char* p, std::uint64_t len, const Report& r) {
  hjt_grid_header gh;
  if (len < sizeof gh) return r.fail(HJT_ERR_LAYOUT, "GRID section is %llu bytes, shorter than its header", static_cast<unsigned long long>(len)), false;
  std::memcpy(&gh, p, sizeof gh);
  if (gh.flags != 0) return r.fail(HJT_ERR_LAYOUT, "GRID header flags = 0x%x, expected 0 (reserved)", gh.flags), false;
  if (gh.ndim < 1 || gh.ndim > HJT_MAX_DIMS)
    return r.fail(HJT_ERR_LAYOUT, "GRID ndim = %u, expected 1..%d", gh.ndim, HJT_MAX_DIMS), false;
  if (len != sizeof gh + gh.ndim * sizeof(hjt_axis_record))
    return r.fail(HJT_ERR_LAYOUT, "GRID section is %llu bytes, expected %zu for %u axes",
                  static_cast<unsigned long long>(len), sizeof gh + gh.ndim * sizeof(hjt_axis_record), gh.ndim), false;
  if (!std::isfinite(gh.outside_slope) || gh.outside_slope < 0)
    return r.fail(HJT_ERR_LAYOUT, "GRID outside_slope = %g, expected a finite value >= 0", gh.outside_slope), false;
  t->ndim = gh.ndim;
  t->outside_slope = gh.outside_slope;
  std::uint64_t count = 1;
  for (std::uint32_t k = 0; k < gh.ndim; ++k) {
    hjt_axis_record a;
    std::memcpy(&a, p + sizeof gh + k * sizeof a, sizeof a);
    const bool periodic = (a.flags & HJT_AXIS_PERIODIC) != 0;
    if (!(std::isfinite(a.lo) && std::isfinite(a.hi) && a.lo < a.hi))
      return r.fail(HJT_ERR_LAYOUT, "GRID axis %u has lo = %g, hi = %g, expected finite lo < hi", k, a.lo, a.hi), false;
    if (a.n < 2 || a.n > (1u << 30))
      return r.fail(HJT_ERR_LAYOUT, "GRID axis %u has n = %u, expected 2..2^30", k, a.n), false;
    if ((a.flags & ~HJT_AXIS_PERIODIC) != 0)
      return r.fail(HJT_ERR_LAYOUT, "GRID axis %u has unknown flags 0x%x", k, a.flags), false;
    auto& ax = t->axes[k];
    ax.lo = a.lo;
    ax.hi = a.hi;
    ax.n = a.n;
    ax.periodic = periodic;
    ax.spacing = (a.hi - a.lo) / (periodic ? a.n : a.n - 1);
    ax.inv_spacing = 1.0 / ax.spacing;
    // hi - lo can overflow to inf, a tiny range gives a denormal or zero step: no usable index.
    if (!std::isnormal(ax.spacing) || !std::isfinite(ax.inv_spacing))
      return r.fail(HJT_ERR_LAYOUT, "GRID axis %u has spacing %g, expected a normal (finite, non-zero, not denormal) number", k, ax.spacing), false;
    copy_name(ax.name, a.name, HJT_NAME_SIZE);
    copy_name(ax.unit, a.unit, HJT_UNIT_SIZE);
    // Divide before multiplying: count * n must not wrap (5 axes can multiply to 2^64 + 21).
    if (count > kMaxNodes / a.n) return r.fail(HJT_ERR_LAYOUT, "GRID has more than 2^40 nodes (axes 0..%u already)", k), false;
    count *= a.n;
  }
  t->node_count = count;
  std::uint64_t stride = 1;
  for (std::uint32_t k = gh.ndim; k-- > 0;) {
    t->strides[k] = stride;
    stride *= t->axes[k].n;
  }
  return true;
}

bool parse_situations(hjt_table* t, const unsigned char* p, std::uint64_t len, Budget& budget, const Report& r) {
  hjt_situations_header sh;
  if (len < sizeof sh) return r.fail(HJT_ERR_LAYOUT, "SITUATIONS section shorter than its header"), false;
  std::memcpy(&sh, p, sizeof sh);
  if (sh.count < 1 || sh.count > kMaxSituations)
    return r.fail(HJT_ERR_LAYOUT, "SITUATIONS count = %u, expected 1..2^24", sh.count), false;
  if (sh.param_count > kMaxParams)
    return r.fail(HJT_ERR_LAYOUT, "SITUATIONS param_count = %u, expected 0..%u", sh.param_count, kMaxParams), false;
  // Every situation needs its own VALUES section: a larger count is refused before allocating.
  if (sh.count > t->section_count)
    return r.fail(HJT_ERR_MISSING, "SITUATIONS count = %u, more than the file's %u sections (one VALUES section per situation)",
                  sh.count, t->section_count), false;
  const std::uint64_t expect = sizeof sh + std::uint64_t{sh.param_count} * HJT_NAME_SIZE +
                               std::uint64_t{sh.count} * sh.param_count * sizeof(double);
  if (len != expect)
    return r.fail(HJT_ERR_LAYOUT, "SITUATIONS section is %llu bytes, expected %llu",
                  static_cast<unsigned long long>(len), static_cast<unsigned long long>(expect)), false;
  const std::uint64_t bytes = std::uint64_t{sh.count} * sizeof(hjtab::runtime::detail::ValueArray) +
                              std::uint64_t{sh.param_count} * (HJT_NAME_SIZE + 1) + std::uint64_t{sh.count} * sh.param_count * sizeof(double);
  if (!budget.take(bytes, "the situations", r)) return false;
  t->situation_count = sh.count;
  t->param_count = sh.param_count;
  t->values = static_cast<hjtab::runtime::detail::ValueArray*>(std::calloc(sh.count, sizeof(hjtab::runtime::detail::ValueArray)));
  if (sh.param_count > 0) {
    t->param_names = static_cast<char(*)[HJT_NAME_SIZE + 1]>(std::calloc(sh.param_count, HJT_NAME_SIZE + 1));
    t->params = static_cast<double*>(std::calloc(std::size_t{sh.count} * sh.param_count, sizeof(double)));
  }
  if (!t->values || (sh.param_count > 0 && (!t->param_names || !t->params)))
    return r.fail(HJT_ERR_NO_MEMORY, "cannot allocate %u situations", sh.count), false;
  const unsigned char* q = p + sizeof sh;
  for (std::uint32_t i = 0; i < sh.param_count; ++i, q += HJT_NAME_SIZE) copy_name(t->param_names[i], reinterpret_cast<const char*>(q), HJT_NAME_SIZE);
  if (sh.param_count > 0)  // params is NULL without parameters: memcpy(NULL, ..., 0) is UB
    std::memcpy(t->params, q, std::size_t{sh.count} * sh.param_count * sizeof(double));
  for (std::size_t i = 0; i < std::size_t{sh.count} * sh.param_count; ++i)
    if (!std::isfinite(t->params[i])) return r.fail(HJT_ERR_LAYOUT, "SITUATIONS parameter value %zu is not finite", i), false;
  return true;
}

hjt_table* open_validated(const unsigned char* data, std::size_t size, void* mapping, std::uint64_t limit, const Report& r) {
  hjt_table* t = nullptr;  // once allocated, it owns the mapping
  auto bail = [&](hjt_table* /*the report's nullptr*/) {
    if (t) free_table(t);
    else if (mapping) munmap(mapping, size);
    return static_cast<hjt_table*>(nullptr);
  };
  if (size < HJT_MAGIC_SIZE) return bail(r.fail(HJT_ERR_TRUNCATED, "file is %zu bytes, shorter than the magic", size));
  if (std::memcmp(data, HJT_MAGIC_BYTES, HJT_MAGIC_SIZE) != 0) return bail(r.fail(HJT_ERR_MAGIC, "the first 8 bytes are not the .hjt magic"));
  hjt_file_header h;
  if (size < sizeof h) return bail(r.fail(HJT_ERR_TRUNCATED, "file is %zu bytes, shorter than the 64-byte header", size));
  std::memcpy(&h, data, sizeof h);
  if (h.endian_tag != HJT_ENDIAN_TAG) {
    if (h.endian_tag == __builtin_bswap32(HJT_ENDIAN_TAG)) return bail(r.fail(HJT_ERR_ENDIAN, "endian tag is byte-swapped"));
    return bail(r.fail(HJT_ERR_LAYOUT, "endian tag = 0x%08x, expected 0x%08x", h.endian_tag, HJT_ENDIAN_TAG));
  }
  if (h.format_major != HJT_FORMAT_MAJOR)
    return bail(r.fail(HJT_ERR_VERSION, "format version %u.%u, this runtime reads major version %d",
                       h.format_major, h.format_minor, HJT_FORMAT_MAJOR));
  if (h.header_size != sizeof h || h.section_entry_size != sizeof(hjt_section_entry))
    return bail(r.fail(HJT_ERR_LAYOUT, "header_size = %u, section_entry_size = %u, expected %zu and %zu",
                       h.header_size, h.section_entry_size, sizeof h, sizeof(hjt_section_entry)));
  if (h.file_size > size)
    return bail(r.fail(HJT_ERR_TRUNCATED, "file is %zu bytes, its header says %llu", size, static_cast<unsigned long long>(h.file_size)));
  if (h.file_size < sizeof h) return bail(r.fail(HJT_ERR_LAYOUT, "file_size = %llu is smaller than the header", static_cast<unsigned long long>(h.file_size)));
  if (h.section_count > HJT_MAX_SECTIONS) return bail(r.fail(HJT_ERR_LAYOUT, "section_count = %u, at most %u allowed", h.section_count, HJT_MAX_SECTIONS));
  const std::uint64_t table_bytes = std::uint64_t{h.section_count} * sizeof(hjt_section_entry);
  if (h.section_table_offset < sizeof h || h.section_table_offset > h.file_size || table_bytes > h.file_size - h.section_table_offset)
    return bail(r.fail(HJT_ERR_LAYOUT, "section table (offset %llu, %u entries) lies outside the file",
                       static_cast<unsigned long long>(h.section_table_offset), h.section_count));
  {  // header hash: the header with its hash field zeroed, then the section table
    hjt_file_header zeroed = h;
    zeroed.header_hash = 0;
    unsigned char buf[sizeof h];
    std::memcpy(buf, &zeroed, sizeof h);
    const std::uint64_t hh = xxh64(buf, sizeof buf, xxh64(data + h.section_table_offset, table_bytes, 0));
    if (hh != h.header_hash) return bail(r.fail(HJT_ERR_HEADER_HASH, "header hash mismatch: stored %016llx, computed %016llx",
                                                static_cast<unsigned long long>(h.header_hash), static_cast<unsigned long long>(hh)));
  }
  // A required flag this runtime does not know changes how the file must be read: refuse it.
  if (h.required_flags & ~HJT_REQUIRED_FLAGS_KNOWN)
    return bail(r.fail(HJT_ERR_LAYOUT, "file header required_flags = 0x%x: bits 0x%x are unknown to this runtime",
                       h.required_flags, h.required_flags & ~HJT_REQUIRED_FLAGS_KNOWN));
  if (h.reserved != 0) return bail(r.fail(HJT_ERR_LAYOUT, "file header reserved = 0x%x, expected 0", h.reserved));
  Budget budget{limit, 0};
  if (!budget.take(sizeof(hjt_table) + table_bytes, "the table handle and section table", r)) return bail(nullptr);

  t = static_cast<hjt_table*>(std::calloc(1, sizeof(hjt_table)));
  if (!t) return bail(r.fail(HJT_ERR_NO_MEMORY, "cannot allocate the table handle"));
  t->base = data;
  t->size = h.file_size;
  t->mapping = mapping;
  t->mapping_size = size;
  t->section_count = h.section_count;
  t->sections = static_cast<hjt_section_entry*>(std::calloc(h.section_count ? h.section_count : 1, sizeof(hjt_section_entry)));
  if (!t->sections) return bail(r.fail(HJT_ERR_NO_MEMORY, "cannot allocate the section table"));
  std::memcpy(t->sections, data + h.section_table_offset, table_bytes);

  int grid = -1, situations = -1, metadata = -1;
  for (std::uint32_t i = 0; i < h.section_count; ++i) {
    const hjt_section_entry& s = t->sections[i];
    if (s.offset % HJT_ALIGNMENT != 0 || s.offset < sizeof h || s.offset > h.file_size || s.length > h.file_size - s.offset)
      return bail(r.fail(HJT_ERR_LAYOUT, "section %u (%s) at offset %llu, %llu bytes: misaligned or outside the file", i,
                         section_name(s.type), static_cast<unsigned long long>(s.offset), static_cast<unsigned long long>(s.length)));
    const std::uint64_t hash = xxh64(data + s.offset, s.length, 0);
    if (hash != s.hash) return bail(r.fail(HJT_ERR_CHECKSUM, "section %u (%s) checksum mismatch", i, section_name(s.type)));
    if (s.flags != 0) return bail(r.fail(HJT_ERR_LAYOUT, "section %u (%s) flags = 0x%x, expected 0 (reserved)", i, section_name(s.type), s.flags));
    // METADATA may be a zstd frame (hjtab compress): checked here for its size and frame magic,
    // decompressed by the tools only (the runtime never parses the metadata).
    const bool packed_meta = s.type == HJT_SECTION_METADATA && s.codec == HJT_CODEC_ZSTD;
    if (packed_meta) {
      static const unsigned char kZstdMagic[4] = {0x28, 0xB5, 0x2F, 0xFD};
      if (s.situation != HJT_NO_SITUATION || s.length < 4 || std::memcmp(data + s.offset, kZstdMagic, 4) != 0 ||
          s.decoded_length < 2 || s.decoded_length > HJT_MAX_METADATA_BYTES)
        return bail(r.fail(HJT_ERR_LAYOUT, "section %u (METADATA, zstd) has situation = %u, %llu bytes, decoded_length = %llu: "
                           "expected 0x%x, a zstd frame and 2 .. %llu decoded bytes", i, s.situation,
                           static_cast<unsigned long long>(s.length), static_cast<unsigned long long>(s.decoded_length),
                           HJT_NO_SITUATION, static_cast<unsigned long long>(HJT_MAX_METADATA_BYTES)));
    }
    if (!packed_meta && (s.type == HJT_SECTION_METADATA || s.type == HJT_SECTION_GRID || s.type == HJT_SECTION_SITUATIONS)) {
      if (s.codec != HJT_CODEC_NONE)
        return bail(r.fail(HJT_ERR_CODEC, "section %u (%s) has codec %u, expected 0 (NONE)%s", i, section_name(s.type), s.codec,
                           s.type == HJT_SECTION_METADATA ? " or 20 (ZSTD)" : ""));
      if (s.situation != HJT_NO_SITUATION || s.decoded_length != s.length)
        return bail(r.fail(HJT_ERR_LAYOUT, "section %u (%s) has situation = %u, decoded_length = %llu, expected 0x%x and its length %llu", i,
                           section_name(s.type), s.situation, static_cast<unsigned long long>(s.decoded_length), HJT_NO_SITUATION,
                           static_cast<unsigned long long>(s.length)));
    }
    int* slot = s.type == HJT_SECTION_GRID ? &grid : s.type == HJT_SECTION_SITUATIONS ? &situations
              : s.type == HJT_SECTION_METADATA ? &metadata : nullptr;
    if (slot) {
      if (*slot >= 0) return bail(r.fail(HJT_ERR_LAYOUT, "section %u: a second %s section", i, section_name(s.type)));
      *slot = static_cast<int>(i);
    }
  }
  if (grid < 0) return bail(r.fail(HJT_ERR_MISSING, "no GRID section"));
  if (situations < 0) return bail(r.fail(HJT_ERR_MISSING, "no SITUATIONS section"));
  if (metadata < 0) return bail(r.fail(HJT_ERR_MISSING, "no METADATA section"));
  const auto& gs = t->sections[grid];
  if (!parse_grid(t, data + gs.offset, gs.length, r)) return bail(nullptr);
  const auto& ss = t->sections[situations];
  if (!parse_situations(t, data + ss.offset, ss.length, budget, r)) return bail(nullptr);
  // Compressed metadata is not text: hjt_metadata answers NULL, the tools decompress the section.
  const bool meta_text = t->sections[metadata].codec == HJT_CODEC_NONE;
  t->metadata = meta_text ? reinterpret_cast<const char*>(data + t->sections[metadata].offset) : nullptr;
  t->metadata_length = meta_text ? t->sections[metadata].length : 0;

  // Every VALUES section is checked, with what decoding it needs at open summed, before any of
  // it is allocated or decoded.
  std::uint64_t load_bytes = 0;
  for (std::uint32_t i = 0; i < h.section_count; ++i) {
    const hjt_section_entry& s = t->sections[i];
    if (s.type != HJT_SECTION_VALUES) continue;
    if (s.situation >= t->situation_count)
      return bail(r.fail(HJT_ERR_LAYOUT, "section %u (VALUES) names situation %u of %u", i, s.situation, t->situation_count));
    if (t->values[s.situation].data) return bail(r.fail(HJT_ERR_LAYOUT, "section %u: a second VALUES section for situation %u", i, s.situation));
    const std::uint64_t elem = s.codec == HJT_CODEC_RAW_F64 ? 8 : s.codec == HJT_CODEC_RAW_F32 ? 4 : 0;
    hjtab::runtime::detail::ValueArray va{};
    va.data = data + s.offset;
    va.codec = s.codec;
    va.ops = hjtab::runtime::detail::codec_ops(s.codec);
    va.length = s.length;
    if (elem == 0) {
      if (!va.ops || !va.ops->compressed)
        return bail(r.fail(HJT_ERR_CODEC, "section %u (VALUES, situation %u) has codec %u", i, s.situation, s.codec));
      if (s.decoded_length != t->node_count * 8)
        return bail(r.fail(HJT_ERR_LAYOUT, "section %u (VALUES, situation %u) decodes to %llu bytes, the grid needs %llu",
                           i, s.situation, static_cast<unsigned long long>(s.decoded_length), static_cast<unsigned long long>(t->node_count * 8)));
      std::uint64_t bytes = 0;
      if (const char* why = hjtab::runtime::detail::check_compressed(t, va, &bytes))
        return bail(r.fail(HJT_ERR_LAYOUT, "section %u (VALUES, situation %u, codec %u): %s", i, s.situation, s.codec, why));
      load_bytes += bytes;  // each < 2^36: no overflow over 2^16 sections
    } else if (s.length != t->node_count * elem || s.decoded_length != s.length) {
      return bail(r.fail(HJT_ERR_LAYOUT, "section %u (VALUES, situation %u) is %llu bytes, the grid needs %llu",
                         i, s.situation, static_cast<unsigned long long>(s.length), static_cast<unsigned long long>(t->node_count * elem)));
    } else if (const std::uint64_t bad = first_non_finite(va.data, t->node_count, elem); bad < t->node_count) {
      // The C++ reader refuses a table with a NaN or infinite value; so does the runtime.
      return bail(r.fail(HJT_ERR_LAYOUT, "section %u (VALUES, situation %u) node %llu is not finite",
                         i, s.situation, static_cast<unsigned long long>(bad)));
    }
    t->values[s.situation] = va;
  }
  for (std::uint32_t k = 0; k < t->situation_count; ++k)
    if (!t->values[k].data) return bail(r.fail(HJT_ERR_MISSING, "no VALUES section for situation %u", k));
  if (!budget.take(load_bytes, "the compressed situations' open-time state (coarse layers, brick indexes, priors)", r))
    return bail(nullptr);
  bool tiled = false;
  std::uint64_t tiles = 0, slot_values = 1;
  for (std::uint32_t k = 0; k < t->situation_count; ++k) {
    const auto& va = t->values[k];
    if (!hjtab::runtime::detail::cached_codec(va.codec)) continue;
    tiled = true;
    tiles += va.block_count;
    if (va.block_values > slot_values) slot_values = va.block_values;
  }
  if (tiled) {  // the shared cache: its slots, their keys and stamps, the tile map (cache.cpp)
    const std::uint64_t slots = hjtab::runtime::detail::shared_cache_slots(t);
    const std::uint64_t cache_bytes = slots * (slot_values * sizeof(double) + 2 * sizeof(std::uint64_t)) +
                                      (t->situation_count + 1) * sizeof(std::uint64_t) + tiles * sizeof(std::uint32_t);
    if (!budget.take(cache_bytes, "the decoded-tile cache", r)) return bail(nullptr);
  }
  for (std::uint32_t k = 0; k < t->situation_count; ++k)
    if (!hjtab::runtime::detail::load_compressed(t, t->values[k]))
      return bail(r.fail(HJT_ERR_NO_MEMORY, "cannot allocate the open-time state of situation %u (codec %u)", k, t->values[k].codec));
  if (tiled && !(t->cache = hjtab::runtime::detail::cache_create(t, hjtab::runtime::detail::shared_cache_slots(t))))
    return bail(r.fail(HJT_ERR_NO_MEMORY, "cannot allocate the decoded-tile cache"));
  if (r.status) *r.status = HJT_OK;
  if (r.detail && r.detail_size) r.detail[0] = '\0';
  return t;
}

// The options' memory budget; false (report filled) on an unknown field value.
bool budget_of(const hjt_open_options* o, std::uint64_t& limit, const Report& r) {
  limit = HJT_DEFAULT_OPEN_MEMORY;
  if (!o) return true;
  if (o->reserved[0] || o->reserved[1] || o->reserved[2])
    return r.fail(HJT_ERR_ARGUMENT, "hjt_open_options.reserved is not 0"), false;
  if (o->max_memory) limit = o->max_memory;
  return true;
}

}  // namespace

extern "C" {

hjt_table* hjt_open_buffer_with(const void* data, size_t size, const hjt_open_options* options, hjt_status* status,
                                char* detail, size_t detail_size) {
  const Report r{status, detail, detail_size};
  std::uint64_t limit;
  if (!budget_of(options, limit, r)) return nullptr;
  if (!data) return r.fail(HJT_ERR_ARGUMENT, "null buffer");
  if (reinterpret_cast<std::uintptr_t>(data) % 8 != 0) return r.fail(HJT_ERR_ALIGNMENT, "buffer address is not 8-byte aligned");
  return open_validated(static_cast<const unsigned char*>(data), size, nullptr, limit, r);
}

hjt_table* hjt_open_buffer_ex(const void* data, size_t size, hjt_status* status, char* detail, size_t detail_size) {
  return hjt_open_buffer_with(data, size, nullptr, status, detail, detail_size);
}

hjt_table* hjt_open_buffer(const void* data, size_t size, hjt_status* status) {
  return hjt_open_buffer_with(data, size, nullptr, status, nullptr, 0);
}

hjt_table* hjt_open_with(const char* path, const hjt_open_options* options, hjt_status* status, char* detail,
                         size_t detail_size) {
  const Report r{status, detail, detail_size};
  std::uint64_t limit;
  if (!budget_of(options, limit, r)) return nullptr;
  if (!path) return r.fail(HJT_ERR_ARGUMENT, "null path");
  const int fd = ::open(path, O_RDONLY | O_CLOEXEC);
  if (fd < 0) return r.fail(HJT_ERR_IO, "%s: %s", path, std::strerror(errno));
  struct stat st;
  if (fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return r.fail(HJT_ERR_IO, "%s: %s", path, std::strerror(e));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    return r.fail(HJT_ERR_IO, "%s: not a regular file", path);
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  if (size == 0) {
    ::close(fd);
    return r.fail(HJT_ERR_TRUNCATED, "%s: empty file", path);
  }
  void* map = mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  const int e = errno;
  ::close(fd);
  if (map == MAP_FAILED) return r.fail(HJT_ERR_IO, "%s: mmap failed: %s", path, std::strerror(e));
  return open_validated(static_cast<const unsigned char*>(map), size, map, limit, r);
}

hjt_table* hjt_open_ex(const char* path, hjt_status* status, char* detail, size_t detail_size) {
  return hjt_open_with(path, nullptr, status, detail, detail_size);
}

hjt_table* hjt_open(const char* path, hjt_status* status) { return hjt_open_with(path, nullptr, status, nullptr, 0); }

void hjt_close(hjt_table* table) { free_table(table); }

}  // extern "C"
