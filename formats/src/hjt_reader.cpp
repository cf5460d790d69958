// Reading .hjt into a TableSet through the runtime's validating reader (one parser for all).
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/memory_budget.hpp"
#include "hjtab/formats/text_checks.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"

namespace hjtab::formats {

HjtHandle open_hjt(const std::filesystem::path& path) {
  hjt_status status = HJT_OK;
  char detail[256] = {};
  hjt_table* t = hjt_open_ex(path.c_str(), &status, detail, sizeof detail);
  if (!t) throw Error(status == HJT_ERR_IO ? ErrorCode::kIo : ErrorCode::kFormat,
                      path.string() + ": " + hjt_status_message(status) + " (" + detail + ")");
  return HjtHandle(t, &hjt_close);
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

  std::size_t meta_len = 0;
  const char* meta_text = hjt_metadata(t.get(), &meta_len);
  check_json_depth({meta_text, meta_len}, path.string() + ": METADATA");
  const auto meta = nlohmann::json::parse(meta_text, meta_text + meta_len, nullptr, false);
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
