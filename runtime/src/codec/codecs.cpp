// Runtime decoders of the compressed VALUES codecs: TILED (through the cache), BLOCKQ, TT.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

#include "hjtab/coding/interp_order.h"
#include "hjtab/coding/range_decoder.h"
#include "table/table_internal.h"
#include "codec/brick_decode.h"
#include "codec/tiled_decode.h"

namespace hjtab::detail {
namespace {

constexpr std::uint64_t kMaxTileValues = 1ULL << 24;  // a decoded tile must fit a cache slot

std::uint64_t read_u64(const unsigned char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
std::uint32_t read_u32(const unsigned char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// a * b, false when it does not fit 64 bits (every product of declared sizes goes through it).
bool mul(std::uint64_t a, std::uint64_t b, std::uint64_t& out) {
  return !__builtin_mul_overflow(a, b, &out);
}

// Entries k >= ndim of a header's per-axis array: unused, written as 0.
bool tail_zero(const std::uint32_t* a, std::uint32_t from, std::uint32_t size) {
  for (std::uint32_t k = from; k < size; ++k)
    if (a[k] != 0) return false;
  return true;
}

// Shared by TILED, BLOCKQ and ZFP: block edges, block grid, strides; nullptr when consistent.
const char* parse_blocks(const hjt_table* t, ValueArray& va, std::uint32_t ndim,
                         std::uint32_t count, const std::uint32_t* block) {
  if (ndim != t->ndim) return "header ndim differs from the grid";
  if (!tail_zero(block, ndim, HJT_MAX_DIMS)) return "block edge of an axis beyond ndim is not 0";
  std::uint64_t n = 1, vals = 1;
  for (std::uint32_t k = 0; k < ndim; ++k) {
    if (block[k] < 1 || block[k] > t->axes[k].n) return "block edge outside 1..n of its axis";
    va.block[k] = block[k];
    va.block_grid[k] = (t->axes[k].n + block[k] - 1) / block[k];
    if (!mul(n, va.block_grid[k], n)) return "block count overflows 64 bits";
    vals *= block[k];  // <= 2^24 * 2^32: no overflow
    if (vals > kMaxTileValues) return "block larger than 2^24 nodes";
  }
  if (n != count) return "block count does not match the grid and block edges";
  std::uint64_t stride = 1;
  for (std::uint32_t k = ndim; k-- > 0;) {
    va.block_stride[k] = stride;
    stride *= va.block_grid[k];
  }
  va.block_count = n;
  va.block_values = vals;
  // Exact for i < 2^32 / block (the error term i * (magic * block - 2^32) / 2^32 stays below 1).
  for (std::uint32_t k = 0; k < ndim; ++k)
    va.block_magic[k] =
        std::uint64_t{t->axes[k].n} * block[k] < (1ULL << 32) ? (1ULL << 32) / block[k] + 1 : 0;
  return nullptr;
}

// Offset table of count+1 uint64 entries after a 64-byte header: increasing, inside the payload.
const char* check_offsets64(const ValueArray& va, std::uint64_t count) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  // count < 2^32 (a u32 header field): the table's size cannot overflow.
  const std::uint64_t first = sizeof(hjt_tiled_header) + (count + 1) * 8;
  if (va.length < first) return "payload shorter than its block index";
  std::uint64_t prev = first;
  for (std::uint64_t i = 0; i <= count; ++i) {
    const std::uint64_t o = read_u64(p + sizeof(hjt_tiled_header) + i * 8);
    if (o < prev || o > va.length) return "block index not increasing or outside the payload";
    prev = o;
  }
  if (prev != va.length) return "last block offset is not the payload length";
  return nullptr;
}

// A LEB128 varint from [p, end): false when it runs past end or past 64 bits.
bool read_leb128(const unsigned char*& p, const unsigned char* end, std::uint64_t& v) {
  v = 0;
  for (int shift = 0; shift < 64 && p < end; shift += 7) {
    const unsigned char b = *p++;
    v |= std::uint64_t{b & 0x7fu} << shift;
    if (!(b & 0x80u)) return shift < 63 || (b & 0x7fu) <= 1u;
  }
  return false;
}

// The layer header of a layered TILED payload and where its three parts begin.
struct Layers {
  hjt_tiled_layers l;
  std::uint64_t begin[3];  // coarse stream, brick index, prior
  std::uint64_t bricks;    // offset of the first brick stream
};

void read_layers(const ValueArray& va, Layers& ls) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  std::memcpy(&ls.l, p + sizeof(hjt_tiled_header), sizeof ls.l);
  std::uint64_t at = sizeof(hjt_tiled_header) + sizeof ls.l;
  const std::uint64_t lengths[3] = {ls.l.coarse_length, ls.l.index_length, ls.l.prior_length};
  for (int i = 0; i < 3; ++i) ls.begin[i] = at, at += lengths[i];
  ls.bricks = at;
}

std::uint64_t coarse_nodes(const hjt_table* t, const ValueArray& va) {
  std::uint64_t n = 1;
  for (std::uint32_t k = 0; k < t->ndim; ++k) n *= va.coarse_ext[k];  // checked at parse
  return n;
}

// HJT_TILED_LAYERED: checks the layer lengths, the coarse layer's size and the whole brick index
// (nothing allocated or decoded: load_layered does that once the open's budget allows it).
const char* check_layered(const hjt_table* t, ValueArray& va, const hjt_tiled_header& h,
                          std::uint64_t& open_bytes) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  for (std::uint32_t k = 0; k < t->ndim; ++k)
    if (va.block[k] % 2 != 0 && va.block[k] != t->axes[k].n)
      return "layered brick edge odd and not a whole axis";
  if (va.length < sizeof h + sizeof(hjt_tiled_layers))
    return "payload shorter than its layer header";
  Layers ls;
  read_layers(va, ls);
  if (ls.l.reserved != 0) return "hjt_tiled_layers.reserved is not 0";
  std::uint64_t at = sizeof h + sizeof ls.l;
  for (const std::uint64_t len : {ls.l.coarse_length, ls.l.index_length, ls.l.prior_length}) {
    if (len > va.length - at) return "layer lengths run past the payload";
    at += len;
  }
  if ((ls.l.prior_length != 0) != ((h.flags & HJT_TILED_PRIOR) != 0))
    return "TILED prior flag and prior length disagree";
  std::uint64_t nodes = 1;
  std::uint32_t periodic = 0;
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const bool per = (h.wrap_axes >> k) & 1u;
    va.coarse_ext[k] = coarse_extent(t->axes[k].n, per);
    if (layered_wraps(t->axes[k].n, per)) periodic |= 1u << k;
    if (!mul(nodes, va.coarse_ext[k], nodes)) return "coarse layer size overflows 64 bits";
  }
  if (nodes > kMaxTileValues) return "coarse layer larger than 2^24 nodes";
  std::int64_t stride = 1;
  for (std::uint32_t k = t->ndim; k-- > 0;) va.coarse_str[k] = stride, stride *= va.coarse_ext[k];
  va.wrap = periodic;  // a layered brick wraps along these axes (brick_order)
  // Every brick takes at least one index byte, so block_count <= index_length from here on.
  const unsigned char* q = p + ls.begin[1];
  const unsigned char* qend = q + ls.l.index_length;
  std::uint64_t off = ls.bricks;
  for (std::uint64_t b = 0; b < va.block_count; ++b) {
    std::uint64_t entry;  // length << 2 | predictor
    if (!read_leb128(q, qend, entry)) return "brick index truncated or malformed";
    if ((entry >> 2) > va.length - off) return "brick streams run past the payload";
    off += entry >> 2;
  }
  if (q != qend) return "brick index longer than its bricks";
  if (off != va.length) return "brick streams do not end at the payload's end";
  open_bytes = nodes * sizeof(double) + (va.block_count + 1) * sizeof(std::uint64_t) +
               (ls.l.prior_length ? sizeof(ResidualModel) : 0);
  return nullptr;
}

