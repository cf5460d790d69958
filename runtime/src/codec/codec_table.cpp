// The runtime's codec table (codec_table.h): the list of rows, looked up by id.
#include "codec/codec_table.h"

#include "hjtab/hjtab.h"

namespace hjtab::runtime::detail {
namespace {

const CodecOps* const kCodecs[] = {&kCodecNone,  &kCodecRawF64, &kCodecRawF32, &kCodecTiled,
                                   &kCodecBlockq, &kCodecTt,     &kCodecZfp,    &kCodecZstd};

}  // namespace

const CodecOps* codec_ops(std::uint32_t id) {
  for (const CodecOps* c : kCodecs)
    if (c->id == id) return c;
  return nullptr;
}

}  // namespace hjtab::runtime::detail

extern "C" const char* hjt_codec_name(uint32_t codec) {
  const hjtab::runtime::detail::CodecOps* c = hjtab::runtime::detail::codec_ops(codec);
  return c ? c->name : nullptr;
}
