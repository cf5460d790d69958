// .npy and .npz files <-> TableSet: one array per situation, the grid as arrays or a sidecar.
#include <zip.h>

#include <cstdio>
#include <map>
#include <memory>
#include <optional>

#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/memory_budget.hpp"
#include "hjtab/formats/npy.hpp"
#include "set_description.hpp"

namespace hjtab::formats {

namespace {

Error format_error(const std::filesystem::path& p, const std::string& what) {
  return Error(ErrorCode::kFormat, p.string() + ": " + what);
}

std::filesystem::path sidecar_path(const std::filesystem::path& p) {
  auto s = p;
  s += ".json";
  return s;
}

std::vector<std::size_t> check_value_array(const NpyArray& a, const std::string& name) {
  if (a.kind != 'f')
    throw Error(ErrorCode::kFormat, name + ": values must be float32 or float64, found kind '" +
                                        std::string(1, a.kind) + "'");
  if (a.shape.empty() || a.shape.size() > kMaxDims)
    throw Error(ErrorCode::kFormat, name + ": values have " + std::to_string(a.shape.size()) +
                                        " dimensions, expected 1 .. 8");
  for (auto n : a.shape)
    if (n < 2)
      throw Error(ErrorCode::kFormat,
                  name + ": 'shape' has an axis of " + std::to_string(n) + " nodes, expected >= 2");
  return a.shape;
}

std::string list(const std::vector<double>& v);

// A stated node count must be the data's, not be silently overridden by it.
void check_grid_n(const std::map<std::string, NpyArray>& arrays,
                  const std::vector<std::size_t>& shape, const std::filesystem::path& path) {
  if (!arrays.count("grid_n")) return;
  const auto n = arrays.at("grid_n").to_doubles();
  const std::vector<double> want(shape.begin(), shape.end());
  if (n != want)
    throw format_error(path,
                       "grid_n = " + list(n) + " contradicts the values' shape " + list(want));
}

// The grid a foreign npz carries as grid_min/grid_max/grid_n[/grid_periodic] (grid_max the last
// node, as helperOC), or none.
std::optional<std::vector<detail::NativeAxis>> grid_from_arrays(
    const std::map<std::string, NpyArray>& arrays, const std::vector<std::size_t>& shape,
    const std::filesystem::path& path) {
  if (!arrays.count("grid_min") && !arrays.count("grid_max")) return std::nullopt;
  if (!arrays.count("grid_min") || !arrays.count("grid_max"))
    throw format_error(path, "has only one of grid_min and grid_max; store both");
  const auto lo = arrays.at("grid_min").to_doubles(), hi = arrays.at("grid_max").to_doubles();
  std::vector<double> periodic(shape.size(), 0.0);
  if (arrays.count("grid_periodic")) periodic = arrays.at("grid_periodic").to_doubles();
  if (lo.size() != shape.size() || hi.size() != shape.size() || periodic.size() != shape.size())
    throw format_error(path, "grid_min/grid_max/grid_periodic have " + std::to_string(lo.size()) +
                                 "/" + std::to_string(hi.size()) + "/" +
                                 std::to_string(periodic.size()) + " entries, the values " +
                                 std::to_string(shape.size()) + " axes");
  std::vector<detail::NativeAxis> axes;
  for (std::size_t k = 0; k < shape.size(); ++k)
    axes.push_back({detail::axis_name(k), lo[k], hi[k], shape[k], periodic[k] != 0});
  return axes;
}

// "[a, b, c]" of whole numbers as they were stored.
std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v[k]);
    s += (k ? ", " : "") + std::string(buf);
  }
  return s + "]";
}

// Members of an npz we wrote (or one foreign value array and its grid): anything else would be
// silently dropped, so it is refused by name.
void check_members(const std::map<std::string, NpyArray>& arrays,
                   const std::vector<std::string>& value_names, std::size_t ndim,
                   const std::filesystem::path& path) {
  for (const auto& [name, a] : arrays) {
    bool known = name == "grid_min" || name == "grid_max" || name == "grid_n" ||
                 name == "grid_periodic" || name == "parameters" || name == "hjtab";
    for (std::size_t k = 0; !known && k < ndim; ++k) known = name == "coord_" + std::to_string(k);
    for (const auto& v : value_names) known = known || name == v;
    if (!known)
      throw format_error(path, "member '" + name +
                                   ".npy' is neither a value array nor grid data and would be "
                                   "dropped; remove it, or read one array with --var");
  }
}

struct ZipCloser {
  void operator()(zip_t* z) const { zip_discard(z); }
};

}  // namespace