// Allocates and decodes the coarse layer, the brick offsets and the prior of a checked payload.
bool load_layered(const hjt_table* t, ValueArray& va) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  Layers ls;
  read_layers(va, ls);
  va.coarse = static_cast<double*>(std::malloc(coarse_nodes(t, va) * sizeof(double)));
  va.brick_offsets =
      static_cast<std::uint64_t*>(std::malloc((va.block_count + 1) * sizeof(std::uint64_t)));
  if (ls.l.prior_length) va.prior = static_cast<ResidualModel*>(std::malloc(sizeof(ResidualModel)));
  if (!va.coarse || !va.brick_offsets || (ls.l.prior_length && !va.prior)) return false;
  decode_tile_stream(p + ls.begin[0], p + ls.begin[0] + ls.l.coarse_length, t->ndim, va.coarse_ext,
                     wrap_mask(t->ndim, va.coarse_ext, va.coarse_ext, va.wrap), va.step, va.coarse,
                     va.coarse_str);
  const unsigned char* q = p + ls.begin[1];
  const unsigned char* qend = q + ls.l.index_length;
  std::uint64_t off = ls.bricks;
  for (std::uint64_t b = 0; b < va.block_count; ++b) {
    std::uint64_t entry = 0;
    read_leb128(q, qend, entry);                    // checked by check_layered
    va.brick_offsets[b] = off << 2 | (entry & 3u);  // kept as the index has it
    off += entry >> 2;
  }
  va.brick_offsets[va.block_count] = off << 2;
  if (va.prior) decode_prior(p + ls.begin[2], p + ls.begin[2] + ls.l.prior_length, *va.prior);
  return true;
}

