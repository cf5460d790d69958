// Reading .hjt into a TableSet through the runtime's validating reader (one parser for all).
#include <cctype>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <zstd.h>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/memory_budget.hpp"
#include "hjtab/formats/text_checks.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"
#include "metadata_dictionary.hpp"

namespace hjtab::formats {

namespace {

// The foreign format a non-.hjt file is in, from its first bytes (else its extension): "" when
// neither says. .mat v7.3 is HDF5 behind a 512-byte MATLAB text header, so the text comes first.
std::string foreign_format(const std::filesystem::path& path) {
  char head[16] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(head, sizeof head);
  const std::string h(head, static_cast<std::size_t>(in.gcount()));
  if (h.rfind("\x93NUMPY", 0) == 0) return ".npy";
  if (h.rfind("PK\x03\x04", 0) == 0) return ".npz";
  if (h.rfind("MATLAB", 0) == 0) return ".mat";
  if (h.rfind("\x89HDF\r\n\x1a\n", 0) == 0) return ".h5";
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* known : {".npy", ".npz", ".h5", ".hdf5", ".mat"})
    if (ext == known) return ext;
  return "";
}

}  // namespace

std::vector<HjtSection> copy_sections(const hjt_table* t, std::uint32_t type) {
  std::vector<HjtSection> out;
  for (std::uint32_t i = 0; i < hjt_section_count(t); ++i) {
    hjt_section_view v;
    if (hjt_section(t, i, &v) != HJT_OK || (type != 0 && v.type != type)) continue;
    HjtSection s;
    s.type = v.type;
    s.codec = v.codec;
    s.situation = v.situation;
    const auto* p = static_cast<const unsigned char*>(v.data);
    s.payload.assign(p, p + v.length);
    s.decoded_length = v.decoded_length;
    out.push_back(std::move(s));
  }
  return out;
}

HjtHandle open_hjt(const std::filesystem::path& path) {
  hjt_status status = HJT_OK;
  char detail[256] = {};
  hjt_table* t = hjt_open_ex(path.c_str(), &status, detail, sizeof detail);
  if (!t && status == HJT_ERR_MAGIC) {
    // Every command's open comes here: name the command that reads this file instead.
    const std::string format = foreign_format(path);
    if (!format.empty()) {
      std::filesystem::path out = path;
      out.replace_extension(".hjt");
      // convert picks the reader by extension: a file named otherwise is renamed first.
      std::string ext = path.extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      const bool named = ext == format || (format == ".h5" && ext == ".hdf5");
      throw Error(ErrorCode::kFormat,
                  path.string() + " is a " + format + " file: " +
                      (named ? "use hjtab convert " + path.string() + " " + out.string()
                             : "rename it to " +
                                   std::filesystem::path(out).replace_extension(format).string() +
                                   " and use hjtab convert " +
                                   std::filesystem::path(out).replace_extension(format).string() +
                                   " " + out.string()));
    }
  }
  if (!t) throw Error(status == HJT_ERR_IO ? ErrorCode::kIo : ErrorCode::kFormat,
                      path.string() + ": " + hjt_status_message(status) + " (" + detail + ")");
  return HjtHandle(t, &hjt_close);
}

std::string metadata_text(const hjt_table* t, const std::string& name) {
  std::size_t length = 0;
  if (const char* text = hjt_metadata(t, &length)) return {text, length};
  // A zstd METADATA section (the runtime has checked its frame magic and 2 <= decoded_length <=
  // HJT_MAX_METADATA_BYTES): the frame must declare exactly decoded_length bytes and hold them.
  for (std::uint32_t i = 0; i < hjt_section_count(t); ++i) {
    hjt_section_view s;
    hjt_section(t, i, &s);
    if (s.type != HJT_SECTION_METADATA) continue;
    const auto fail = [&](const std::string& what) {
      return Error(ErrorCode::kFormat, name + ": METADATA section (zstd): " + what);
    };
    if (s.codec != HJT_CODEC_ZSTD) throw fail("codec " + std::to_string(s.codec) + " is not zstd");
    const unsigned long long declared = ZSTD_getFrameContentSize(s.data, s.length);
    if (declared != s.decoded_length)
      throw fail("the frame declares " +
                 (declared == ZSTD_CONTENTSIZE_UNKNOWN || declared == ZSTD_CONTENTSIZE_ERROR
                      ? std::string("no content size")
                      : std::to_string(declared) + " bytes") +
                 ", the section entry " + std::to_string(s.decoded_length));
    const std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> dctx(ZSTD_createDCtx(), &ZSTD_freeDCtx);
    if (!dctx) throw Error(ErrorCode::kIo, name + ": cannot allocate a zstd context");
    std::string text(static_cast<std::size_t>(s.decoded_length), '\0');
    const auto& dict = detail::kMetadataDictionary;
    if (ZSTD_isError(ZSTD_DCtx_loadDictionary(dctx.get(), dict.data(), dict.size())))
      throw fail("zstd refused the metadata dictionary");
    const std::size_t n = ZSTD_decompressDCtx(dctx.get(), text.data(), text.size(), s.data, s.length);
    if (ZSTD_isError(n)) throw fail(std::string("zstd: ") + ZSTD_getErrorName(n));
    if (n != text.size()) throw fail("decoded " + std::to_string(n) + " of " + std::to_string(text.size()) + " bytes");
    return text;
  }
  throw Error(ErrorCode::kFormat, name + ": no METADATA section");
}

