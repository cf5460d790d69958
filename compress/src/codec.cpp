// Codec dispatch: encode, verify by decoding every node (runtime codecs through the runtime),
// refuse a violated bound, and `auto` (the smallest runtime-decodable encoding).
#include "hjtab/compress/codec.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"
#include "hjtab/nan_aware.hpp"

namespace hjtab::compress {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::uint32_t codec_id(Codec c) {
  switch (c) {
    case Codec::kTiled:
      return HJT_CODEC_TILED;
    case Codec::kBlockq:
      return HJT_CODEC_BLOCKQ;
    case Codec::kTt:
      return HJT_CODEC_TT;
    case Codec::kZfp:
      return HJT_CODEC_ZFP;
    case Codec::kLossless:
      return HJT_CODEC_ZSTD;
    case Codec::kAuto:
      break;
  }
  throw Error(ErrorCode::kInvalidArgument, "codec auto has no id");
}

// "node 12 [0, 3]": a flat index with its multi-index, for messages.
std::string node_name(const Grid& grid, std::size_t flat) {
  std::vector<std::size_t> idx(grid.ndim());
  grid.multi_index(flat, idx);
  std::string s = "node " + std::to_string(flat) + " [";
  for (std::size_t k = 0; k < idx.size(); ++k) s += (k ? ", " : "") + std::to_string(idx[k]);
  return s + "]";
}

// Full decode and max |V - V'| over every node into e.max_error (and the decode time). Returns
// the first node whose error is NaN (a NaN decoded or input value), MaxAbsError::kNone if none.
std::size_t measure(const Grid& grid, std::span<const double> v, Encoded& e) {
  const auto t1 = Clock::now();
  const std::vector<double> back = decode(grid, e.codec_id, e.payload);
  e.decode_seconds = seconds_since(t1);
  MaxAbsError err;
  const std::size_t n = std::min(back.size(), v.size());
  for (std::size_t i = 0; i < n; ++i) err.add(back[i] - v[i], i);
  e.max_error = err.has_nan() || back.size() != v.size() ? INFINITY : err.max;
  return err.first_nan;
}

Encoded encode_one(const Grid& grid, std::span<const double> v, const EncodeOptions& o,
                   Codec codec) {
  Encoded e;
  e.codec = codec;
  e.codec_id = codec_id(codec);
  e.tolerance = codec == Codec::kLossless ? 0.0 : o.tolerance;
  nlohmann::json params;
  double zfp_accuracy = o.tolerance;
  for (int attempt = 0;; ++attempt) {
    const auto t0 = Clock::now();
    switch (codec) {
      case Codec::kTiled: {
        std::vector<std::uint32_t> shape = o.tile_shape;
        if (shape.empty() && o.tile > 0) shape = {o.tile};
        using L = EncodeOptions::Layout;
        std::uint32_t edges[HJT_MAX_DIMS];
        const bool layered = o.tiled_layout == L::kLayered ||
                             (o.tiled_layout == L::kAuto && layered_bricks(grid, shape, edges));
        e.payload = layered ? encode_tiled_layered(grid, v, o.tolerance, shape, o.tiled_prior)
                            : encode_tiled(grid, v, o.tolerance, shape, o.tiled_prior);
        hjt_tiled_header h;
        std::memcpy(&h, e.payload.data(), sizeof h);
        params = {{"tile", std::vector<std::uint32_t>(h.tile, h.tile + h.ndim)},
                  {"layout", layered ? "layered" : "plain"},
                  {"wrap_axes", h.wrap_axes},
                  {"step", h.step},
                  {"prior", (h.flags & HJT_TILED_PRIOR) != 0}};
        if (layered) {
          hjt_tiled_layers l;
          std::memcpy(&l, e.payload.data() + sizeof h, sizeof l);
          params["coarse_bytes"] = l.coarse_length;
        }
      } break;
      case Codec::kBlockq:
        e.payload = encode_blockq(grid, v, o.tolerance, o.block);
        params = {{"block", o.block}, {"step", quant_step(o.tolerance)}};
        break;
      case Codec::kTt: {
        std::string p;
        e.payload = encode_tt(grid, v, o.tolerance, p);
        params = nlohmann::json::parse(p);
        break;
      }
      case Codec::kZfp:
        e.payload = encode_zfp(grid, v, zfp_accuracy, o.zfp_block);
        params = {{"block", o.zfp_block}, {"accuracy", zfp_accuracy}};
        break;
      case Codec::kLossless:
        e.payload = encode_lossless(v);
        params = {{"zstd_level", 9}};
        break;
      case Codec::kAuto:
        break;
    }
    e.encode_seconds = seconds_since(t0);
    // zfp's accuracy mode is a target, not a guarantee: tighten it and try again.
    if (codec == Codec::kZfp && attempt < 8) {
      measure(grid, v, e);
      if (e.max_error <= e.tolerance) break;
      zfp_accuracy *= 0.5;
      continue;
    }
    verify(grid, v, e);
    break;
  }
  e.parameters_json = params.dump();
  return e;
}

}  // namespace