bool all_finite(const unsigned char* p, std::uint64_t count) {
  for (std::uint64_t i = 0; i < count; ++i) {
    double v;
    std::memcpy(&v, p + i * 8, sizeof v);
    if (!std::isfinite(v)) return false;
  }
  return true;
}

const char* check_tiled(const hjt_table* t, ValueArray& va, std::uint64_t& open_bytes) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  hjt_tiled_header h;  // hjt_zfp_header has the same layout
  if (va.length < sizeof h) return "payload shorter than its header";
  std::memcpy(&h, p, sizeof h);
  if (const char* e = parse_blocks(t, va, h.ndim, h.tile_count, h.tile)) return e;
  if (!(std::isfinite(h.step) && h.step >= 0)) return "step/tolerance not finite and >= 0";
  va.step = h.step;
  if (va.codec == HJT_CODEC_ZFP) {
    if (h.wrap_axes != 0 || h.flags != 0 || h.reserved != 0)
      return "hjt_zfp_header.reserved is not 0";
    if (kRuntimeZfp && h.ndim > 4) return "zfp handles 1 to 4 axes";
    return check_offsets64(va, va.block_count);
  }
  if (h.reserved != 0) return "hjt_tiled_header.reserved is not 0";
  if (h.flags & ~(HJT_TILED_PRIOR | HJT_TILED_LAYERED)) return "unknown TILED flags";
  if (h.wrap_axes >> h.ndim) return "wrap axes beyond ndim";
  va.flags = h.flags;
  va.wrap = h.wrap_axes;
  if (h.flags & HJT_TILED_LAYERED) return check_layered(t, va, h, open_bytes);
  if (const char* e = check_offsets64(va, va.block_count)) return e;
  if (h.flags & HJT_TILED_PRIOR) {
    const std::uint64_t beg = sizeof h + (va.block_count + 1) * 8, end = read_u64(p + sizeof h);
    if (end <= beg) return "TILED prior flagged but no prior before the first tile";
    open_bytes = sizeof(ResidualModel);
  }
  return nullptr;
}

