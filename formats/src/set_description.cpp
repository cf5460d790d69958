// The JSON description of a TableSet shared by the npz, h5 and mat writers, and its validation.
#include "set_description.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "hjtab/error.hpp"
#include "hjtab/formats/text_checks.hpp"

namespace hjtab::formats::detail {

namespace {
Error format_error(const std::string& file, const std::string& what) {
  return Error(ErrorCode::kFormat, file + ": " + what);
}
}  // namespace

std::vector<Axis> axes_from_description_unchecked(const nlohmann::json& d, const std::string& file);

nlohmann::json parse_json_object(const std::string& text, const std::string& file,
                                 const std::string& field) {
  formats::check_json_depth(text, file + ": field '" + field + "'");
  auto j = nlohmann::json::parse(text.empty() ? std::string("{}") : text, nullptr, false);
  if (j.is_discarded() || !j.is_object())
    throw format_error(file,
                       "field '" + field + "' is not a JSON object: '" + text.substr(0, 60) + "'");
  return j;
}

nlohmann::json describe_axes(const std::vector<Axis>& axes) {
  nlohmann::json out = nlohmann::json::array();
  for (const Axis& a : axes)
    out.push_back({{"name", a.name}, {"lo", a.lo}, {"hi", a.hi}, {"n", a.n}, {"periodic", a.periodic}, {"unit", a.unit}});
  return out;
}

nlohmann::json describe_set(const TableSet& set) {
  nlohmann::json d;
  d["hjtab_layout"] = 1;
  d["axes"] = describe_axes(set.grid().axes());
  d["parameter_names"] = set.parameter_names();
  nlohmann::json params = nlohmann::json::array();
  nlohmann::json sm = nlohmann::json::array();
  for (std::size_t k = 0; k < set.size(); ++k) {
    params.push_back(set.parameters(k));
    sm.push_back(parse_json_object(set.table(k).metadata_json, "table set",
                                   "situation " + std::to_string(k) + " metadata"));
  }
  d["parameters"] = params;
  d["situation_metadata"] = sm;
  d["metadata"] = parse_json_object(set.metadata_json, "table set", "metadata");
  d["outside_slope"] = set.outside_slope;
  return d;
}

std::vector<Axis> axes_from_description(const nlohmann::json& d, const std::string& file) {
  try {
    return axes_from_description_unchecked(d, file);
  } catch (const nlohmann::json::exception& e) {
    throw format_error(file, std::string("hjtab description 'axes': ") + e.what());
  }
}

namespace {
// Keys a description may hold: anything else (a typo such as "periodc") would be silently ignored.
constexpr const char* kTopKeys[] = {"hjtab_layout",       "axes",         "parameter_names",
                                    "parameters",         "metadata",     "situation_metadata",
                                    "outside_slope"};
constexpr const char* kAxisKeys[] = {"name", "lo", "hi", "n", "periodic", "unit"};

template <std::size_t N>
void check_keys(const nlohmann::json& o, const char* const (&allowed)[N], const std::string& file,
                const std::string& where) {
  for (const auto& [key, value] : o.items()) {
    bool known = false;
    std::string list;
    for (const char* a : allowed) {
      known = known || key == a;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    if (!known)
      throw format_error(file, "unknown key '" + key + "'" + where + "; allowed: " + list);
  }
}

void check_type(const nlohmann::json& o, const char* key, bool ok, const char* expected,
                const std::string& file, const std::string& field) {
  if (o.contains(key) && !ok)
    throw format_error(file, "field '" + field + key + "' = " + o[key].dump().substr(0, 60) +
                                 ", expected " + expected);
}
}  // namespace

std::vector<Axis> axes_from_description_unchecked(const nlohmann::json& d,
                                                  const std::string& file) {
  if (!d.is_object() || !d.contains("axes") || !d["axes"].is_array())
    throw format_error(file, "hjtab description has no 'axes' array");
  check_keys(d, kTopKeys, file, "");
  check_type(d, "hjtab_layout", d.value("hjtab_layout", nlohmann::json(1)) == 1, "1", file, "");
  check_type(d, "parameter_names", d.value("parameter_names", nlohmann::json()).is_array(),
             "a list of strings", file, "");
  check_type(d, "parameters", d.value("parameters", nlohmann::json()).is_array(),
             "a list of lists of numbers (one per situation)", file, "");
  check_type(d, "situation_metadata", d.value("situation_metadata", nlohmann::json()).is_array(),
             "a list of JSON objects", file, "");
  if (d["axes"].empty() || d["axes"].size() > kMaxDims)
    throw format_error(file, "field 'axes' lists " + std::to_string(d["axes"].size()) +
                                 " axes, expected 1 .. " + std::to_string(kMaxDims));
  std::vector<Axis> axes;
  for (std::size_t k = 0; k < d["axes"].size(); ++k) {
    const auto& a = d["axes"][k];
    const std::string field = "axes[" + std::to_string(k) + "]";
    if (!a.is_object())
      throw format_error(file, "field '" + field + "' is not a JSON object {\"lo\", \"hi\", \"n\"}");
    check_keys(a, kAxisKeys, file, " in " + field);
    for (const char* key : {"lo", "hi", "n"})
      if (!a.contains(key)) throw format_error(file, "field '" + field + "' has no '" + key + "'");
    const std::string f = field + ".";
    check_type(a, "lo", a["lo"].is_number() && std::isfinite(a["lo"].get<double>()),
               "a finite number", file, f);
    check_type(a, "hi", a["hi"].is_number() && std::isfinite(a["hi"].get<double>()),
               "a finite number", file, f);
    check_type(a, "n", a["n"].is_number_unsigned() && a["n"].get<std::uint64_t>() >= 2,
               "a whole number >= 2", file, f);
    check_type(a, "periodic", a.value("periodic", nlohmann::json(false)).is_boolean(),
               "true or false", file, f);
    check_type(a, "name", a.value("name", nlohmann::json("")).is_string(), "a string", file, f);
    check_type(a, "unit", a.value("unit", nlohmann::json("")).is_string(), "a string", file, f);
    Axis axis;
    axis.name = a.value("name", axis_name(k));
    axis.lo = a["lo"].get<double>();
    axis.hi = a["hi"].get<double>();
    axis.n = a["n"].get<std::size_t>();
    axis.periodic = a.value("periodic", false);
    axis.unit = a.value("unit", "");
    try {
      axis.validate();
    } catch (const Error& e) {
      throw format_error(file, "field '" + field + "': " + e.what());
    }
    axes.push_back(axis);
  }
  return axes;
}

TableSet set_from_description(const nlohmann::json& d, std::vector<std::vector<double>> values,
                              const std::string& file) {
  try {
    Grid grid(axes_from_description(d, file));
    std::vector<std::string> names;
    if (d.contains("parameter_names")) names = d["parameter_names"].get<std::vector<std::string>>();
    std::vector<std::vector<double>> params;
    if (d.contains("parameters")) params = d["parameters"].get<std::vector<std::vector<double>>>();
    if (params.size() != values.size())
      throw format_error(file, "field 'parameters' lists " + std::to_string(params.size()) +
                                   " situations, the file holds " + std::to_string(values.size()));
    const auto sm = d.value("situation_metadata", nlohmann::json::array());
    TableSet set(grid, names);
    for (std::size_t k = 0; k < values.size(); ++k) {
      if (values[k].size() != grid.size())
        throw format_error(file, "situation " + std::to_string(k) + " has " +
                                     std::to_string(values[k].size()) + " values, the grid " +
                                     std::to_string(grid.size()) + " nodes");
      const std::string meta = k < sm.size() && sm[k].is_object() ? sm[k].dump() : "{}";
      try {
        set.add(params[k], Table(grid, std::move(values[k]), meta));
      } catch (const Error& e) {
        throw format_error(file, "situation " + std::to_string(k) + ": " + e.what());
      }
    }
    if (d.contains("metadata") && d["metadata"].is_object())
      set.metadata_json = d["metadata"].dump();
    if (d.contains("outside_slope")) {
      // The runtime's rule (GRID outside_slope finite and >= 0), so no converter writes a file
      // the vehicle refuses.
      const auto& s = d["outside_slope"];
      if (!s.is_number() || !std::isfinite(s.get<double>()) || s.get<double>() < 0)
        throw format_error(
            file, "field 'outside_slope' = " + s.dump() + ", expected a finite number >= 0");
      set.outside_slope = s.get<double>();
    }
    if (d.contains("metadata") && !d["metadata"].is_object())
      throw format_error(file, "field 'metadata' is not a JSON object");
    return set;
  } catch (const nlohmann::json::exception& e) {
    throw format_error(file, std::string("hjtab description: ") + e.what());
  } catch (const Error& e) {
    if (std::string(e.what()).rfind(file, 0) == 0) throw;
    throw format_error(file, e.what());
  }
}

std::string axis_name(std::size_t k) { return std::string("x").append(std::to_string(k)); }

std::vector<Axis> index_axes(const std::vector<std::size_t>& shape) {
  std::vector<Axis> axes;
  for (std::size_t k = 0; k < shape.size(); ++k)
    axes.push_back({axis_name(k), 0.0, static_cast<double>(shape[k] - 1), shape[k], false, ""});
  return axes;
}

namespace {
// Visits every multi-index in C order with the flat offsets in both orders.
template <typename F>
void for_each_index(const std::vector<std::size_t>& shape, F&& f) {
  const std::size_t d = shape.size();
  std::size_t total = 1;
  for (auto n : shape) total *= n;
  std::vector<std::size_t> fstride(d, 1);
  for (std::size_t k = 1; k < d; ++k) fstride[k] = fstride[k - 1] * shape[k - 1];
  std::vector<std::size_t> idx(d, 0);
  std::size_t foff = 0;
  for (std::size_t c = 0; c < total; ++c) {
    f(c, foff);
    for (std::size_t k = d; k-- > 0;) {  // increment the last index fastest
      if (++idx[k] < shape[k]) {
        foff += fstride[k];
        break;
      }
      foff -= (shape[k] - 1) * fstride[k];
      idx[k] = 0;
    }
  }
}
}  // namespace

std::vector<double> c_to_fortran(const std::vector<double>& c,
                                 const std::vector<std::size_t>& shape) {
  std::vector<double> f(c.size());
  for_each_index(shape, [&](std::size_t ci, std::size_t fi) { f[fi] = c[ci]; });
  return f;
}

std::vector<double> fortran_to_c(const std::vector<double>& f,
                                 const std::vector<std::size_t>& shape) {
  std::vector<double> c(f.size());
  for_each_index(shape, [&](std::size_t ci, std::size_t fi) { c[ci] = f[fi]; });
  return c;
}

std::vector<unsigned char> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, path.string() + ": cannot open: " + std::strerror(errno));
  std::vector<unsigned char> bytes{std::istreambuf_iterator<char>(in), {}};
  if (in.bad()) throw Error(ErrorCode::kIo, path.string() + ": read failed");
  return bytes;
}

TableSet single_table_set(Grid grid, std::vector<double> values, const std::string& file) {
  TableSet set(grid, {});
  try {
    set.add({}, Table(grid, std::move(values)));
  } catch (const Error& e) {
    throw format_error(file, e.what());
  }
  return set;
}

}  // namespace hjtab::formats::detail
