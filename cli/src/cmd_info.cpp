// `hjtab info FILE [--json]`: grid, situations, sections and metadata of a .hjt file.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/text_checks.hpp"

namespace hjtab::cli {
namespace {

const char* section_type_name(std::uint32_t type) {
  switch (type) {
    case HJT_SECTION_METADATA: return "metadata";
    case HJT_SECTION_GRID: return "grid";
    case HJT_SECTION_SITUATIONS: return "situations";
    case HJT_SECTION_VALUES: return "values";
    case HJT_SECTION_CLOUD: return "cloud";
  }
  return "unknown";
}

// The runtime's codec table names every id it knows.
const char* codec_name(std::uint32_t codec) {
  const char* name = hjt_codec_name(codec);
  return name ? name : "unknown";
}

nlohmann::json describe(const std::string& path, const hjt_table* t) {
  nlohmann::json j;
  j["file"] = path;
  const std::string meta_text = formats::metadata_text(t, path);
  formats::check_json_depth(meta_text, path + ": METADATA");
  auto meta = nlohmann::json::parse(meta_text, nullptr, false);
  if (meta.is_discarded()) throw Error(ErrorCode::kFormat, path + ": METADATA section is not valid JSON");
  j["format"] = meta.value("format", nlohmann::json::object());
  nlohmann::json axes = nlohmann::json::array();
  std::uint64_t nodes = 1;
  for (std::uint32_t k = 0; k < hjt_ndim(t); ++k) {
    hjt_axis_info a;
    hjt_axis(t, k, &a);
    formats::check_utf8(a.name, path + ": GRID axis " + std::to_string(k) + " name");
    formats::check_utf8(a.unit, path + ": GRID axis " + std::to_string(k) + " unit");
    axes.push_back({{"name", a.name}, {"lo", a.lo}, {"hi", a.hi}, {"n", a.n}, {"periodic", a.periodic != 0},
                    {"unit", a.unit}, {"spacing", a.spacing}});
    nodes *= a.n;
  }
  j["grid"] = {{"axes", axes}, {"nodes", nodes}, {"outside_slope", hjt_outside_slope(t)}};
  nlohmann::json situations = nlohmann::json::array();
  const auto meta_situations = meta.value("situations", nlohmann::json::array());
  std::vector<double> params(hjt_param_count(t));
  for (std::uint32_t i = 0; i < params.size(); ++i)
    formats::check_utf8(hjt_param_name(t, i),
                        path + ": SITUATIONS parameter " + std::to_string(i) + " name");
  for (std::uint32_t s = 0; s < hjt_situation_count(t); ++s) {
    hjt_situation_params(t, s, params.data());
    nlohmann::json p = nlohmann::json::object();
    for (std::uint32_t i = 0; i < params.size(); ++i) p[hjt_param_name(t, i)] = params[i];
    nlohmann::json entry = {{"index", s}, {"parameters", p}};
    if (s < meta_situations.size() && meta_situations[s].contains("metadata")) entry["metadata"] = meta_situations[s]["metadata"];
    situations.push_back(entry);
  }
  nlohmann::json sections = nlohmann::json::array();
  std::uint64_t bytes = 0;
  for (std::uint32_t i = 0; i < hjt_section_count(t); ++i) {
    hjt_section_view v;
    hjt_section(t, i, &v);
    nlohmann::json e = {{"type", section_type_name(v.type)}, {"codec", codec_name(v.codec)},
                        {"length", v.length}, {"decoded_length", v.decoded_length}};
    if (v.situation != HJT_NO_SITUATION) e["situation"] = v.situation;
    sections.push_back(e);
    bytes += v.length;
    // Each situation's storage: the codec of its VALUES section, and the tolerance and error
    // that `hjtab compress` measured over every node (its "compression" record).
    if (v.type == HJT_SECTION_VALUES && v.situation < situations.size()) {
      nlohmann::json c = {{"codec", codec_name(v.codec)}, {"bytes", v.length}, {"raw_bytes", v.decoded_length}};
      const auto record = meta.contains("compression") && meta["compression"].is_object()
                              ? meta["compression"].value("situations", nlohmann::json::array())
                              : nlohmann::json::array();
      for (const auto& r : record)
        if (r.is_object() && r.value("situation", -1LL) == static_cast<long long>(v.situation))
          for (const char* key : {"tolerance", "measured_max_error"})
            if (r.contains(key) && r[key].is_number()) c[key] = r[key];
      situations[v.situation]["storage"] = c;
    }
  }
  j["situations"] = situations;
  j["sections"] = sections;
  j["payload_bytes"] = bytes;
  j["value_type"] = meta.value("value_type", "");
  j["metadata"] = meta.value("metadata", nlohmann::json::object());
  j["provenance"] = meta.value("provenance", nlohmann::json::object());
  return j;
}

// Text from the file, safe for a terminal: control characters escaped, long text clipped.
std::string shown(const std::string& s, std::size_t max_bytes = 200) {
  return formats::printable(formats::clipped(s, max_bytes));
}

void print_human(const nlohmann::json& j) {
  std::printf("%s: .hjt format %d.%d, %s values\n", shown(j["file"].get<std::string>(), 4096).c_str(),
              j["format"].value("major", 0), j["format"].value("minor", 0),
              shown(j["value_type"].is_string() ? j["value_type"].get<std::string>() : "?").c_str());
  std::printf("grid: %zu axes, %llu nodes, outside slope %g\n", j["grid"]["axes"].size(),
              static_cast<unsigned long long>(j["grid"]["nodes"].get<std::uint64_t>()), j["grid"]["outside_slope"].get<double>());
  for (const auto& a : j["grid"]["axes"])
    std::printf("  %-12s [%g, %g%s  n = %llu  spacing %g %s\n", shown(a["name"].get<std::string>()).c_str(), a["lo"].get<double>(),
                a["hi"].get<double>(), a["periodic"].get<bool>() ? ") periodic" : "]",
                static_cast<unsigned long long>(a["n"].get<std::uint64_t>()), a["spacing"].get<double>(),
                shown(a["unit"].get<std::string>()).c_str());
  std::printf("situations: %zu\n", j["situations"].size());
  for (const auto& s : j["situations"]) {
    std::string storage;
    if (s.contains("storage")) {
      const auto& c = s["storage"];
      char b[160];
      const double bytes = c["bytes"].get<double>();
      std::snprintf(b, sizeof b, "  %s, %.0f bytes (ratio %.2f)", c["codec"].get<std::string>().c_str(), bytes,
                    bytes > 0 ? c["raw_bytes"].get<double>() / bytes : 0.0);
      storage = b;
      if (c.contains("tolerance")) {
        std::snprintf(b, sizeof b, ", tolerance %.6g, measured max error %.6g", c["tolerance"].get<double>(),
                      c.value("measured_max_error", 0.0));
        storage += b;
      } else if (c["codec"] == "raw-f64" || c["codec"] == "raw-f32") {
        storage += ", uncompressed";
      }
    }
    std::printf("  #%llu %s%s\n", static_cast<unsigned long long>(s["index"].get<std::uint64_t>()),
                shown(s["parameters"].dump(), 4096).c_str(), storage.c_str());
  }
  std::printf("sections: %zu, %llu payload bytes\n", j["sections"].size(), static_cast<unsigned long long>(j["payload_bytes"].get<std::uint64_t>()));
  // JSON dumps escape control characters; long metadata is clipped (--json prints it whole).
  if (!j["metadata"].empty()) std::printf("metadata: %s\n", shown(j["metadata"].dump(), 4096).c_str());
  const auto& p = j["provenance"];
  auto text = [&](const char* key, const char* fallback) {
    return shown(p.contains(key) && p[key].is_string() ? p[key].get<std::string>() : fallback, 4096);
  };
  if (p.is_object() && !p.empty()) std::printf("written by hjtab %s on %s: %s\n", text("version", "?").c_str(), text("created", "?").c_str(), text("command", "").c_str());
}

}  // namespace

namespace {
void register_info(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand("info", "Show the grid, situations, sections and metadata of a .hjt file");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("FILE", *path, "a .hjt file")->required();
  cmd->add_flag("--json", *json, "print one JSON object instead of text");
  cmd->callback([&action, path, json] {
    action = [path, json] {
      const auto t = formats::open_hjt(*path);
      const auto j = describe(*path, t.get());
      if (*json) std::cout << j.dump(2) << "\n";
      else print_human(j);
    };
  });
}

const CommandRegistrar registrar{"info", register_info};
}  // namespace

}  // namespace hjtab::cli