void write_npy(const std::filesystem::path& path, const TableSet& set, const NpyWriteOptions& o) {
  if (set.size() != 1)
    throw Error(ErrorCode::kInvalidArgument,
                path.string() + ": a .npy file holds one situation, this set has " +
                    std::to_string(set.size()) +
                    " (use .npz, .h5 or .mat, or pick one with --situation)");
  const auto bytes =
      encode_npy(set.table(0).values, set.grid().shape(), o.value_type, o.version, o.fortran_order);
  AtomicFile out(path);
  out.write(bytes);
  if (o.sidecar) {
    const std::string text = detail::describe_set(set).dump(1) + "\n";
    AtomicFile side(sidecar_path(path));
    side.write({reinterpret_cast<const unsigned char*>(text.data()), text.size()});
    side.commit();
  }
  out.commit();
}

TableSet read_npy(const std::filesystem::path& path, std::uint64_t max_memory,
                  const ForeignGrid& grid) {
  std::error_code ec;
  const auto file_size = std::filesystem::file_size(path, ec);
  if (!ec)  // the bytes, then float64 copies of at most as many values
    check_memory(path.string(), "reading " + std::to_string(file_size) + " bytes of values",
                 static_cast<double>(file_size) * (1.0 + kConvertCopies), max_memory);
  const auto bytes = detail::read_file(path);
  const NpyArray a = parse_npy(bytes, path.string());
  const auto shape = check_value_array(a, path.string());
  std::vector<std::vector<double>> values;
  values.push_back(a.to_doubles());
  // A .npy holds no grid: the sidecar beside it (which write_npy writes) or --grid states it.
  const auto g = detail::foreign_axes(path, shape, std::nullopt, "", grid);
  return detail::foreign_set(g, std::move(values), path.string());
}

void write_npz(const std::filesystem::path& path, const TableSet& set, const NpyWriteOptions& o) {
  if (set.size() == 0) throw Error(ErrorCode::kInvalidArgument, "cannot write an empty table set");
  const Grid& g = set.grid();
  std::vector<std::pair<std::string, std::vector<unsigned char>>> entries;
  for (std::size_t k = 0; k < set.size(); ++k)
    entries.emplace_back("value_" + std::to_string(k),
                         encode_npy(set.table(k).values, g.shape(), o.value_type, o.version));
  std::vector<double> lo, hi;
  std::vector<long long> n;
  std::vector<bool> periodic;
  for (std::size_t k = 0; k < g.ndim(); ++k) {
    const Axis& a = g.axis(k);
    entries.emplace_back("coord_" + std::to_string(k),
                         encode_npy(a.coordinates(), {a.n}, ValueType::kFloat64));
    lo.push_back(a.lo);
    hi.push_back(a.coordinates().back());  // the last node, as helperOC's grid_max
    n.push_back(static_cast<long long>(a.n));
    periodic.push_back(a.periodic);
  }
  entries.emplace_back("grid_min", encode_npy(lo, {lo.size()}, ValueType::kFloat64));
  entries.emplace_back("grid_max", encode_npy(hi, {hi.size()}, ValueType::kFloat64));
  entries.emplace_back("grid_n", encode_npy_int64(n, {n.size()}));
  entries.emplace_back("grid_periodic", encode_npy_bool(periodic));
  std::vector<double> params;
  for (std::size_t k = 0; k < set.size(); ++k)
    params.insert(params.end(), set.parameters(k).begin(), set.parameters(k).end());
  entries.emplace_back("parameters", encode_npy(params, {set.size(), set.parameter_names().size()},
                                                ValueType::kFloat64));
  entries.emplace_back("hjtab", encode_npy_bytes(detail::describe_set(set).dump()));

  AtomicFile out(path);
  int err = 0;
  std::unique_ptr<zip_t, ZipCloser> z(
      zip_open(out.temporary_path().c_str(), ZIP_CREATE | ZIP_TRUNCATE, &err));
  if (!z)
    throw Error(ErrorCode::kIo, path.string() + ": libzip cannot create the archive (error " +
                                    std::to_string(err) + ")");
  for (const auto& [name, bytes] : entries) {
    zip_source_t* src = zip_source_buffer(z.get(), bytes.data(), bytes.size(), 0);
    const zip_int64_t idx =
        src ? zip_file_add(z.get(), (name + ".npy").c_str(), src, ZIP_FL_OVERWRITE) : -1;
    if (idx < 0) {
      if (src) zip_source_free(src);
      throw Error(ErrorCode::kIo, path.string() + ": libzip: " + zip_strerror(z.get()));
    }
    zip_set_file_compression(z.get(), static_cast<zip_uint64_t>(idx),
                             o.compress ? ZIP_CM_DEFLATE : ZIP_CM_STORE, 0);
  }
  if (zip_close(z.get()) != 0)
    throw Error(ErrorCode::kIo, path.string() + ": libzip: " + zip_strerror(z.get()));
  z.release();
  out.commit();
}

