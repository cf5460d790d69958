// hjtab.load / hjtab.save for every format `hjtab convert` handles; a compressed set is written
// to .hjt with its verified payloads, as `hjtab compress` writes it.
#include <pybind11/stl.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "bindings.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/convert.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/situation_cloud.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::python {

namespace {

std::string path_text(py::handle p) {
  return py::str(py::module_::import("os").attr("fspath")(p)).cast<std::string>();
}

bool any_encoded(const Store& s, std::size_t only) {
  for (std::size_t k = 0; k < s.size(); ++k)
    if ((only == static_cast<std::size_t>(-1) || k == only) && s.encoded[k]) return true;
  return false;
}

// Sections of the set (or of situation `only`) with each compressed situation's payload in place
// of its raw values and the `compression` record in the metadata, as `hjtab compress` writes.
std::vector<formats::HjtSection> sections_of(const Store& s, std::size_t only,
                                             const formats::HjtWriteOptions& o) {
  const TableSet set = s.materialize(only);
  auto sections = formats::table_set_sections(set, o);
  if (!any_encoded(s, only)) return sections;
  nlohmann::json info = nlohmann::json::array();
  for (auto& sec : sections) {
    if (sec.type != HJT_SECTION_VALUES) continue;
    const std::size_t k = only == static_cast<std::size_t>(-1) ? sec.situation : only;
    const auto& e = s.encoded[k];
    if (!e) continue;
    info.push_back({{"situation", sec.situation},
                    {"codec", compress::codec_name(e->codec)},
                    {"tolerance", e->tolerance},
                    {"measured_max_error", e->max_error},
                    {"bytes", e->payload.size()},
                    {"raw_bytes", sec.payload.size()},
                    {"parameters", nlohmann::json::parse(e->parameters_json)}});
    sec.decoded_length = sec.payload.size();
    sec.codec = e->codec_id;
    sec.payload = e->payload;
  }
  auto& meta_sec = sections.front();  // table_set_sections puts METADATA first
  auto meta = nlohmann::json::parse(meta_sec.payload.begin(), meta_sec.payload.end());
  meta["compression"] = {{"situations", info},
                         {"verified", "max |V - V'| measured over every node after decoding"}};
  const std::string text = meta.dump(1);
  meta_sec.payload.assign(text.begin(), text.end());
  return sections;
}

// Writes the container after the runtime opened its temporary (every checksum and codec header,
// as the vehicle will see them): a file the runtime refuses never replaces the one at `path`.
void write_checked(const std::string& path, const std::vector<formats::HjtSection>& sections) {
  formats::write_checked_container(path, sections);
}

PySet add_cloud(py::handle obj, py::handle path_obj, const std::string& model, double horizon,
                std::vector<std::size_t> levels, std::size_t switches, std::size_t ras_steps,
                double max_step, double time_weight, std::vector<double> control_weights,
                std::vector<double> reference) {
  const Target t = target_of(obj, "add_cloud");
  const std::string path = path_text(path_obj);
  hjb::CloudOptions o;
  o.horizon = horizon;
  o.levels = std::move(levels);
  o.switches = switches;
  o.ras_steps = ras_steps;
  o.max_step = max_step;
  o.time_weight = time_weight;
  o.control_weights = std::move(control_weights);
  o.reference = std::move(reference);
  {
    py::gil_scoped_release release;
    auto sections = sections_of(*t.store, t.situation,
                                {formats::ValueType::kFloat64, "python hjtab.add_cloud"});
    formats::HjtSection c;
    c.type = HJT_SECTION_CLOUD;
    c.codec = HJT_CODEC_NONE;
    // The table's own stored model and situations (their currents as drifts), as `hjtab cloud`.
    std::vector<std::vector<double>> params;
    for (std::size_t k = 0; k < t.store->size(); ++k)
      if (t.situation == static_cast<std::size_t>(-1) || t.situation == k)
        params.push_back(t.store->set.parameters(k));
    const hjb::TableCloudGrid grid{t.store->set.grid().axes(), {}};  // SE(2) family, custom models
    c.payload = hjb::make_table_cloud(t.store->set.metadata_json, params, grid, model, o,
                                      t.store->source.empty() ? "the table" : t.store->source);
    sections.push_back(std::move(c));
    write_checked(path, sections);
  }
  return PySet{load_hjt_store(path)};
}

void save(py::handle obj, py::handle path_obj, const std::string& value_type,
          std::optional<std::size_t> situation, const std::string& variable,
          const std::string& time_parameter, const std::string& mat_version, int npy_version,
          bool fortran_order, int compression) {
  const Target t = target_of(obj, "save");
  const std::string path = path_text(path_obj);
  formats::ConvertOptions o;
  if (value_type == "float64")
    o.value_type = formats::ValueType::kFloat64;
  else if (value_type == "float32")
    o.value_type = formats::ValueType::kFloat32;
  else
    throw py::value_error("value_type: '" + value_type + "', expected 'float64' or 'float32'");
  if (mat_version == "5")
    o.mat_version = formats::MatVersion::kV5;
  else if (mat_version == "7.3")
    o.mat_version = formats::MatVersion::kV73;
  else
    throw py::value_error("mat_version: '" + mat_version + "', expected '5' or '7.3'");
  o.variable = variable;
  o.time_parameter = time_parameter;
  o.npy_version = npy_version;
  o.fortran_order = fortran_order;
  o.compression = compression;
  o.command = "python hjtab.save";
  std::size_t only = t.situation;
  if (situation) {
    if (only != static_cast<std::size_t>(-1))
      throw py::value_error("situation: give it with a TableSet, not a Table");
    if (*situation >= t.store->size())
      throw Error(ErrorCode::kInvalidArgument, "situation " + std::to_string(*situation) +
                                                   " out of range, the set has " +
                                                   std::to_string(t.store->size()) + " situations");
    only = *situation;
  }
  py::gil_scoped_release release;
  if (formats::format_from_extension(path) == formats::FileFormat::kHjt &&
      any_encoded(*t.store, only)) {
    if (o.value_type != formats::ValueType::kFloat64)
      throw Error(ErrorCode::kInvalidArgument,
                  path + ": a compressed table keeps its codec; value_type must be float64");
    write_checked(path, sections_of(*t.store, only, {o.value_type, o.command}));
    return;
  }
  formats::write_table_set(path, t.store->materialize(only), o);
}

PySet load(py::handle path_obj, const std::string& variable) {
  const std::string path = path_text(path_obj);
  py::gil_scoped_release release;
  if (formats::format_from_extension(path) == formats::FileFormat::kHjt)
    return PySet{load_hjt_store(path)};
  formats::ConvertOptions o;
  o.variable = variable;
  return PySet{store_of(formats::read_table_set(path, o), path)};
}

}  // namespace