const char* check_blockq(const hjt_table* t, ValueArray& va) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  hjt_blockq_header h;
  if (va.length < sizeof h + 8) return "payload shorter than its header";
  std::memcpy(&h, p, sizeof h);
  if (h.reserved[0] != 0 || h.reserved[1] != 0) return "hjt_blockq_header.reserved is not 0";
  if (const char* e = parse_blocks(t, va, h.ndim, h.block_count, h.block)) return e;
  if (!(std::isfinite(h.step) && h.step > 0)) return "step not finite and > 0";
  va.step = h.step;
  const std::uint64_t first = sizeof h + va.block_count * 4;  // block_count < 2^32
  if (va.length < first + 8) return "payload shorter than its block index";
  std::uint32_t ext[HJT_MAX_DIMS], origin[HJT_MAX_DIMS];
  for (std::uint64_t b = 0; b < va.block_count; ++b) {
    const std::uint64_t o = read_u32(p + sizeof h + b * 4);
    if (o < first || o + 5 > va.length - 8) return "block offset outside the payload";
    const std::uint32_t bits = p[o + 4];
    if (bits > 56 && bits != HJT_BLOCKQ_RAW_BITS) return "block bit width above 56";
    block_box(t, va, b, origin, ext);
    std::uint64_t nodes = 1;
    for (std::uint32_t k = 0; k < t->ndim; ++k) nodes *= ext[k];  // <= block_values <= 2^24
    if (o + 5 + (nodes * bits + 7) / 8 > va.length - 8) return "block data runs past the payload";
    // Values must be finite, as the C++ reader requires: base + step * (2^bits - 1) bounds them.
    if (bits == HJT_BLOCKQ_RAW_BITS) {
      if (!all_finite(p + o + 5, nodes)) return "block holds a value that is not finite";
      continue;
    }
    float base;
    std::memcpy(&base, p + o, sizeof base);
    const double top = static_cast<double>(base) + h.step * std::ldexp(1.0, static_cast<int>(bits));
    if (!std::isfinite(base) || !std::isfinite(top))
      return "block decodes to values that are not finite";
  }
  return nullptr;
}

const char* check_tt(const hjt_table* t, ValueArray& va) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  hjt_tt_header h;
  if (va.length < sizeof h) return "payload shorter than its header";
  std::memcpy(&h, p, sizeof h);
  if (h.reserved != 0 || h.reserved2 != 0) return "hjt_tt_header.reserved is not 0";
  if (h.ndim != t->ndim) return "header ndim differs from the grid";
  if (!tail_zero(h.rank, h.ndim + 1, HJT_MAX_DIMS + 1)) return "rank beyond ndim is not 0";
  if (h.rank[0] != 1 || h.rank[h.ndim] != 1) return "boundary ranks are not 1";
  std::uint64_t off = sizeof h;
  for (std::uint32_t k = 0; k <= h.ndim; ++k) {
    if (h.rank[k] < 1 || h.rank[k] > HJT_TT_MAX_RANK) return "rank outside 1..HJT_TT_MAX_RANK";
    va.rank[k] = h.rank[k];
  }
  for (std::uint32_t k = 0; k < h.ndim; ++k) {
    va.cores[k] = p + off;
    std::uint64_t core = 0;
    if (!mul(std::uint64_t{t->axes[k].n} * h.rank[k], std::uint64_t{h.rank[k + 1]} * 8, core) ||
        core > va.length - off)
      return "payload length differs from the cores' size";
    off += core;
  }
  if (off != va.length) return "payload length differs from the cores' size";
  if (!all_finite(p + sizeof h, (va.length - sizeof h) / 8))
    return "a core holds a value that is not finite";
  // |V| <= prod_k max_i (largest column sum of |G_k[i]|), also for interpolated values (convex
  // combinations) and every partial product: that bound must stay far below DBL_MAX.
  double log2_bound = 0.0;
  for (std::uint32_t k = 0; k < h.ndim; ++k) {
    double worst = 0.0;
    const std::uint32_t ra = h.rank[k], rb = h.rank[k + 1];
    for (std::uint32_t i = 0; i < t->axes[k].n; ++i)
      for (std::uint32_t b = 0; b < rb; ++b) {
        double sum = 0.0;  // scaled by 2^-16: 256 terms of at most DBL_MAX cannot overflow
        for (std::uint32_t a = 0; a < ra; ++a) {
          double g;
          std::memcpy(&g, va.cores[k] + ((std::uint64_t{i} * ra + a) * rb + b) * 8, sizeof g);
          sum += std::fabs(g) * 0x1p-16;
        }
        if (sum > worst) worst = sum;
      }
    if (worst == 0.0) return nullptr;  // every value is 0
    log2_bound += std::log2(worst) + 16;
  }
  if (log2_bound > 1000) return "the cores' product can overflow float64 (bound above 2^1000)";
  return nullptr;
}

}  // namespace