void verify(const Grid& grid, std::span<const double> v, Encoded& e) {
  if (v.size() != grid.size())
    throw Error(ErrorCode::kInvalidArgument, "verify: " + std::to_string(v.size()) +
                                                 " values for a grid of " +
                                                 std::to_string(grid.size()));
  const std::size_t nan_at = measure(grid, v, e);
  if (nan_at != MaxAbsError::kNone)
    throw Error(ErrorCode::kNumerical,
                std::string("codec ") + codec_name(e.codec) + ": " + node_name(grid, nan_at) +
                    (std::isnan(v[nan_at])
                         ? " holds NaN in the table itself"
                         : " decodes to NaN (the table holds " + std::to_string(v[nan_at]) + ")") +
                    "; refusing this encoding");
  if (!(e.max_error <= e.tolerance))
    throw Error(ErrorCode::kNumerical, std::string("codec ") + codec_name(e.codec) +
                                           ": measured max error " + std::to_string(e.max_error) +
                                           " exceeds the tolerance " + std::to_string(e.tolerance) +
                                           "; refusing this encoding");
}

Codec parse_codec(const std::string& name) {
  for (Codec c :
       {Codec::kAuto, Codec::kTiled, Codec::kBlockq, Codec::kZfp, Codec::kTt, Codec::kLossless})
    if (name == codec_name(c)) return c;
  throw Error(ErrorCode::kInvalidArgument,
              "unknown codec '" + name + "', expected auto, tiled, blockq, zfp, tt or lossless");
}

const char* codec_name(Codec c) {
  switch (c) {
    case Codec::kAuto:
      return "auto";
    case Codec::kTiled:
      return "tiled";
    case Codec::kBlockq:
      return "blockq";
    case Codec::kZfp:
      return "zfp";
    case Codec::kTt:
      return "tt";
    case Codec::kLossless:
      return "lossless";
  }
  return "unknown";
}

Codec codec_of_id(std::uint32_t id) {
  switch (id) {
    case HJT_CODEC_TILED:
      return Codec::kTiled;
    case HJT_CODEC_BLOCKQ:
      return Codec::kBlockq;
    case HJT_CODEC_TT:
      return Codec::kTt;
    case HJT_CODEC_ZFP:
      return Codec::kZfp;
    case HJT_CODEC_ZSTD:
      return Codec::kLossless;
  }
  throw Error(ErrorCode::kFormat, "codec id " + std::to_string(id) + " is not a compressed codec");
}

bool runtime_decodable(Codec c) {
  return c == Codec::kTiled || c == Codec::kBlockq || c == Codec::kTt;
}

std::vector<double> decode(const Grid& grid, std::uint32_t id,
                           std::span<const unsigned char> payload) {
  if (id == HJT_CODEC_ZFP) return decode_zfp(grid, payload);
  if (id == HJT_CODEC_ZSTD) return decode_lossless(grid, payload);
  std::vector<std::uint32_t> shape;
  for (const Axis& a : grid.axes()) shape.push_back(static_cast<std::uint32_t>(a.n));
  std::vector<double> out(grid.size());
  const hjt_status s =
      hjt_decode_payload(id, payload.data(), payload.size(),
                         static_cast<std::uint32_t>(shape.size()), shape.data(), out.data());
  if (s != HJT_OK)
    throw Error(ErrorCode::kFormat,
                "codec " + std::to_string(id) + " payload: " + hjt_status_message(s));
  return out;
}

Encoded encode(const Grid& grid, std::span<const double> v, const EncodeOptions& o) {
  if (v.size() != grid.size())
    throw Error(ErrorCode::kInvalidArgument, "encode: " + std::to_string(v.size()) +
                                                 " values for a grid of " +
                                                 std::to_string(grid.size()));
  if (o.codec != Codec::kLossless && !(o.tolerance > 0 && std::isfinite(o.tolerance)))
    throw Error(ErrorCode::kInvalidArgument,
                "encode: tolerance must be finite and > 0, got " + std::to_string(o.tolerance));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      throw Error(ErrorCode::kInvalidArgument, "encode: " + node_name(grid, i) + " holds " +
                                                   std::to_string(v[i]) +
                                                   ", expected a finite value");
  if (o.codec != Codec::kAuto) return encode_one(grid, v, o, o.codec);
  Encoded best;
  bool have = false;
  for (Codec c : {Codec::kTiled, Codec::kBlockq, Codec::kTt}) {
    try {
      Encoded e = encode_one(grid, v, o, c);
      if (!have || e.payload.size() < best.payload.size()) best = std::move(e), have = true;
    } catch (const Error&) {  // a codec that cannot meet the bound is simply not a candidate
    }
  }
  if (!have) throw Error(ErrorCode::kNumerical, "auto: no runtime codec meets the tolerance");
  return best;
}

}  // namespace hjtab::compress