void register_formats(py::module_& m) {
  m.def("load", &load, py::arg("path"), py::arg("variable") = "",
        "Reads any format by extension (.hjt .npy .npz .h5 .mat .xml .txt .bin) into a TableSet.\n"
        "A .hjt is opened through the onboard runtime: float64 values are mapped, not copied, and\n"
        "read-only; queries on it are exactly those of `hjtab query`. `variable` picks the array "
        "of a\n"
        "foreign .npz/.h5/.mat file.");
  m.def("save", &save, py::arg("obj"), py::arg("path"), py::kw_only(),
        py::arg("value_type") = "float64", py::arg("situation") = py::none(),
        py::arg("variable") = "", py::arg("time_parameter") = "", py::arg("mat_version") = "5",
        py::arg("npy_version") = 1, py::arg("fortran_order") = false, py::arg("compression") = 0,
        "Writes a Table or TableSet in the format named by the extension (atomically, as `hjtab "
        "convert`).\n"
        "A table from hjtab.compress keeps its verified payload in .hjt.");
  m.def("add_cloud", &add_cloud, py::arg("table"), py::arg("path"), py::kw_only(), py::arg("model") = "",
        py::arg("horizon"), py::arg("levels"), py::arg("switches") = 0, py::arg("ras_steps") = 0,
        py::arg("max_step") = 0.0, py::arg("time_weight") = 1.0,
        py::arg("control_weights") = std::vector<double>{},
        py::arg("reference") = std::vector<double>{},
        "Writes the table(s) to a .hjt with an attainable-set CLOUD section for the table's own\n"
        "stored model and situations (each situation's current a drift), as `hjtab cloud`, and\n"
        "returns the file loaded (ready for hjtab.Controller). `model` is checked against the\n"
        "stored one, and names the model (its default parameters) for a table without a spec.");
  m.def(
      "format_of",
      [](py::handle p) {
        return formats::format_name(formats::format_from_extension(path_text(p)));
      },
      py::arg("path"), "The format hjtab picks for a file name");
}

}  // namespace hjtab::python