// Nodes of block b: origin and extents (edge blocks clipped to the grid).
void block_box(const hjt_table* t, const ValueArray& va, std::uint64_t b, std::uint32_t* origin,
               std::uint32_t* ext) {
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t bk =
        static_cast<std::uint32_t>((b / va.block_stride[k]) % va.block_grid[k]);
    origin[k] = bk * va.block[k];
    const std::uint32_t left = t->axes[k].n - origin[k];
    ext[k] = left < va.block[k] ? left : va.block[k];
  }
}

const char* check_compressed(const hjt_table* t, ValueArray& va, std::uint64_t* open_bytes) {
  std::uint64_t bytes = 0;
  const char* e = "unknown codec";
  switch (va.codec) {
    case HJT_CODEC_TILED:
    case HJT_CODEC_ZFP:
      e = check_tiled(t, va, bytes);
      break;
    case HJT_CODEC_BLOCKQ:
      e = check_blockq(t, va);
      break;
    case HJT_CODEC_TT:
      e = check_tt(t, va);
      break;
    case HJT_CODEC_ZSTD:
      e = nullptr;  // opaque to the runtime
      break;
  }
  if (open_bytes) *open_bytes = e ? 0 : bytes;
  return e;
}

bool load_compressed(const hjt_table* t, ValueArray& va) {
  if (va.codec != HJT_CODEC_TILED) return true;
  bool ok = true;
  if (va.flags & HJT_TILED_LAYERED) {
    ok = load_layered(t, va);
  } else if (va.flags & HJT_TILED_PRIOR) {
    const auto* p = static_cast<const unsigned char*>(va.data);
    va.prior = static_cast<ResidualModel*>(std::malloc(sizeof(ResidualModel)));
    if (va.prior)
      decode_prior(p + sizeof(hjt_tiled_header) + (va.block_count + 1) * 8,
                   p + read_u64(p + sizeof(hjt_tiled_header)), *va.prior);
    ok = va.prior != nullptr;
  }
  if (!ok) free_compressed(va);
  return ok;
}

const char* parse_compressed(const hjt_table* t, ValueArray& va) {
  if (const char* e = check_compressed(t, va, nullptr)) return e;
  return load_compressed(t, va) ? nullptr : "cannot allocate the decoder's state";
}

void free_compressed(ValueArray& va) {
  std::free(va.prior);
  std::free(va.coarse);
  std::free(va.brick_offsets);
  va.prior = nullptr;
  va.coarse = nullptr;
  va.brick_offsets = nullptr;
}

// Decodes tile b of a TILED situation into out (strides ostr, in doubles).
void decode_tile(const hjt_table* t, const ValueArray& va, std::uint64_t b, double* out,
                 const std::int64_t* ostr) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  if (va.coarse) {  // layered: a brick
    BrickGeometry g;
    g.ndim = t->ndim;
    block_box(t, va, b, g.origin, g.ext);
    for (std::uint32_t k = 0; k < t->ndim; ++k) g.n[k] = t->axes[k].n, g.cstr[k] = va.coarse_str[k];
    g.wrap = va.wrap;
    g.coarse = va.coarse;
    const std::uint64_t beg = va.brick_offsets[b] >> 2, end = va.brick_offsets[b + 1] >> 2;
    decode_brick_stream(p + beg, p + end, static_cast<unsigned>(va.brick_offsets[b] & 3u), g,
                        va.step, out, ostr, va.prior);
    return;
  }
  const std::uint64_t beg = read_u64(p + sizeof(hjt_tiled_header) + b * 8);
  const std::uint64_t end = read_u64(p + sizeof(hjt_tiled_header) + (b + 1) * 8);
  std::uint32_t origin[HJT_MAX_DIMS], ext[HJT_MAX_DIMS], n[HJT_MAX_DIMS];
  block_box(t, va, b, origin, ext);
  for (std::uint32_t k = 0; k < t->ndim; ++k) n[k] = t->axes[k].n;
  decode_tile_stream(p + beg, p + end, t->ndim, ext, wrap_mask(t->ndim, ext, n, va.wrap), va.step,
                     out, ostr, va.prior);
}

