// Codecs through the codec table (codec_table.hpp): encode, verify by decoding every node
// (runtime codecs through the runtime), refuse a violated bound, and `auto` (the smallest
// runtime-decodable encoding).
#include "hjtab/compress/codec.hpp"

#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "codec_table.hpp"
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

const detail::CodecRow& row(Codec c) {
  if (const detail::CodecRow* r = detail::row_of(c)) return *r;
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
  const detail::CodecRow& r = row(codec);
  Encoded e;
  e.codec = codec;
  e.codec_id = r.id;
  e.tolerance = r.lossless ? 0.0 : o.tolerance;
  nlohmann::json params;
  double accuracy = e.tolerance;  // what the encoder is asked for (tightened for a target)
  for (int attempt = 0;; ++attempt) {
    const auto t0 = Clock::now();
    e.payload = r.encode(grid, v, o, accuracy, params);
    e.encode_seconds = seconds_since(t0);
    // zfp's accuracy mode is a target, not a guarantee: tighten it and try again.
    if (r.accuracy_target && attempt < 8) {
      measure(grid, v, e);
      if (e.max_error <= e.tolerance) break;
      accuracy *= 0.5;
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
  if (name == "auto") return Codec::kAuto;
  std::string expected = "auto";
  const auto rows = detail::codec_rows();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (name == rows[i]->name) return rows[i]->codec;
    expected += (i + 1 < rows.size() ? ", " : " or ") + std::string(rows[i]->name);
  }
  throw Error(ErrorCode::kInvalidArgument, "unknown codec '" + name + "', expected " + expected);
}

const char* codec_name(Codec c) {
  if (c == Codec::kAuto) return "auto";
  const detail::CodecRow* r = detail::row_of(c);
  return r ? r->name : "unknown";
}

std::vector<std::string> codec_names() {
  std::vector<std::string> names{"auto"};
  for (const detail::CodecRow* r : detail::codec_rows()) names.emplace_back(r->name);
  return names;
}

Codec codec_of_id(std::uint32_t id) {
  if (const detail::CodecRow* r = detail::row_of_id(id)) return r->codec;
  throw Error(ErrorCode::kFormat, "codec id " + std::to_string(id) + " is not a compressed codec");
}

bool runtime_decodable(Codec c) {
  const detail::CodecRow* r = detail::row_of(c);
  return r && r->runtime_decodable;
}

std::vector<double> decode(const Grid& grid, std::uint32_t id,
                           std::span<const unsigned char> payload) {
  if (const detail::CodecRow* r = detail::row_of_id(id); r && r->decode) return r->decode(grid, payload);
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
  for (const detail::CodecRow* r : detail::codec_rows()) {  // the runtime codecs, in table order
    if (!r->runtime_decodable) continue;
    try {
      Encoded e = encode_one(grid, v, o, r->codec);
      if (!have || e.payload.size() < best.payload.size()) best = std::move(e), have = true;
    } catch (const Error&) {  // a codec that cannot meet the bound is simply not a candidate
    }
  }
  if (!have) throw Error(ErrorCode::kNumerical, "auto: no runtime codec meets the tolerance");
  return best;
}

}  // namespace hjtab::compress