std::string read_metadata_text(const std::filesystem::path& path) {
  return metadata_text(open_hjt(path).get(), path.string());
}

TableSet read_hjt(const std::filesystem::path& path, std::uint64_t max_memory) {
  const HjtHandle t = open_hjt(path);
  auto fail = [&](const std::string& what) -> Error { return Error(ErrorCode::kFormat, path.string() + ": " + what); };

  std::vector<Axis> axes;
  for (std::uint32_t k = 0; k < hjt_ndim(t.get()); ++k) {
    hjt_axis_info a;
    hjt_axis(t.get(), k, &a);
    // Names go on into JSON (sidecars, descriptions), which holds UTF-8 only: refuse them here.
    check_utf8(a.name, path.string() + ": GRID axis " + std::to_string(k) + " name");
    check_utf8(a.unit, path.string() + ": GRID axis " + std::to_string(k) + " unit");
    axes.push_back({a.name, a.lo, a.hi, a.n, a.periodic != 0, a.unit});
  }
  Grid grid(std::move(axes));
  std::vector<std::string> names;
  for (std::uint32_t j = 0; j < hjt_param_count(t.get()); ++j) {
    names.emplace_back(hjt_param_name(t.get(), j));
    check_utf8(names.back(), path.string() + ": SITUATIONS parameter " + std::to_string(j) + " name");
  }

  const std::string meta_text = metadata_text(t.get(), path.string());
  check_json_depth(meta_text, path.string() + ": METADATA");
  const auto meta = nlohmann::json::parse(meta_text, nullptr, false);
  if (meta.is_discarded() || !meta.is_object()) throw fail("METADATA section is not a JSON object");
  const auto situations = meta.value("situations", nlohmann::json::array());
  if (!situations.is_array() || situations.size() != hjt_situation_count(t.get()))
    throw fail("METADATA 'situations' does not list " + std::to_string(hjt_situation_count(t.get())) + " situations");

  // The decoded values, once as read and once in the set's tables.
  check_memory(path.string(),
               "decoding " + std::to_string(hjt_situation_count(t.get())) + " situations of " +
                   std::to_string(grid.size()) + " nodes",
               2.0 * sizeof(double) * static_cast<double>(grid.size()) *
                   static_cast<double>(hjt_situation_count(t.get())),
               max_memory);
  TableSet set(grid, names);
  set.outside_slope = hjt_outside_slope(t.get());
  if (meta.contains("metadata")) set.metadata_json = meta["metadata"].dump();
  std::vector<std::vector<double>> values(hjt_situation_count(t.get()));
  for (std::uint32_t i = 0; i < hjt_section_count(t.get()); ++i) {
    hjt_section_view s;
    hjt_section(t.get(), i, &s);
    if (s.type != HJT_SECTION_VALUES) continue;
    auto& v = values.at(s.situation);
    v.resize(grid.size());
    if (s.codec == HJT_CODEC_RAW_F64) {
      std::memcpy(v.data(), s.data, v.size() * sizeof(double));
    } else if (s.codec == HJT_CODEC_RAW_F32) {
      const auto* f = static_cast<const float*>(s.data);
      for (std::size_t n = 0; n < v.size(); ++n) v[n] = f[n];
    } else if (hjt_decode_values(t.get(), s.situation, v.data(), v.size()) != HJT_OK) {
      throw fail("situation " + std::to_string(s.situation) + ": codec " + std::to_string(s.codec) +
                 " is archival (zfp/zstd); decode it with hjtab::compress::decode");
    }
  }
  for (std::uint32_t k = 0; k < hjt_situation_count(t.get()); ++k) {
    std::vector<double> params(names.size());
    hjt_situation_params(t.get(), k, params.data());
    const auto& sm = situations[k];
    const std::string table_meta = sm.is_object() && sm.contains("metadata") ? sm["metadata"].dump() : "{}";
    try {
      set.add(std::move(params), Table(grid, std::move(values[k]), table_meta));
    } catch (const Error& e) {
      throw fail("situation " + std::to_string(k) + ": " + e.what());
    }
  }
  return set;
}

}  // namespace hjtab::formats