namespace {

double blockq_node(const hjt_table* t, const ValueArray& va, const std::uint32_t* g) {
  std::uint64_t b = 0, local = 0;
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t bk = g[k] / va.block[k];
    b += bk * va.block_stride[k];
  }
  const auto* p = static_cast<const unsigned char*>(va.data);
  const std::uint32_t o = read_u32(p + sizeof(hjt_blockq_header) + b * 4);
  // Local row-major index inside the (possibly clipped) block.
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t org = g[k] / va.block[k] * va.block[k];
    const std::uint32_t left = t->axes[k].n - org;
    const std::uint32_t ext = left < va.block[k] ? left : va.block[k];
    local = local * ext + (g[k] - org);
  }
  float base;
  std::memcpy(&base, p + o, sizeof base);
  const std::uint32_t bits = p[o + 4];
  const unsigned char* data = p + o + 5;
  if (bits == HJT_BLOCKQ_RAW_BITS) {
    double v;
    std::memcpy(&v, data + local * 8, sizeof v);
    return v;
  }
  if (bits == 0) return static_cast<double>(base);
  const std::uint64_t bit = local * bits;
  std::uint64_t word;
  std::memcpy(&word, data + bit / 8,
              sizeof word);  // the payload's 8-byte tail pad keeps this inside
  const std::uint64_t q = (word >> (bit % 8)) & ((std::uint64_t{1} << bits) - 1);
  return static_cast<double>(base) + va.step * static_cast<double>(q);
}

}  // namespace

double tt_interpolate(const hjt_table* t, const ValueArray& va, const std::uint32_t* i0,
                      const std::uint32_t* i1, const double* w) {
  double x[HJT_TT_MAX_RANK], y[HJT_TT_MAX_RANK];
  x[0] = 1.0;
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t ra = va.rank[k], rb = va.rank[k + 1];
    const auto* g0 = reinterpret_cast<const double*>(va.cores[k]) + std::uint64_t{i0[k]} * ra * rb;
    const auto* g1 = reinterpret_cast<const double*>(va.cores[k]) + std::uint64_t{i1[k]} * ra * rb;
    const double wk = w[k], vk = 1.0 - w[k];
    for (std::uint32_t b = 0; b < rb; ++b) y[b] = 0.0;
    for (std::uint32_t a = 0; a < ra; ++a) {
      const double xa0 = x[a] * vk, xa1 = x[a] * wk;
      const double* r0 = g0 + std::uint64_t{a} * rb;
      const double* r1 = g1 + std::uint64_t{a} * rb;
      for (std::uint32_t b = 0; b < rb; ++b) y[b] += xa0 * r0[b] + xa1 * r1[b];
    }
    for (std::uint32_t b = 0; b < rb; ++b) x[b] = y[b];
  }
  return x[0];
}

double node_value(const hjt_table* t, hjt_cache* cache, std::uint32_t situation,
                  const std::uint32_t* g) {
  const ValueArray& va = t->values[situation];
  switch (va.codec) {
    case HJT_CODEC_BLOCKQ:
      return blockq_node(t, va, g);
    case HJT_CODEC_TT: {
      double w[HJT_MAX_DIMS] = {};
      return tt_interpolate(t, va, g, g, w);
    }
    default:
      break;
  }
  // TILED through the cache.
  std::uint64_t b = 0, local = 0;
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    const std::uint32_t bk = g[k] / va.block[k];
    b += bk * va.block_stride[k];
    local = local * va.block[k] + (g[k] - bk * va.block[k]);
  }
  return tile_data(t, cache, situation, b)[local];
}

