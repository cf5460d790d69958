// `hjtab convert IN OUT`: any supported format to any other, chosen by extension; the output is
// written atomically, and what OUT cannot hold is reported on stderr. A .hjt input may use any
// codec `hjtab compress` writes; foreign arrays need a grid (sidecar or --grid).
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/convert.hpp"
#include "hjtab/formats/memory_budget.hpp"

namespace hjtab::cli {
namespace {

struct ConvertArgs {
  std::string in, out, type = "float64", mat_version = "5";
  long long situation = -1;
  formats::ConvertOptions options;
  bool quiet = false;
  std::string max_memory;  // empty: the machine's physical memory
  std::string grid, periodic;  // foreign arrays: --grid 'x:lo:hi:n,...', --periodic NAME[,NAME]
};

void register_convert(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "convert", "Convert a table between .hjt .npy .npz .h5 .mat .xml .txt .bin (by extension)");
  auto a = std::make_shared<ConvertArgs>();
  cmd->add_option("IN", a->in, "input file")->required();
  cmd->add_option("OUT", a->out, "output file")->required();
  cmd->add_option(
      "--var", a->options.variable,
      "array/dataset/variable to read from a foreign file (mat: also the name written)");
  cmd->add_option("--situation", a->situation, "write only this situation (index)");
  cmd->add_option("--time-param", a->options.time_parameter,
                  "mat: the situation parameter written as tau");
  cmd->add_option("--type", a->type, "value type of the output: float64 or float32")
      ->check(CLI::IsMember({"float64", "float32"}));
  cmd->add_option("--mat-version", a->mat_version, "MATLAB file version: 5 or 7.3")
      ->check(CLI::IsMember({"5", "7.3"}));
  cmd->add_option("--npy-version", a->options.npy_version, "npy format version 1, 2 or 3")
      ->check(CLI::Range(1, 3));
  cmd->add_flag("--fortran", a->options.fortran_order, "npy: store column-major (Fortran order)");
  cmd->add_flag("--mat-xs", a->options.mat_grid_xs,
                "mat: also write g.xs, the node coordinates per axis (helperOC reads it)");
  cmd->add_option("--compress", a->options.compression,
                  "h5: deflate level 0-9; npz/mat: compress when > 0")
      ->check(CLI::Range(0, 9));
  cmd->add_option("--max-memory", a->max_memory,
                  "refuse inputs that need more memory than this (e.g. 8G; default: the "
                  "machine's physical memory)");
  cmd->add_option("--grid", a->grid,
                  "grid of a foreign .npy/.npz/.h5/.mat: 'NAME:LO:HI:N,...' (periodic: HI = the "
                  "period end); replaces the file's or sidecar's grid");
  cmd->add_option("--periodic", a->periodic,
                  "foreign arrays: make these axes periodic (comma-separated names)");
  cmd->add_flag("--quiet", a->quiet, "do not report what the output format cannot hold");
  cmd->callback([&action, a] {
    action = [a] {
      a->options.value_type =
          a->type == "float32" ? formats::ValueType::kFloat32 : formats::ValueType::kFloat64;
      a->options.mat_version =
          a->mat_version == "7.3" ? formats::MatVersion::kV73 : formats::MatVersion::kV5;
      if (a->situation >= 0) a->options.situation = static_cast<std::size_t>(a->situation);
      a->options.command = command_line();
      const auto out_format = formats::format_from_extension(a->out);
      formats::check_output_path(a->out);  // before reading the input
      if (out_format == formats::FileFormat::kNpy) formats::check_output_path(a->out + ".json");
      a->options.max_memory = a->max_memory.empty()
                                  ? formats::physical_memory_bytes()
                                  : formats::parse_bytes(a->max_memory, "--max-memory");
      formats::ConvertOptions read_options;
      read_options.variable = a->options.variable;
      read_options.max_memory = a->options.max_memory;
      read_options.grid = formats::parse_foreign_grid(a->grid, a->periodic);
      read_options.decode_archival = compress::decode;  // zfp / zstd .hjt (tools side only)
      const TableSet set = formats::read_table_set(a->in, read_options);
      formats::write_table_set(a->out, set, a->options);
      if (!a->quiet)
        for (const auto& line : formats::conversion_losses(out_format, set, a->options))
          std::fprintf(stderr, "hjtab convert: %s: %s\n", a->out.c_str(), line.c_str());
    };
  });
}

const CommandRegistrar registrar{"convert", register_convert};
}  // namespace

}  // namespace hjtab::cli
