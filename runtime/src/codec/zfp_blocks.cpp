// ZFP blocks in the runtime (built with HJTAB_RUNTIME_ZFP): libzfp decompression of one
// fixed-accuracy block into a cache slot. libzfp's objects and an aligned scratch buffer are
// allocated with the cache, so a decode allocates nothing.
#include "table/table_internal.h"

#ifdef HJTAB_RUNTIME_ZFP
#include <zfp.h>

#include <cstdlib>
#include <cstring>

namespace hjtab::runtime::detail {

struct ZfpContext {
  zfp_stream* stream;
  bitstream* bits;
  zfp_field* field;
  unsigned char* buffer;  // one block's stream, then zeros: zfp reads whole 64-bit words
  std::uint64_t capacity;
};

namespace {

constexpr std::uint64_t kPad = 64;

std::uint64_t read_u64(const unsigned char* p) {
  std::uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Shapes field as a block of extents ext (our axis order, last fastest; zfp's x is fastest)
// stored at `out` with strides ostr (in doubles).
void shape_field(zfp_field* f, std::uint32_t d, const std::uint32_t* ext, const std::int64_t* ostr,
                 double* out) {
  zfp_field_set_type(f, zfp_type_double);
  zfp_field_set_pointer(f, out);
  auto e = [&](std::uint32_t j) { return static_cast<size_t>(ext[d - 1 - j]); };
  auto s = [&](std::uint32_t j) { return static_cast<ptrdiff_t>(ostr[d - 1 - j]); };
  switch (d) {
    case 1:
      zfp_field_set_size_1d(f, e(0));
      zfp_field_set_stride_1d(f, s(0));
      break;
    case 2:
      zfp_field_set_size_2d(f, e(0), e(1));
      zfp_field_set_stride_2d(f, s(0), s(1));
      break;
    case 3:
      zfp_field_set_size_3d(f, e(0), e(1), e(2));
      zfp_field_set_stride_3d(f, s(0), s(1), s(2));
      break;
    default:
      zfp_field_set_size_4d(f, e(0), e(1), e(2), e(3));
      zfp_field_set_stride_4d(f, s(0), s(1), s(2), s(3));
      break;
  }
}

}  // namespace

ZfpContext* zfp_context_create(const hjt_table* t) {
  if (t->ndim > 4) return nullptr;
  auto* z = static_cast<ZfpContext*>(std::calloc(1, sizeof(ZfpContext)));
  if (!z) return nullptr;
  z->stream = zfp_stream_open(nullptr);
  z->field = zfp_field_alloc();
  if (!z->stream || !z->field) return zfp_context_destroy(z), nullptr;
  // Scratch: the longest block stream, and at least what zfp may read for a full block at that
  // accuracy (zfp_stream_maximum_size), so even a crafted stream cannot read past it.
  std::uint64_t cap = 0;
  std::int64_t str[HJT_MAX_DIMS];
  for (std::uint32_t s = 0; s < t->situation_count; ++s) {
    const ValueArray& va = t->values[s];
    if (va.codec != HJT_CODEC_ZFP) continue;
    const auto* p = static_cast<const unsigned char*>(va.data);
    for (std::uint64_t b = 0; b < va.block_count; ++b) {
      const std::uint64_t n = read_u64(p + sizeof(hjt_zfp_header) + (b + 1) * 8) -
                              read_u64(p + sizeof(hjt_zfp_header) + b * 8);
      cap = n > cap ? n : cap;
    }
    std::int64_t stride = 1;
    for (std::uint32_t k = t->ndim; k-- > 0;) str[k] = stride, stride *= va.block[k];
    zfp_stream_set_accuracy(z->stream, va.step);
    shape_field(z->field, t->ndim, va.block, str, nullptr);
    const std::uint64_t m = zfp_stream_maximum_size(z->stream, z->field);
    cap = m > cap ? m : cap;
  }
  z->capacity = (cap + kPad + 7) / 8 * 8;
  z->buffer = static_cast<unsigned char*>(std::calloc(z->capacity, 1));
  if (!z->buffer || !(z->bits = stream_open(z->buffer, z->capacity)))
    return zfp_context_destroy(z), nullptr;
  zfp_stream_set_bit_stream(z->stream, z->bits);
  return z;
}

void zfp_context_destroy(ZfpContext* z) {
  if (!z) return;
  if (z->bits) stream_close(z->bits);
  if (z->stream) zfp_stream_close(z->stream);
  if (z->field) zfp_field_free(z->field);
  std::free(z->buffer);
  std::free(z);
}

bool decode_zfp_block(const hjt_table* t, const ValueArray& va, std::uint64_t b, ZfpContext* z,
                      double* out, const std::int64_t* ostr) {
  const auto* p = static_cast<const unsigned char*>(va.data);
  const std::uint64_t beg = read_u64(p + sizeof(hjt_zfp_header) + b * 8);
  const std::uint64_t end = read_u64(p + sizeof(hjt_zfp_header) + (b + 1) * 8);
  std::uint32_t origin[HJT_MAX_DIMS], ext[HJT_MAX_DIMS];
  block_box(t, va, b, origin, ext);
  if (!z || end - beg + kPad > z->capacity) return false;
  std::memcpy(z->buffer, p + beg, end - beg);
  std::memset(z->buffer + (end - beg), 0, kPad);
  zfp_stream_set_accuracy(z->stream, va.step);
  shape_field(z->field, t->ndim, ext, ostr, out);
  zfp_stream_rewind(z->stream);
  return zfp_decompress(z->stream, z->field) != 0;
}

}  // namespace hjtab::runtime::detail

#else

namespace hjtab::runtime::detail {

ZfpContext* zfp_context_create(const hjt_table*) { return nullptr; }
void zfp_context_destroy(ZfpContext*) {}
bool decode_zfp_block(const hjt_table*, const ValueArray&, std::uint64_t, ZfpContext*, double*,
                      const std::int64_t*) {
  return false;
}

}  // namespace hjtab::runtime::detail

#endif  // HJTAB_RUNTIME_ZFP
