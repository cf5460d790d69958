// hjtab.load / hjtab.save for every format `hjtab convert` handles; a compressed set is written
// to .hjt with its verified payloads, as `hjtab compress` writes it.
#include <pybind11/stl.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "bindings.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/convert.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::python {

namespace {

std::string path_text(py::handle p) { return py::str(py::module_::import("os").attr("fspath")(p)).cast<std::string>(); }

bool any_encoded(const Store& s, std::size_t only) {
  for (std::size_t k = 0; k < s.size(); ++k)
    if ((only == static_cast<std::size_t>(-1) || k == only) && s.encoded[k]) return true;
  return false;
}

// Sections of the set with each compressed situation's payload in place of its raw values.
void write_compressed_hjt(const std::string& path, const Store& s, std::size_t only, const std::string& command) {
  const TableSet set = s.materialize(only);
  auto sections = formats::table_set_sections(set, {formats::ValueType::kFloat64, command});
  nlohmann::json info = nlohmann::json::array();
  for (auto& sec : sections) {
    if (sec.type != HJT_SECTION_VALUES) continue;
    const std::size_t k = only == static_cast<std::size_t>(-1) ? sec.situation : only;
    const auto& e = s.encoded[k];
    if (!e) continue;
    info.push_back({{"situation", sec.situation}, {"codec", compress::codec_name(e->codec)},
                    {"tolerance", e->tolerance}, {"measured_max_error", e->max_error},
                    {"bytes", e->payload.size()}, {"raw_bytes", sec.payload.size()},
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
  formats::write_container(path, sections);
  try {
    formats::open_hjt(path);  // every checksum and codec header, as the vehicle will see them
  } catch (const Error&) {
    std::filesystem::remove(path);
    throw;
  }
}

void save(py::handle obj, py::handle path_obj, const std::string& value_type, std::optional<std::size_t> situation,
          const std::string& variable, const std::string& time_parameter, const std::string& mat_version,
          int npy_version, bool fortran_order, int compression) {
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
                                                   " out of range, the set has " + std::to_string(t.store->size()) +
                                                   " situations");
    only = *situation;
  }
  py::gil_scoped_release release;
  if (formats::format_from_extension(path) == formats::FileFormat::kHjt && any_encoded(*t.store, only)) {
    if (o.value_type != formats::ValueType::kFloat64)
      throw Error(ErrorCode::kInvalidArgument, path + ": a compressed table keeps its codec; value_type must be float64");
    write_compressed_hjt(path, *t.store, only, o.command);
    return;
  }
  formats::write_table_set(path, t.store->materialize(only), o);
}

PySet load(py::handle path_obj, const std::string& variable) {
  const std::string path = path_text(path_obj);
  py::gil_scoped_release release;
  if (formats::format_from_extension(path) == formats::FileFormat::kHjt) return PySet{load_hjt_store(path)};
  formats::ConvertOptions o;
  o.variable = variable;
  return PySet{store_of(formats::read_table_set(path, o), path)};
}

}  // namespace

void register_formats(py::module_& m) {
  m.def("load", &load, py::arg("path"), py::arg("variable") = "",
        "Reads any format by extension (.hjt .npy .npz .h5 .mat .xml .txt .bin) into a TableSet.\n"
        "A .hjt is opened through the onboard runtime: float64 values are mapped, not copied, and\n"
        "read-only; queries on it are exactly those of `hjtab query`. `variable` picks the array of a\n"
        "foreign .npz/.h5/.mat file.");
  m.def("save", &save, py::arg("obj"), py::arg("path"), py::kw_only(), py::arg("value_type") = "float64",
        py::arg("situation") = py::none(), py::arg("variable") = "", py::arg("time_parameter") = "",
        py::arg("mat_version") = "5", py::arg("npy_version") = 1, py::arg("fortran_order") = false,
        py::arg("compression") = 0,
        "Writes a Table or TableSet in the format named by the extension (atomically, as `hjtab convert`).\n"
        "A table from hjtab.compress keeps its verified payload in .hjt.");
  m.def("format_of", [](py::handle p) { return formats::format_name(formats::format_from_extension(path_text(p))); },
        py::arg("path"), "The format hjtab picks for a file name");
}

}  // namespace hjtab::python
