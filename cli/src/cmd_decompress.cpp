// `hjtab decompress IN.hjt OUT`: the inverse of `compress`, the raw (float64) table of a file in
// any codec compress writes (runtime codecs through the runtime, zfp/zstd through
// hjtab::compress::decode). OUT by extension, as `convert`; its metadata keeps the compression
// record as `decompressed_from`, since the values are the decoded ones (within its tolerance).
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/convert.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/memory_budget.hpp"

namespace hjtab::cli {
namespace {

struct DecompressArgs {
  std::string in, out, max_memory;
  bool quiet = false;
};

// The METADATA's top-level "compression" record (null when the file was never compressed).
nlohmann::json compression_record(const std::string& path) {
  const auto meta = nlohmann::json::parse(formats::read_metadata_text(path), nullptr, false);
  return meta.is_object() && meta.contains("compression") ? meta["compression"] : nlohmann::json();
}

void run_decompress(const DecompressArgs& a) {
  if (formats::format_from_extension(a.in) != formats::FileFormat::kHjt)
    throw Error(ErrorCode::kInvalidArgument,
                a.in +
                    ": decompress reads a .hjt (other formats hold raw values: use hjtab "
                    "convert IN OUT)");
  const auto out_format = formats::format_from_extension(a.out);
  formats::check_output_path(a.out);  // before decoding
  if (out_format == formats::FileFormat::kNpy) formats::check_output_path(a.out + ".json");
  formats::ConvertOptions o;
  o.max_memory = a.max_memory.empty() ? formats::physical_memory_bytes()
                                      : formats::parse_bytes(a.max_memory, "--max-memory");
  o.decode_archival = compress::decode;
  o.command = command_line();
  TableSet set = formats::read_table_set(a.in, o);
  const auto record = compression_record(a.in);
  auto meta = nlohmann::json::parse(set.metadata_json.empty() ? "{}" : set.metadata_json);
  if (!record.is_null()) meta["decompressed_from"] = record;
  set.metadata_json = meta.dump();
  formats::write_table_set(a.out, set, o);
  if (record.is_null())
    std::printf("%s holds raw values (never compressed); wrote them to %s\n", a.in.c_str(),
                a.out.c_str());
  else
    for (const auto& s : record.value("situations", nlohmann::json::array()))
      std::printf("situation %u: %s, tolerance %.6g, measured max error %.6g\n",
                  s.value("situation", 0u), s.value("codec", std::string("?")).c_str(),
                  s.value("tolerance", 0.0), s.value("measured_max_error", 0.0));
  if (!a.quiet)
    for (const auto& line : formats::conversion_losses(out_format, set, o))
      std::fprintf(stderr, "hjtab decompress: %s: %s\n", a.out.c_str(), line.c_str());
}

void register_decompress(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "decompress", "Decode a compressed .hjt (any codec compress writes) to raw float64 values");
  auto a = std::make_shared<DecompressArgs>();
  cmd->add_option("IN", a->in, "input .hjt file")->required();
  cmd->add_option("OUT", a->out, "output file: .hjt .npy .npz .h5 .mat .xml .txt .bin")->required();
  cmd->add_option("--max-memory", a->max_memory,
                  "refuse inputs that need more memory than this (e.g. 8G; default: the "
                  "machine's physical memory)");
  cmd->add_flag("--quiet", a->quiet, "do not report what the output format cannot hold");
  cmd->callback([&action, a] { action = [a] { run_decompress(*a); }; });
}

const CommandRegistrar registrar{"decompress", register_decompress};
}  // namespace

}  // namespace hjtab::cli
