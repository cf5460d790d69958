// Error-bounded codecs for value tables: encode with a tolerance, verify by decoding, decode.
// Every encoding is checked node by node after the fact; one violating its bound is refused.
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "hjtab/tables/grid.hpp"

namespace hjtab::compress {

enum class Codec { kAuto, kTiled, kBlockq, kZfp, kTt, kLossless };

Codec parse_codec(const std::string& name);  // throws hjtab::Error on an unknown name
const char* codec_name(Codec codec);
std::vector<std::string> codec_names();  // "auto" and every codec, as parse_codec reads them
Codec codec_of_id(std::uint32_t codec_id);  // HJT_CODEC_* -> Codec
// True when the onboard runtime decodes the codec (so hjt_value answers on it).
bool runtime_decodable(Codec codec);

struct EncodeOptions {
  Codec codec = Codec::kAuto;
  double tolerance = 0.0;  // absolute max |V - V'| over the nodes
  std::uint32_t tile =
      0;  // TILED tile edge on every axis; 0: the default shape (docs/compression.md)
  std::vector<std::uint32_t> tile_shape;  // TILED edges per axis (or one for all); overrides `tile`
  bool tiled_prior = true;  // TILED: try a model prior trained on the table (kept when smaller)
  // TILED layout: kLayered codes the coarse layer (all indices even) once and bricks of the rest
  // (HJT_TILED_LAYERED), kPlain independent tiles; kAuto is layered when the edges allow it
  // (even, or a whole axis).
  enum class Layout { kAuto, kPlain, kLayered } tiled_layout = Layout::kAuto;
  std::uint32_t block = 4;                // BLOCKQ block edge
  std::uint32_t zfp_block = 16;
};

struct Encoded {
  Codec codec = Codec::kTiled;
  std::uint32_t codec_id = 0;  // HJT_CODEC_*
  std::vector<unsigned char> payload;
  double tolerance = 0.0;
  double max_error = 0.0;              // measured over every node after decoding
  std::string parameters_json = "{}";  // codec parameters (tile, step, ranks, ...)
  double encode_seconds = 0.0;
  double decode_seconds = 0.0;  // the verifying full decode
};

// Encodes and verifies; throws hjtab::Error(kNumerical) if the measured error exceeds the
// tolerance (never returns an encoding that violates it). kAuto tries every runtime-decodable
// codec and returns the smallest.
Encoded encode(const Grid& grid, std::span<const double> values, const EncodeOptions& options);

// Decodes e.payload, measures max |V - V'| over every node into e.max_error and throws
// hjtab::Error(kNumerical) when it exceeds e.tolerance: the check encode() applies to every
// encoding before anything can be written.
void verify(const Grid& grid, std::span<const double> values, Encoded& e);

// Full decode of a payload (runtime codecs through the runtime's own decoder).
std::vector<double> decode(const Grid& grid, std::uint32_t codec_id,
                           std::span<const unsigned char> payload);

// The individual encoders (no verification; encode() calls them and verifies).
// tile: one edge for every axis, one per axis, or empty for the default shape.
// prior: also code the tiles from a trained model prior and keep that when smaller.
std::vector<unsigned char> encode_tiled(const Grid& grid, std::span<const double> v, double tol,
                                        std::span<const std::uint32_t> tile, bool prior = true);
// The layered layout (HJT_TILED_LAYERED); brick as tile above. layered_bricks: whether the layout
// takes these edges (even or whole axes, sizes within the runtime's), edges[k] the brick edges.
std::vector<unsigned char> encode_tiled_layered(const Grid& grid, std::span<const double> v,
                                                double tol, std::span<const std::uint32_t> brick,
                                                bool prior = true);
bool layered_bricks(const Grid& grid, std::span<const std::uint32_t> brick, std::uint32_t* edges);
std::vector<unsigned char> encode_blockq(const Grid& grid, std::span<const double> v, double tol,
                                         std::uint32_t block);
std::vector<unsigned char> encode_tt(const Grid& grid, std::span<const double> v, double tol,
                                     std::string& params);
std::vector<unsigned char> encode_zfp(const Grid& grid, std::span<const double> v, double tol,
                                      std::uint32_t block);
std::vector<unsigned char> encode_lossless(std::span<const double> v);
std::vector<double> decode_zfp(const Grid& grid, std::span<const unsigned char> payload);
std::vector<double> decode_lossless(const Grid& grid, std::span<const unsigned char> payload);

// The quantisation step used for a tolerance: a hair under 2 tol, so rounding cannot exceed it.
double quant_step(double tol);

}  // namespace hjtab::compress