TableSet read_npz(const std::filesystem::path& path, const std::string& variable,
                  std::uint64_t max_memory, const ForeignGrid& grid) {
  if (!std::filesystem::exists(path)) throw Error(ErrorCode::kIo, path.string() + ": no such file");
  int err = 0;
  std::unique_ptr<zip_t, ZipCloser> z(zip_open(path.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &err));
  if (!z) {
    zip_error_t ze;
    zip_error_init_with_code(&ze, err);
    const std::string msg = zip_error_strerror(&ze);
    zip_error_fini(&ze);
    throw format_error(path, "not a readable .npz (zip) archive: " + msg);
  }
  std::map<std::string, NpyArray> arrays;
  const zip_int64_t count = zip_get_num_entries(z.get(), 0);
  for (zip_int64_t i = 0; i < count; ++i) {
    zip_stat_t st;
    if (zip_stat_index(z.get(), static_cast<zip_uint64_t>(i), 0, &st) != 0 ||
        !(st.valid & ZIP_STAT_SIZE) || !st.name)
      throw format_error(
          path, "zip entry " + std::to_string(i) + " cannot be read: " + zip_strerror(z.get()));
    std::string name = st.name;
    if (name.size() < 4 || name.substr(name.size() - 4) != ".npy") {
      if (variable.empty())
        throw format_error(path, "member '" + name +
                                     "' is not an .npy array and would be dropped; remove it, or "
                                     "read one array with --var");
      continue;
    }
    if (st.size > (std::uint64_t{1} << 36))
      throw format_error(path, "entry '" + name + "' is larger than 64 GiB");
    // The zip states the uncompressed size: a small archive may declare a huge array.
    check_memory(path.string(),
                 "entry '" + name + "' (" + std::to_string(st.size) + " bytes uncompressed)",
                 static_cast<double>(st.size) * (1.0 + kConvertCopies), max_memory);
    std::vector<unsigned char> bytes(static_cast<std::size_t>(st.size));
    zip_file_t* f = zip_fopen_index(z.get(), static_cast<zip_uint64_t>(i), 0);
    const zip_int64_t got = f ? zip_fread(f, bytes.data(), bytes.size()) : -1;
    if (f) zip_fclose(f);
    if (got < 0 || static_cast<std::uint64_t>(got) != st.size)
      throw format_error(path,
                         "entry '" + name + "' is truncated or corrupt: " + zip_strerror(z.get()));
    name.resize(name.size() - 4);
    arrays.emplace(name, parse_npy(bytes, path.string() + ":" + name));
  }
  if (arrays.empty()) throw format_error(path, "archive holds no .npy arrays");

  std::vector<std::string> value_names;
  if (!variable.empty()) {
    if (!arrays.count(variable)) throw format_error(path, "no array named '" + variable + "'");
    value_names.push_back(variable);
  } else {
    for (std::size_t k = 0; arrays.count("value_" + std::to_string(k)); ++k)
      value_names.push_back("value_" + std::to_string(k));
    if (value_names.empty()) {  // a foreign npz: the one array that is not grid or parameters
      std::vector<std::string> candidates;
      for (const auto& [n, a] : arrays)
        if (n.rfind("grid_", 0) != 0 && n.rfind("coord_", 0) != 0 && n != "parameters" &&
            n != "hjtab")
          candidates.push_back(n);
      if (candidates.size() == 1) value_names.push_back(candidates[0]);
    }
    if (value_names.empty()) {
      std::string names;
      for (const auto& [n, a] : arrays) names += (names.empty() ? "" : ", ") + n;
      throw format_error(path, "no value_<k> arrays; pick one of " + names + " with --var");
    }
  }
  std::vector<std::vector<double>> values;
  std::vector<std::size_t> shape;
  for (const auto& n : value_names) {
    const auto s = check_value_array(arrays.at(n), path.string() + ":" + n);
    if (!shape.empty() && s != shape)
      throw format_error(path,
                         "array '" + n + "' has a different shape than '" + value_names[0] + "'");
    shape = s;
    values.push_back(arrays.at(n).to_doubles());
  }
  if (variable.empty()) check_members(arrays, value_names, shape.size(), path);
  check_grid_n(arrays, shape, path);
  if (variable.empty() && arrays.count("hjtab")) {
    detail::refuse_grid_option(grid, path.string());
    const auto d = detail::parse_json_object(arrays.at("hjtab").to_text(), path.string(), "hjtab");
    if (Grid(detail::axes_from_description(d, path.string())).shape() != shape)
      throw format_error(path, "field 'hjtab' axes do not match the shape of value_0");
    return detail::set_from_description(d, std::move(values), path.string());
  }
  const auto g = detail::foreign_axes(path, shape, grid_from_arrays(arrays, shape, path),
                                      "arrays grid_min/grid_max", grid);
  return detail::foreign_set(g, std::move(values), path.string());
}

}  // namespace hjtab::formats
