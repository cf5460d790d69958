// `hjtab compress IN.hjt -o OUT.hjt --tol EPS|auto [--relative] [--tol-fraction F] [--codec ...]`:
// error-bounded compression of every situation, each verified node by node before the file is
// written; `--tol auto` makes each tolerance F x that situation's estimated solve error.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/report/solve_error.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::cli {
namespace {

struct CompressArgs {
  std::string in, out, codec = "auto";
  std::string tol_text;  // a number, or "auto"
  double tol = 0.0;
  double tol_fraction = 0.1;
  bool relative = false;
  std::vector<std::uint32_t> tile;  // empty: the codec's default shape
  std::uint32_t block = 4;
  std::string layout = "auto";
};

// The tolerance --tol auto gives situation k, and the record of why (the metadata's "tol_auto").
double auto_tolerance(const TableSet& set, std::size_t k, double fraction, nlohmann::json& why) {
  hjb::report::SolveErrorEstimate e;
  try {
    e = hjb::report::estimate_solve_error(set, k);
  } catch (const Error& err) {
    throw Error(err.code(), "--tol auto, situation " + std::to_string(k) + ": " + err.what());
  }
  if (!(e.estimate > 0) || !std::isfinite(e.estimate))
    throw Error(ErrorCode::kInvalidArgument, "--tol auto, situation " + std::to_string(k) +
                                                 ": the solve-error estimate is " + std::to_string(e.estimate) +
                                                 " (the coarser solves agree); pass a number to --tol");
  const auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  why = {{"method", e.method},
         {"solve_error_estimate", e.estimate},
         {"fraction", fraction},
         {"tolerance", fraction * e.estimate},
         {"max_diff_h_2h", e.diff_h_2h},
         {"max_diff_2h_4h", num(e.diff_2h_4h)},
         {"nodes_2h", e.nodes_2h},
         {"nodes_4h", e.nodes_4h},
         {"observed_order", num(e.observed_order)},
         {"order", e.order}};
  std::printf("situation %zu: solve error estimate %.4g (%s, order %.3g; max|V_h - V_2h| %.4g), tolerance %.4g\n", k,
              e.estimate, e.method.c_str(), e.order, e.diff_h_2h, fraction * e.estimate);
  return fraction * e.estimate;
}

double parse_tol(CompressArgs& a) {
  if (a.tol_text == "auto") {
    if (a.relative) throw Error(ErrorCode::kInvalidArgument, "--tol auto and --relative exclude each other");
    if (!(a.tol_fraction > 0) || !(a.tol_fraction <= 1))
      throw Error(ErrorCode::kInvalidArgument, "--tol-fraction must be in (0, 1] (got " + std::to_string(a.tol_fraction) + ")");
    return 0.0;
  }
  if (a.tol_text.empty()) return 0.0;
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(a.tol_text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != a.tol_text.size()) throw Error(ErrorCode::kInvalidArgument, "--tol must be a number or auto (got " + a.tol_text + ")");
  return v;
}

void run_compress(CompressArgs a) {
  const compress::Codec codec = compress::parse_codec(a.codec);
  a.tol = parse_tol(a);
  const bool tol_auto = a.tol_text == "auto";
  if (tol_auto && codec == compress::Codec::kLossless) throw Error(ErrorCode::kInvalidArgument, "--tol auto with --codec lossless: nothing to set");
  if (codec != compress::Codec::kLossless && !tol_auto && !(a.tol > 0))
    throw Error(ErrorCode::kInvalidArgument, "--tol must be > 0 (got " + std::to_string(a.tol) + ")");
  formats::check_output_path(a.out);  // before encoding
  const TableSet set = formats::read_hjt(a.in);
  std::vector<formats::HjtSection> sections = formats::table_set_sections(set, {formats::ValueType::kFloat64, command_line()});
  nlohmann::json info = nlohmann::json::array();
  std::uint64_t raw_total = 0, packed_total = 0;
  // --tol auto: every situation's estimate first (each is two coarser solves), then the table.
  std::vector<double> auto_tol(set.size(), 0.0);
  std::vector<nlohmann::json> why(set.size());
  if (tol_auto)
    for (std::size_t k = 0; k < set.size(); ++k) auto_tol[k] = auto_tolerance(set, k, a.tol_fraction, why[k]);
  std::printf("%-9s %-8s %12s %12s %9s %12s %12s %9s %9s\n", "situation", "codec", "raw_bytes", "bytes", "ratio",
              "max_error", "tolerance", "enc_s", "dec_s");
  for (auto& sec : sections) {
    if (sec.type != HJT_SECTION_VALUES) continue;
    const std::vector<double>& v = set.table(sec.situation).values;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    compress::EncodeOptions o;
    o.codec = codec;
    o.tolerance = tol_auto ? auto_tol[sec.situation] : a.relative ? a.tol * (*hi - *lo) : a.tol;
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
                    {"measured_max_error", e.max_error}, {"relative", a.relative}, {"tol_argument", tol_auto ? nlohmann::json("auto") : nlohmann::json(a.tol)},
                    {"value_range", {*lo, *hi}}, {"bytes", e.payload.size()}, {"raw_bytes", raw},
                    {"parameters", nlohmann::json::parse(e.parameters_json)}});
    if (tol_auto) info.back()["tol_auto"] = why[sec.situation];
    sec.codec = e.codec_id;
    sec.payload = e.payload;
    sec.decoded_length = raw;
  }
  auto& meta_sec = sections.front();  // table_set_sections puts METADATA first
  auto meta = nlohmann::json::parse(meta_sec.payload.begin(), meta_sec.payload.end());
  meta["compression"] = {{"situations", info}, {"verified", "max |V - V'| measured over every node after decoding"}};
  const std::string text = meta.dump(1);
  meta_sec.payload.assign(text.begin(), text.end());
  // The metadata would otherwise be ~15 % of a well-compressed file (docs/compression.md).
  formats::pack_metadata(meta_sec);
  // The input's attainable-set clouds go along: they do not depend on how the values are stored.
  std::size_t clouds = 0;
  for (auto& c : formats::copy_sections(formats::open_hjt(a.in).get(), HJT_SECTION_CLOUD)) {
    sections.push_back(std::move(c));
    ++clouds;
  }
  // Opened by the runtime (every checksum and codec header, as the vehicle will see them) before
  // it takes the name, so a refused file never replaces the old one.
  formats::write_checked_container(a.out, sections);
  if (clouds > 0) std::printf("kept %zu CLOUD section(s) of %s\n", clouds, a.in.c_str());
  std::printf("total: %llu -> %llu bytes, ratio %.2f; wrote %s\n", static_cast<unsigned long long>(raw_total),
              static_cast<unsigned long long>(packed_total), static_cast<double>(raw_total) / static_cast<double>(packed_total),
              a.out.c_str());
}

void register_compress(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("compress", "Compress every situation of a .hjt with a verified max-error bound");
  auto a = std::make_shared<CompressArgs>();
  cmd->add_option("input", a->in, "input .hjt file")->required();
  cmd->add_option("-o,--output", a->out, "output .hjt file")->required();
  cmd->add_option("--tol", a->tol_text,
                  "max |V - V'| allowed at every node (absolute unless --relative), or auto: "
                  "--tol-fraction x each situation's estimated solve error (docs/compression.md)");
  cmd->add_option("--tol-fraction", a->tol_fraction, "--tol auto: the fraction of the solve-error estimate (default 0.1)");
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
