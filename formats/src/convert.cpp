// Reading and writing any supported format by extension; errors always name the file.
#include "hjtab/formats/convert.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>

#include "hjtab/error.hpp"
#include "hjtab/formats/archive.hpp"
#include "hjtab/formats/hdf5.hpp"
#include "hjtab/formats/memory_budget.hpp"
#include "hjtab/formats/npy.hpp"
#include "hjtab/formats/text_checks.hpp"

namespace hjtab::formats {

namespace {
// Prefixes the file name to errors from lower layers that did not name it.
template <typename F>
auto naming(const std::filesystem::path& path, F&& f) {
  try {
    return f();
  } catch (const Error& e) {
    const std::string msg = e.what();
    if (msg.find(path.string()) != std::string::npos) throw;
    throw Error(e.code(), path.string() + ": " + msg);
  }
}

TableSet pick(const TableSet& set, const ConvertOptions& o) {
  if (!o.situation) return set;
  if (*o.situation >= set.size())
    throw Error(ErrorCode::kInvalidArgument, "--situation " + std::to_string(*o.situation) +
                                                 " out of range, the set has " +
                                                 std::to_string(set.size()) + " situations");
  TableSet one(set.grid(), set.parameter_names());
  one.add(set.parameters(*o.situation), set.table(*o.situation));
  one.metadata_json = set.metadata_json;
  one.outside_slope = set.outside_slope;
  return one;
}
}  // namespace

FileFormat format_from_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".hjt") return FileFormat::kHjt;
  if (ext == ".npy") return FileFormat::kNpy;
  if (ext == ".npz") return FileFormat::kNpz;
  if (ext == ".h5" || ext == ".hdf5") return FileFormat::kH5;
  if (ext == ".mat") return FileFormat::kMat;
  if (ext == ".xml") return FileFormat::kXml;
  if (ext == ".txt") return FileFormat::kText;
  if (ext == ".bin") return FileFormat::kBinary;
  throw Error(ErrorCode::kInvalidArgument,
              path.string() + ": unknown extension '" + ext +
                  "', expected .hjt .npy .npz .h5 .mat .xml .txt .bin");
}

const char* format_name(FileFormat f) {
  switch (f) {
    case FileFormat::kHjt:
      return "hjt";
    case FileFormat::kNpy:
      return "npy";
    case FileFormat::kNpz:
      return "npz";
    case FileFormat::kH5:
      return "hdf5";
    case FileFormat::kMat:
      return "mat";
    case FileFormat::kXml:
      return "xml archive";
    case FileFormat::kText:
      return "text archive";
    case FileFormat::kBinary:
      return "binary archive";
  }
  return "?";
}

