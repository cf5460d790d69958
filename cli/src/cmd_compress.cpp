// `hjtab compress IN.hjt -o OUT.hjt --tol EPS [--relative] [--codec ...]`: error-bounded
// compression of every situation, each verified node by node before the file is written.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::cli {
namespace {

struct CompressArgs {
  std::string in, out, codec = "auto";
  double tol = 0.0;
  bool relative = false;
  std::vector<std::uint32_t> tile;  // empty: the codec's default shape
  std::uint32_t block = 4;
  std::string layout = "auto";
};

void run_compress(const CompressArgs& a) {
  const compress::Codec codec = compress::parse_codec(a.codec);
  if (codec != compress::Codec::kLossless && !(a.tol > 0))
    throw Error(ErrorCode::kInvalidArgument, "--tol must be > 0 (got " + std::to_string(a.tol) + ")");
  formats::check_output_path(a.out);  // before encoding
  const TableSet set = formats::read_hjt(a.in);
  std::vector<formats::HjtSection> sections = formats::table_set_sections(set, {formats::ValueType::kFloat64, command_line()});
  nlohmann::json info = nlohmann::json::array();
  std::uint64_t raw_total = 0, packed_total = 0;
  std::printf("%-9s %-8s %12s %12s %9s %12s %12s %9s %9s\n", "situation", "codec", "raw_bytes", "bytes", "ratio",
              "max_error", "tolerance", "enc_s", "dec_s");
  for (auto& sec : sections) {
    if (sec.type != HJT_SECTION_VALUES) continue;
    const std::vector<double>& v = set.table(sec.situation).values;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    compress::EncodeOptions o;
    o.codec = codec;
    o.tolerance = a.relative ? a.tol * (*hi - *lo) : a.tol;
    o.tile_shape = a.tile;
    o.block = a.block;
    o.tiled_layout = a.layout == "plain"     ? compress::EncodeOptions::Layout::kPlain
                     : a.layout == "layered" ? compress::EncodeOptions::Layout::kLayered
                                             : compress::EncodeOptions::Layout::kAuto;
    if (codec != compress::Codec::kLossless && !(o.tolerance > 0))
      throw Error(ErrorCode::kInvalidArgument, "situation " + std::to_string(sec.situation) + ": constant values make the relative tolerance 0");
    const compress::Encoded e = compress::encode(set.grid(), v, o);
    const std::uint64_t raw = v.size() * sizeof(double);
    raw_total += raw;
    packed_total += e.payload.size();
    std::printf("%-9u %-8s %12llu %12zu %9.2f %12.4g %12.4g %9.3f %9.3f\n", sec.situation, compress::codec_name(e.codec),
                static_cast<unsigned long long>(raw), e.payload.size(), static_cast<double>(raw) / static_cast<double>(e.payload.size()),
                e.max_error, e.tolerance, e.encode_seconds, e.decode_seconds);
    info.push_back({{"situation", sec.situation}, {"codec", compress::codec_name(e.codec)}, {"tolerance", e.tolerance},
                    {"measured_max_error", e.max_error}, {"relative", a.relative}, {"tol_argument", a.tol},
                    {"value_range", {*lo, *hi}}, {"bytes", e.payload.size()}, {"raw_bytes", raw},
                    {"parameters", nlohmann::json::parse(e.parameters_json)}});
    sec.codec = e.codec_id;
    sec.payload = e.payload;
    sec.decoded_length = raw;
  }
  auto& meta_sec = sections.front();  // table_set_sections puts METADATA first
  auto meta = nlohmann::json::parse(meta_sec.payload.begin(), meta_sec.payload.end());
  meta["compression"] = {{"situations", info}, {"verified", "max |V - V'| measured over every node after decoding"}};
  const std::string text = meta.dump(1);
  meta_sec.payload.assign(text.begin(), text.end());
  // Opened by the runtime (every checksum and codec header, as the vehicle will see them) before
  // it takes the name, so a refused file never replaces the old one.
  formats::write_checked_container(a.out, sections);
  std::printf("total: %llu -> %llu bytes, ratio %.2f; wrote %s\n", static_cast<unsigned long long>(raw_total),
              static_cast<unsigned long long>(packed_total), static_cast<double>(raw_total) / static_cast<double>(packed_total),
              a.out.c_str());
}

void register_compress(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("compress", "Compress every situation of a .hjt with a verified max-error bound");
  auto a = std::make_shared<CompressArgs>();
  cmd->add_option("input", a->in, "input .hjt file")->required();
  cmd->add_option("-o,--output", a->out, "output .hjt file")->required();
  cmd->add_option("--tol", a->tol, "max |V - V'| allowed at every node (absolute unless --relative)");
  cmd->add_flag("--relative", a->relative, "--tol is a fraction of each situation's value range");
  cmd->add_option("--codec", a->codec, "auto|tiled|blockq|zfp|tt|lossless (auto: smallest the runtime decodes)");
  cmd->add_option("--tile", a->tile,
                  "tiled: tile (layered: brick) edge in nodes, one for all axes or one per axis "
                  "(e.g. 8,8,32); default layered 8, a periodic axis whole up to 32 nodes, else "
                  "32; plain 17, a periodic axis of <= 64 nodes whole")
      ->delimiter(',');
  cmd->add_option("--tiled-layout", a->layout,
                  "tiled: layered (coarse layer + bricks, even edges), plain (independent tiles) "
                  "or auto (layered when the edges allow)")
      ->check(CLI::IsMember({"auto", "plain", "layered"}));
  cmd->add_option("--block", a->block, "blockq: block edge in nodes (default 4)");
  cmd->callback([&action, a] { action = [a] { run_compress(*a); }; });
}

const CommandRegistrar registrar{"compress", register_compress};

}  // namespace
}  // namespace hjtab::cli