bool tiled_cell(const hjt_table* t, hjt_cache* cache, std::uint32_t situation,
                const std::uint32_t* i0, const std::uint32_t* i1, const double* w, double* value) {
  const ValueArray& va = t->values[situation];
  const std::uint32_t d = t->ndim;
  std::uint64_t b = 0, lo[HJT_MAX_DIMS], hi[HJT_MAX_DIMS], stride = 1;
  std::uint64_t tb0[HJT_MAX_DIMS], tb1[HJT_MAX_DIMS];  // tile-grid offsets of each end, per axis
  bool straddle = false;
  for (std::uint32_t k = d; k-- > 0;) {
    const std::uint64_t m = va.block_magic[k];
    const std::uint32_t b0 =
        m ? static_cast<std::uint32_t>((i0[k] * m) >> 32) : i0[k] / va.block[k];
    const std::uint32_t b1 =
        m ? static_cast<std::uint32_t>((i1[k] * m) >> 32) : i1[k] / va.block[k];
    straddle |= b0 != b1;
    tb0[k] = b0 * va.block_stride[k];
    tb1[k] = b1 * va.block_stride[k];
    b += tb0[k];
    lo[k] = (i0[k] - b0 * va.block[k]) * stride;
    hi[k] = (i1[k] - b1 * va.block[k]) * stride;
    stride *= va.block[k];
  }
  if (straddle) {  // corners in up to 2^d tiles: one lookup each (the last tile is tried first)
    double sum = 0.0;
    for (std::uint32_t c = 0; c < (1u << d); ++c) {
      std::uint64_t tile = 0, index = 0;
      double weight = 1.0;
      for (std::uint32_t k = 0; k < d; ++k) {
        const bool upper = (c >> k) & 1u;
        tile += upper ? tb1[k] : tb0[k];
        index += upper ? hi[k] : lo[k];
        weight *= upper ? w[k] : 1.0 - w[k];
      }
      sum += weight * tile_data(t, cache, situation, tile)[index];
    }
    *value = sum;
    return true;
  }
  const double* v = tile_data(t, cache, situation, b);
  if (d == 3) {  // the common case unrolled: lerp along the last axis, then the others
    const double w0 = w[0], w1 = w[1], w2 = w[2];
    auto lerp = [](double a, double c, double x) { return a + x * (c - a); };
    const std::uint64_t a00 = lo[0] + lo[1], a01 = lo[0] + hi[1], a10 = hi[0] + lo[1],
                        a11 = hi[0] + hi[1];
    const double c00 = lerp(v[a00 + lo[2]], v[a00 + hi[2]], w2),
                 c01 = lerp(v[a01 + lo[2]], v[a01 + hi[2]], w2);
    const double c10 = lerp(v[a10 + lo[2]], v[a10 + hi[2]], w2),
                 c11 = lerp(v[a11 + lo[2]], v[a11 + hi[2]], w2);
    *value = lerp(lerp(c00, c01, w1), lerp(c10, c11, w1), w0);
    return true;
  }
  double sum = 0.0;
  for (std::uint32_t c = 0; c < (1u << d); ++c) {
    std::uint64_t index = 0;
    double weight = 1.0;
    for (std::uint32_t k = 0; k < d; ++k) {
      const bool upper = (c >> k) & 1u;
      index += upper ? hi[k] : lo[k];
      weight *= upper ? w[k] : 1.0 - w[k];
    }
    sum += weight * v[index];
  }
  *value = sum;
  return true;
}

namespace {
std::uint64_t g_tile_decodes = 0;  // every cache's misses, for benchmarks (tile_decode_count)
}  // namespace

std::uint64_t tile_decode_count() { return __atomic_load_n(&g_tile_decodes, __ATOMIC_RELAXED); }

const double* tile_data(const hjt_table* t, hjt_cache* cache, std::uint32_t situation,
                        std::uint64_t b) {
  const ValueArray& va = t->values[situation];
  const std::uint64_t number = cache->tile_base[situation] + b;
  if (const std::uint32_t s1 = cache->slot_of[number]) {
    const std::uint32_t s = s1 - 1;
    if (s != cache->last) cache->last = s, cache->stamps[s] = ++cache->clock;
    ++cache->hits;
    return cache->data + s * cache->slot_values;
  }
  std::uint32_t victim = 0;  // a miss: the least recently used slot
  for (std::uint32_t s = 1; s < cache->slots; ++s)
    if (cache->stamps[s] < cache->stamps[victim]) victim = s;
  if (cache->keys[victim]) cache->slot_of[cache->keys[victim] - 1] = 0;
  std::int64_t str[HJT_MAX_DIMS];
  std::int64_t stride = 1;
  for (std::uint32_t k = t->ndim; k-- > 0;) {
    str[k] = stride;
    stride *= va.block[k];
  }
  double* slot = cache->data + victim * cache->slot_values;
  if (va.codec == HJT_CODEC_TILED) {
    decode_tile(t, va, b, slot, str);
  } else if (!decode_zfp_block(t, va, b, cache->zfp, slot, str)) {
    for (std::uint64_t i = 0; i < cache->slot_values; ++i) slot[i] = NAN;  // never on a valid file
  }
  __atomic_fetch_add(&g_tile_decodes, 1, __ATOMIC_RELAXED);
  cache->keys[victim] = number + 1;
  cache->slot_of[number] = victim + 1;
  cache->stamps[victim] = ++cache->clock;
  cache->last = victim;
  ++cache->decodes;
  return slot;
}