namespace {
// Names go on into JSON (descriptions, sidecars, METADATA), which holds UTF-8 only; an archive
// can carry any bytes, so every format's names are checked here, at read.
void check_names(const TableSet& set, const std::filesystem::path& path) {
  const std::string file = path.string();
  for (std::size_t k = 0; k < set.grid().ndim(); ++k) {
    check_utf8(set.grid().axis(k).name, file + ": axis " + std::to_string(k) + " name");
    check_utf8(set.grid().axis(k).unit, file + ": axis " + std::to_string(k) + " unit");
  }
  for (std::size_t j = 0; j < set.parameter_names().size(); ++j)
    check_utf8(set.parameter_names()[j], file + ": parameter " + std::to_string(j) + " name");
}

bool archival(std::uint32_t codec) { return codec == HJT_CODEC_ZFP || codec == HJT_CODEC_ZSTD; }

// Removes a scratch file on every way out.
struct ScratchFile {
  std::filesystem::path path;
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

// A .hjt whose VALUES use codecs the runtime does not decode (zfp, zstd): those sections are
// decoded by o.decode_archival into RAW_F64 in a scratch copy, which read_hjt then reads with
// every check (one reader for every .hjt).
TableSet read_hjt_any_codec(const std::filesystem::path& path, const ConvertOptions& o) {
  if (!o.decode_archival) return read_hjt(path, o.max_memory);
  const HjtHandle t = open_hjt(path);
  bool any = false;
  for (std::uint32_t i = 0; i < hjt_section_count(t.get()); ++i) {
    hjt_section_view v;
    hjt_section(t.get(), i, &v);
    any = any || (v.type == HJT_SECTION_VALUES && archival(v.codec));
  }
  if (!any) return read_hjt(path, o.max_memory);
  std::vector<Axis> axes;
  for (std::uint32_t k = 0; k < hjt_ndim(t.get()); ++k) {
    hjt_axis_info a;
    hjt_axis(t.get(), k, &a);
    axes.push_back({a.name, a.lo, a.hi, a.n, a.periodic != 0, a.unit});
  }
  const Grid grid(std::move(axes));
  // The raw copy's bytes, then read_hjt's own two copies of every situation.
  check_memory(path.string(),
               "decoding " + std::to_string(hjt_situation_count(t.get())) + " situations of " +
                   std::to_string(grid.size()) + " nodes",
               (1.0 + kConvertCopies) * sizeof(double) * static_cast<double>(grid.size()) *
                   static_cast<double>(hjt_situation_count(t.get())),
               o.max_memory);
  std::vector<HjtSection> sections;
  for (std::uint32_t i = 0; i < hjt_section_count(t.get()); ++i) {
    hjt_section_view v;
    hjt_section(t.get(), i, &v);
    const auto* p = static_cast<const unsigned char*>(v.data);
    HjtSection sec{v.type, v.codec, v.situation, {p, p + v.length}, v.decoded_length};
    if (v.type == HJT_SECTION_VALUES && archival(v.codec)) {
      const std::vector<double> d = o.decode_archival(grid, v.codec, sec.payload);
      if (d.size() != grid.size())
        throw Error(ErrorCode::kFormat, "situation " + std::to_string(v.situation) + ": codec " +
                                            std::to_string(v.codec) + " decoded " +
                                            std::to_string(d.size()) + " values, the grid has " +
                                            std::to_string(grid.size()));
      const auto* b = reinterpret_cast<const unsigned char*>(d.data());
      sec = {v.type, HJT_CODEC_RAW_F64, v.situation, {b, b + d.size() * sizeof(double)}, 0};
    }
    sections.push_back(std::move(sec));
  }
  static std::atomic<unsigned> counter{0};
  const ScratchFile scratch{std::filesystem::temp_directory_path() /
                            ("hjtab-decode-" + std::to_string(getpid()) + "-" +
                             std::to_string(counter++) + ".hjt")};
  write_container(scratch.path, sections);
  try {
    return read_hjt(scratch.path, o.max_memory);
  } catch (const Error& e) {  // name the input, not the scratch copy
    std::string msg = e.what();
    if (msg.rfind(scratch.path.string(), 0) == 0) msg = msg.substr(scratch.path.string().size());
    throw Error(e.code(), path.string() + msg);
  }
}

TableSet read_any(const std::filesystem::path& path, FileFormat f, const ConvertOptions& o) {
  return naming(path, [&] {
    if (!o.grid.empty() && f != FileFormat::kNpy && f != FileFormat::kNpz &&
        f != FileFormat::kH5 && f != FileFormat::kMat)
      throw Error(ErrorCode::kInvalidArgument,
                  std::string("--grid and --periodic apply to .npy .npz .h5 .mat inputs, not ") +
                      format_name(f) + " (which carries its own grid)");
    switch (f) {
      case FileFormat::kHjt:
        return read_hjt_any_codec(path, o);
      case FileFormat::kNpy:
        return read_npy(path, o.max_memory, o.grid);
      case FileFormat::kNpz:
        return read_npz(path, o.variable, o.max_memory, o.grid);
      case FileFormat::kH5:
        return read_h5(path, o.variable, o.max_memory, o.grid);
      case FileFormat::kMat:
        return read_mat(path, o.variable.empty() ? "data" : o.variable, o.max_memory, o.grid);
      case FileFormat::kXml:
        return load_archive(path, ArchiveKind::kXml);
      case FileFormat::kText:
        return load_archive(path, ArchiveKind::kText);
      case FileFormat::kBinary:
        return load_archive(path, ArchiveKind::kBinary);
    }
    return TableSet{};
  });
}
}  // namespace

TableSet read_table_set(const std::filesystem::path& path, const ConvertOptions& o) {
  const FileFormat f = format_from_extension(path);
  TableSet set = read_any(path, f, o);
  check_names(set, path);
  return set;
}

void write_table_set(const std::filesystem::path& path, const TableSet& input,
                     const ConvertOptions& o) {
  const FileFormat f = format_from_extension(path);
  naming(path, [&] {
    const TableSet set = pick(input, o);
    switch (f) {
      case FileFormat::kHjt:
        write_hjt(path, set, {o.value_type, o.command});
        break;
      case FileFormat::kNpy:
        write_npy(path, set, {o.value_type, o.npy_version, o.fortran_order, false, true});
        break;
      case FileFormat::kNpz:
        write_npz(path, set, {o.value_type, o.npy_version, false, o.compression > 0, false});
        break;
      case FileFormat::kH5:
        write_h5(path, set, {o.value_type, o.compression});
        break;
      case FileFormat::kMat:
        if (o.value_type != ValueType::kFloat64)
          throw Error(ErrorCode::kUnsupported, "the .mat writer stores float64 only");
        write_mat(path, set,
                  {o.mat_version, o.variable.empty() ? "data" : o.variable, o.compression > 0,
                   o.time_parameter, o.mat_grid_xs});
        break;
      case FileFormat::kXml:
        save_archive(path, set, ArchiveKind::kXml);
        break;
      case FileFormat::kText:
        save_archive(path, set, ArchiveKind::kText);
        break;
      case FileFormat::kBinary:
        save_archive(path, set, ArchiveKind::kBinary);
        break;
    }
    return 0;
  });
}

std::vector<std::string> conversion_losses(FileFormat out, const TableSet& set,
                                           const ConvertOptions& o) {
  std::vector<std::string> lost;
  if (o.value_type == ValueType::kFloat32 && out != FileFormat::kMat && out != FileFormat::kXml &&
      out != FileFormat::kText && out != FileFormat::kBinary)
    lost.push_back("values rounded to float32");
  if (o.situation && set.size() > 1)
    lost.push_back("only situation " + std::to_string(*o.situation) + " of " +
                   std::to_string(set.size()) + " written");
  if (out == FileFormat::kNpy)
    lost.push_back(
        "grid, parameters and metadata written to the sidecar .npy.json (numpy.load reads only the "
        "values)");
  return lost;
}

}  // namespace hjtab::formats
