// The TILED decoder's row: open-time checks (plain tiles, the layered layout), what open keeps
// (the prior, the coarse layer, the brick index) and the decode of one tile or brick.
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <initializer_list>

#include "codec/blocks.h"
#include "codec/brick_decode.h"
#include "codec/codec_table.h"
#include "codec/tile_cache.h"
#include "codec/tiled_decode.h"
#include "hjtab/coding/interp_order.h"
#include "hjtab/coding/range_decoder.h"

namespace hjtab::runtime::detail {
namespace {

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

const char* check_tiled(const hjt_table* t, ValueArray& va, std::uint64_t* open_bytes) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  hjt_tiled_header h;
  if (const char* e = parse_tiled_header(t, va, h)) return e;
  if (h.reserved != 0) return "hjt_tiled_header.reserved is not 0";
  if (h.flags & ~(HJT_TILED_PRIOR | HJT_TILED_LAYERED)) return "unknown TILED flags";
  if (h.wrap_axes >> h.ndim) return "wrap axes beyond ndim";
  va.flags = h.flags;
  va.wrap = h.wrap_axes;
  if (h.flags & HJT_TILED_LAYERED) return check_layered(t, va, h, *open_bytes);
  if (const char* e = check_offsets64(va, va.block_count)) return e;
  if (h.flags & HJT_TILED_PRIOR) {
    const std::uint64_t beg = sizeof h + (va.block_count + 1) * 8, end = read_u64(p + sizeof h);
    if (end <= beg) return "TILED prior flagged but no prior before the first tile";
    *open_bytes = sizeof(ResidualModel);
  }
  return nullptr;
}

bool load_tiled(const hjt_table* t, ValueArray& va) {
  if (va.flags & HJT_TILED_LAYERED) return load_layered(t, va);
  if (!(va.flags & HJT_TILED_PRIOR)) return true;
  const auto* p = static_cast<const unsigned char*>(va.data);
  va.prior = static_cast<ResidualModel*>(std::malloc(sizeof(ResidualModel)));
  if (va.prior)
    decode_prior(p + sizeof(hjt_tiled_header) + (va.block_count + 1) * 8,
                 p + read_u64(p + sizeof(hjt_tiled_header)), *va.prior);
  return va.prior != nullptr;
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

bool tiled_block(const hjt_table* t, const ValueArray& va, std::uint64_t b, hjt_cache*,
                 double* out, const std::int64_t* ostr) {
  decode_tile(t, va, b, out, ostr);
  return true;
}

hjt_status tiled_all(const hjt_table* t, const ValueArray& va, double* out) {
  std::int64_t gstr[HJT_MAX_DIMS];
  for (std::uint32_t k = 0; k < t->ndim; ++k) gstr[k] = static_cast<std::int64_t>(t->strides[k]);
  for (std::uint64_t b = 0; b < va.block_count; ++b)
    decode_tile(t, va, b, out + block_offset(t, va, b), gstr);
  return HJT_OK;
}

}  // namespace

const CodecOps kCodecTiled = {.id = HJT_CODEC_TILED, .name = "tiled", .compressed = true,
                              .decodes = true, .cached = true, .patch = true,
                              .check = check_tiled, .load = load_tiled, .decode_all = tiled_all,
                              .node = cached_node, .cell = nullptr, .decode_block = tiled_block};

}  // namespace hjtab::runtime::detail