hjt_status decode_all(const hjt_table* t, const ValueArray& va, double* out) {
  std::int64_t gstr[HJT_MAX_DIMS];
  for (std::uint32_t k = 0; k < t->ndim; ++k) gstr[k] = static_cast<std::int64_t>(t->strides[k]);
  // A hand-made table (hjt_decode_payload) may carry a shape whose node count wrapped.
  std::uint64_t nodes = 1;
  for (std::uint32_t k = 0; k < t->ndim; ++k)
    if (!mul(nodes, t->axes[k].n, nodes)) return HJT_ERR_ARGUMENT;
  if (nodes != t->node_count) return HJT_ERR_ARGUMENT;
  switch (va.codec) {
    case HJT_CODEC_RAW_F64:
      if (!mul(nodes, 8, nodes) || va.length != nodes) return HJT_ERR_LAYOUT;  // the shape's bytes
      std::memcpy(out, va.data, t->node_count * 8);
      return HJT_OK;
    case HJT_CODEC_RAW_F32:
      if (!mul(nodes, 4, nodes) || va.length != nodes) return HJT_ERR_LAYOUT;
      for (std::uint64_t i = 0; i < t->node_count; ++i)
        out[i] = static_cast<const float*>(va.data)[i];
      return HJT_OK;
    case HJT_CODEC_TILED:
      for (std::uint64_t b = 0; b < va.block_count; ++b) {
        std::uint32_t origin[HJT_MAX_DIMS], ext[HJT_MAX_DIMS];
        block_box(t, va, b, origin, ext);
        std::uint64_t o = 0;
        for (std::uint32_t k = 0; k < t->ndim; ++k) o += origin[k] * t->strides[k];
        decode_tile(t, va, b, out + o, gstr);
      }
      return HJT_OK;
    case HJT_CODEC_ZFP: {  // with HJTAB_RUNTIME_ZFP; a tool call, so it may allocate
      if (!kRuntimeZfp) return HJT_ERR_CODEC;
      ZfpContext* z = zfp_context_create(t);
      if (!z) return HJT_ERR_NO_MEMORY;
      bool ok = true;
      for (std::uint64_t b = 0; b < va.block_count && ok; ++b) {
        std::uint32_t origin[HJT_MAX_DIMS], ext[HJT_MAX_DIMS];
        block_box(t, va, b, origin, ext);
        std::uint64_t o = 0;
        for (std::uint32_t k = 0; k < t->ndim; ++k) o += origin[k] * t->strides[k];
        ok = decode_zfp_block(t, va, b, z, out + o, gstr);
      }
      zfp_context_destroy(z);
      return ok ? HJT_OK : HJT_ERR_CODEC;
    }
    case HJT_CODEC_BLOCKQ:
    case HJT_CODEC_TT: {
      std::uint32_t g[HJT_MAX_DIMS] = {};
      const double zero[HJT_MAX_DIMS] = {};
      for (std::uint64_t i = 0; i < t->node_count; ++i) {
        out[i] = va.codec == HJT_CODEC_BLOCKQ ? blockq_node(t, va, g)
                                              : tt_interpolate(t, va, g, g, zero);
        for (std::uint32_t k = t->ndim; k-- > 0;)
          if (++g[k] < t->axes[k].n)
            break;
          else
            g[k] = 0;
      }
      return HJT_OK;
    }
  }
  return HJT_ERR_CODEC;
}

}  // namespace hjtab::detail
