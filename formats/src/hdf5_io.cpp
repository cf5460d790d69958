// HDF5 files <-> TableSet through the C API, errors turned into hjtab::Error naming the object.
#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <optional>

#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hdf5.hpp"
#include "hjtab/formats/memory_budget.hpp"
#include "set_description.hpp"

namespace hjtab::formats {

namespace {

// Owns an hid_t and closes it with the matching H5*close.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  // Closes now and returns the result (a file's close writes its metadata and can fail).
  herr_t close_now() {
    const herr_t r = id_ >= 0 ? close_(id_) : 0;
    id_ = -1;
    return r;
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

struct Ctx {
  std::string file;
  [[noreturn]] void fail(const std::string& what, ErrorCode code = ErrorCode::kFormat) const {
    throw Error(code, file + ": " + what);
  }
  hid_t check(hid_t id, const std::string& what) const {
    if (id < 0) fail(what);
    return id;
  }
  void check(herr_t r, const std::string& what) const {
    if (r < 0) fail(what);
  }
};

void silence_hdf5() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

void write_attr_doubles(const Ctx& c, hid_t obj, const char* name, const std::vector<double>& v) {
  const hsize_t dims[1] = {std::max<hsize_t>(v.size(), 0)};
  Handle space(
      c.check(v.empty() ? H5Screate(H5S_NULL) : H5Screate_simple(1, dims, nullptr), "dataspace"),
      H5Sclose);
  Handle a(c.check(H5Acreate2(obj, name, H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   std::string("attribute ") + name),
           H5Aclose);
  if (!v.empty())
    c.check(H5Awrite(a.get(), H5T_NATIVE_DOUBLE, v.data()),
            std::string("writing attribute ") + name);
}

void write_attr_ints(const Ctx& c, hid_t obj, const char* name, const std::vector<long long>& v) {
  const hsize_t dims[1] = {v.size()};
  Handle space(c.check(H5Screate_simple(1, dims, nullptr), "dataspace"), H5Sclose);
  Handle a(c.check(H5Acreate2(obj, name, H5T_STD_I64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   std::string("attribute ") + name),
           H5Aclose);
  c.check(H5Awrite(a.get(), H5T_NATIVE_LLONG, v.data()), std::string("writing attribute ") + name);
}

void write_attr_string(const Ctx& c, hid_t obj, const char* name, const std::string& s) {
  Handle type(c.check(H5Tcopy(H5T_C_S1), "string type"), H5Tclose);
  c.check(H5Tset_size(type.get(), std::max<std::size_t>(s.size(), 1)), "string size");
  c.check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "string charset");
  Handle space(c.check(H5Screate(H5S_SCALAR), "dataspace"), H5Sclose);
  Handle a(c.check(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   std::string("attribute ") + name),
           H5Aclose);
  std::string buf = s.empty() ? std::string(1, '\0') : s;
  c.check(H5Awrite(a.get(), type.get(), buf.data()), std::string("writing attribute ") + name);
}

bool has_attr(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

std::string read_attr_string(const Ctx& c, hid_t obj, const char* name) {
  Handle a(c.check(H5Aopen(obj, name, H5P_DEFAULT),
                   std::string("attribute '") + name + "' cannot be opened"),
           H5Aclose);
  Handle type(c.check(H5Aget_type(a.get()), "attribute type"), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING)
    c.fail(std::string("attribute '") + name + "' is not a string");
  Handle space(c.check(H5Aget_space(a.get()), "attribute space"), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) != 1)
    c.fail(std::string("attribute '") + name + "' is not a scalar string");
  if (H5Tis_variable_str(type.get()) > 0) {
    Handle mem(H5Tcopy(type.get()), H5Tclose);
    char* p = nullptr;
    c.check(H5Aread(a.get(), mem.get(), &p), std::string("reading attribute ") + name);
    std::string out = p ? p : "";
    H5free_memory(p);
    return out;
  }
  const std::size_t size = H5Tget_size(type.get());
  if (size == 0 || size > (1u << 26))
    c.fail(std::string("attribute '") + name + "' has an implausible size");
  std::string buf(size, '\0');
  Handle mem(H5Tcopy(type.get()), H5Tclose);  // same size and charset: no conversion
  c.check(H5Aread(a.get(), mem.get(), buf.data()), std::string("reading attribute ") + name);
  buf.resize(strnlen(buf.data(), size));
  return buf;
}

// A number type libhdf5 converts safely: IEEE float32/64 or a whole-byte integer. A hostile
// float layout (odd precision or bit offsets) smashed the stack in H5T__bit_get_d (fuzz_h5).
bool plain_number_type(hid_t type) {
  switch (H5Tget_class(type)) {
    case H5T_FLOAT:
      return H5Tequal(type, H5T_IEEE_F64LE) > 0 || H5Tequal(type, H5T_IEEE_F64BE) > 0 ||
             H5Tequal(type, H5T_IEEE_F32LE) > 0 || H5Tequal(type, H5T_IEEE_F32BE) > 0;
    case H5T_INTEGER: {
      const std::size_t size = H5Tget_size(type);
      return (size == 1 || size == 2 || size == 4 || size == 8) &&
             H5Tget_precision(type) == 8 * size && H5Tget_offset(type) == 0;
    }
    default:
      return false;
  }
}

std::vector<double> read_attr_doubles(const Ctx& c, hid_t obj, const char* name) {
  Handle a(c.check(H5Aopen(obj, name, H5P_DEFAULT),
                   std::string("attribute '") + name + "' cannot be opened"),
           H5Aclose);
  Handle space(c.check(H5Aget_space(a.get()), "attribute space"), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0 || n > 1 << 20) c.fail(std::string("attribute '") + name + "' has an implausible size");
  Handle type(c.check(H5Aget_type(a.get()), "attribute type"), H5Tclose);
  if (!plain_number_type(type.get()))
    c.fail(std::string("attribute '") + name + "' is not an IEEE float or whole-byte integer");
  std::vector<double> v(static_cast<std::size_t>(n));
  if (n > 0)
    c.check(H5Aread(a.get(), H5T_NATIVE_DOUBLE, v.data()),
            std::string("attribute '") + name + "' is not numeric");
  return v;
}

// Reads a float dataset as doubles in C order; checks class, rank and size.
std::vector<double> read_dataset(const Ctx& c, hid_t file, const std::string& name,
                                 std::vector<std::size_t>& shape, std::uint64_t max_memory) {
  Handle d(
      c.check(H5Dopen2(file, name.c_str(), H5P_DEFAULT), "dataset '" + name + "' cannot be opened"),
      H5Dclose);
  Handle type(c.check(H5Dget_type(d.get()), "dataset type"), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_FLOAT) c.fail("dataset '" + name + "' is not floating point");
  if (!plain_number_type(type.get()))
    c.fail("dataset '" + name + "' is not IEEE float32 or float64");
  Handle space(c.check(H5Dget_space(d.get()), "dataset space"), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 1 || rank > static_cast<int>(kMaxDims))
    c.fail("dataset '" + name + "' has rank " + std::to_string(rank) + ", expected 1 .. 8");
  hsize_t dims[kMaxDims];
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  shape.assign(dims, dims + rank);
  std::size_t n = 1;
  for (auto s : shape) {
    if (s < 2)
      c.fail("dataset '" + name + "' has an axis of " + std::to_string(s) +
             " nodes, expected >= 2");
    if (n > (std::size_t{1} << 40) / s) c.fail("dataset '" + name + "' is too large");
    n *= s;
  }
  std::string dims_text;
  for (auto s : shape) dims_text += (dims_text.empty() ? "" : " x ") + std::to_string(s);
  check_memory(c.file, "dataset '" + name + "' (" + dims_text + " values)",
               static_cast<double>(n) * sizeof(double) * kConvertCopies, max_memory);
  {  // a chunked layout whose rank or chunk size disagrees with the dataset made libhdf5 itself
     // inflate gigabytes from a 15 KB file (fuzz_h5): checked before H5Dread
    Handle dcpl(c.check(H5Dget_create_plist(d.get()), "dataset '" + name + "' properties"),
                H5Pclose);
    // a compact dataset holding fewer bytes than its extent made H5Dread copy from a null
    // buffer (SEGV in H5D__contig_read, fuzz_h5): its storage must be the whole array
    if (H5Pget_layout(dcpl.get()) == H5D_COMPACT &&
        H5Dget_storage_size(d.get()) != static_cast<hsize_t>(n) * H5Tget_size(type.get()))
      c.fail("dataset '" + name + "' is compact with " +
             std::to_string(H5Dget_storage_size(d.get())) + " bytes of data for " +
             std::to_string(n) + " values");
    if (H5Pget_layout(dcpl.get()) == H5D_CHUNKED) {
      hsize_t chunk[32];
      const int crank = H5Pget_chunk(dcpl.get(), 32, chunk);
      if (crank != rank)
        c.fail("dataset '" + name + "' has chunks of rank " + std::to_string(crank) +
               ", its data rank " + std::to_string(rank));
      double bytes = sizeof(double);
      for (int k = 0; k < crank; ++k) {
        // a chunk wider than the data read past libhdf5's own buffers in H5Dread (fuzz_h5);
        // no writer makes one for a fixed-size dataset
        if (chunk[k] > dims[k])
          c.fail("dataset '" + name + "' has chunks of " + std::to_string(chunk[k]) +
                 " along axis " + std::to_string(k) + ", wider than its " +
                 std::to_string(dims[k]) + " nodes");
        bytes *= static_cast<double>(chunk[k]);
      }
      check_memory(c.file, "dataset '" + name + "' chunk", bytes, max_memory);
    }
  }
  std::vector<double> v(n);
  c.check(H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
          "reading dataset '" + name + "' failed");
  return v;
}

herr_t collect_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->push_back(name);
  return 0;
}

}  // namespace

void write_h5(const std::filesystem::path& path, const TableSet& set, const H5WriteOptions& o) {
  if (set.size() == 0) throw Error(ErrorCode::kInvalidArgument, "cannot write an empty table set");
  silence_hdf5();
  AtomicFile out(path);
  const Ctx c{path.string()};
  const Grid& g = set.grid();
  {
    Handle f(H5Fcreate(out.temporary_path().c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
             H5Fclose);
    if (!f.ok()) c.fail("HDF5 cannot create the file", ErrorCode::kIo);
    std::vector<hsize_t> dims(g.ndim()), chunk(g.ndim());
    hsize_t chunk_nodes = 1;
    for (std::size_t k = g.ndim(); k-- > 0;) {  // chunks of about 2^16 nodes, last axes whole
      dims[k] = g.axis(k).n;
      chunk[k] = std::max<hsize_t>(1, std::min<hsize_t>(dims[k], (1u << 16) / chunk_nodes));
      chunk_nodes *= chunk[k];
    }
    Handle space(
        c.check(H5Screate_simple(static_cast<int>(g.ndim()), dims.data(), nullptr), "dataspace"),
        H5Sclose);
    Handle dcpl(c.check(H5Pcreate(H5P_DATASET_CREATE), "property list"), H5Pclose);
    c.check(H5Pset_chunk(dcpl.get(), static_cast<int>(g.ndim()), chunk.data()), "chunking");
    if (o.deflate_level > 0) {
      c.check(H5Pset_shuffle(dcpl.get()), "shuffle filter");
      c.check(H5Pset_deflate(dcpl.get(), static_cast<unsigned>(std::min(o.deflate_level, 9))),
              "deflate filter");
    }
    const hid_t file_type = o.value_type == ValueType::kFloat64 ? H5T_IEEE_F64LE : H5T_IEEE_F32LE;
    for (std::size_t k = 0; k < set.size(); ++k) {
      const std::string name = "situation_" + std::to_string(k);
      Handle d(c.check(H5Dcreate2(f.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                  dcpl.get(), H5P_DEFAULT),
                       "creating " + name),
               H5Dclose);
      c.check(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                       set.table(k).values.data()),
              "writing " + name);
      write_attr_doubles(c, d.get(), "parameters", set.parameters(k));
      write_attr_string(c, d.get(), "metadata", set.table(k).metadata_json);
    }
    std::vector<double> lo, hi;
    std::vector<long long> n, periodic;
    for (std::size_t k = 0; k < g.ndim(); ++k) {
      const Axis& a = g.axis(k);
      const auto x = a.coordinates();
      const hsize_t cd[1] = {a.n};
      Handle cs(c.check(H5Screate_simple(1, cd, nullptr), "dataspace"), H5Sclose);
      const std::string name = "coord_" + std::to_string(k);
      Handle d(c.check(H5Dcreate2(f.get(), name.c_str(), H5T_IEEE_F64LE, cs.get(), H5P_DEFAULT,
                                  H5P_DEFAULT, H5P_DEFAULT),
                       "creating " + name),
               H5Dclose);
      c.check(H5Dwrite(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data()),
              "writing " + name);
      write_attr_string(c, d.get(), "name", a.name);
      write_attr_string(c, d.get(), "unit", a.unit);
      lo.push_back(a.lo);
      hi.push_back(x.back());  // the last node, as helperOC's grid_max
      n.push_back(static_cast<long long>(a.n));
      periodic.push_back(a.periodic ? 1 : 0);
    }
    write_attr_doubles(c, f.get(), "grid_min", lo);
    write_attr_doubles(c, f.get(), "grid_max", hi);
    write_attr_ints(c, f.get(), "grid_n", n);
    write_attr_ints(c, f.get(), "grid_periodic", periodic);
    write_attr_string(c, f.get(), "parameter_names", nlohmann::json(set.parameter_names()).dump());
    write_attr_string(c, f.get(), "metadata", set.metadata_json);
    write_attr_string(c, f.get(), "hjtab", detail::describe_set(set).dump());
    if (H5Fflush(f.get(), H5F_SCOPE_GLOBAL) < 0) c.fail("flush failed", ErrorCode::kIo);
    if (f.close_now() < 0) c.fail("closing the file failed (disk full?)", ErrorCode::kIo);
  }
  out.commit();
}

TableSet read_h5(const std::filesystem::path& path, const std::string& variable,
                 std::uint64_t max_memory, const ForeignGrid& grid) {
  silence_hdf5();
  const Ctx c{path.string()};
  if (!std::filesystem::exists(path)) c.fail("no such file", ErrorCode::kIo);
  if (H5Fis_hdf5(path.c_str()) <= 0) c.fail("not an HDF5 file (signature missing)");
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.ok()) c.fail("HDF5 cannot open the file (truncated or corrupt)");
  std::vector<std::string> names;
  if (H5Literate(f.get(), H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names) < 0)
    c.fail("cannot list the root group");

  std::vector<std::string> value_names;
  const bool ours = variable.empty() && has_attr(f.get(), "hjtab");
  if (!variable.empty()) {
    value_names.push_back(variable);
  } else if (ours) {
    for (std::size_t k = 0;
         std::find(names.begin(), names.end(), "situation_" + std::to_string(k)) != names.end();
         ++k)
      value_names.push_back("situation_" + std::to_string(k));
  } else if (names.size() == 1) {
    value_names.push_back(names[0]);
  } else {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    c.fail("no 'hjtab' attribute; pick one dataset of [" + list + "] with --var");
  }
  if (value_names.empty()) c.fail("no situation_<k> datasets");
  std::vector<std::vector<double>> values;
  std::vector<std::size_t> shape;
  for (const auto& n : value_names) {
    std::vector<std::size_t> s;
    values.push_back(read_dataset(c, f.get(), n, s, max_memory));
    if (!shape.empty() && s != shape)
      c.fail("dataset '" + n + "' has a different shape than '" + value_names[0] + "'");
    shape = s;
  }
  if (has_attr(f.get(), "grid_n")) {  // a stated node count must be the data's
    const auto n = read_attr_doubles(c, f.get(), "grid_n");
    const std::vector<double> want(shape.begin(), shape.end());
    if (n != want) {
      auto list = [](const std::vector<double>& v) {
        std::string s;
        for (double x : v) {  // any double: a hostile grid_n is no integer (UB as long long)
          char b[32];
          std::snprintf(b, sizeof b, "%.17g", x);
          s += (s.empty() ? "" : ", ") + std::string(b);
        }
        return "[" + s + "]";
      };
      c.fail("attribute grid_n = " + list(n) + " contradicts the shape " + list(want) +
             " of dataset '" + value_names[0] + "'");
    }
  }
  if (ours) {
    detail::refuse_grid_option(grid, c.file);
    const auto d =
        detail::parse_json_object(read_attr_string(c, f.get(), "hjtab"), c.file, "hjtab");
    if (Grid(detail::axes_from_description(d, c.file)).shape() != shape)
      c.fail("attribute 'hjtab' axes do not match dataset 'situation_0'");
    return detail::set_from_description(d, std::move(values), c.file);
  }
  std::optional<std::vector<detail::NativeAxis>> native;
  const bool has_min = has_attr(f.get(), "grid_min"), has_max = has_attr(f.get(), "grid_max");
  if (has_min != has_max) c.fail("has only one of the attributes grid_min and grid_max; store both");
  if (has_min) {
    const auto lo = read_attr_doubles(c, f.get(), "grid_min"),
               hi = read_attr_doubles(c, f.get(), "grid_max");
    std::vector<double> per(shape.size(), 0.0);
    if (has_attr(f.get(), "grid_periodic")) per = read_attr_doubles(c, f.get(), "grid_periodic");
    if (lo.size() != shape.size() || hi.size() != shape.size() || per.size() != shape.size())
      c.fail("attributes grid_min/grid_max/grid_periodic do not have one entry per axis of '" +
             value_names[0] + "'");
    native.emplace();
    for (std::size_t k = 0; k < shape.size(); ++k)
      native->push_back({detail::axis_name(k), lo[k], hi[k], shape[k], per[k] != 0});
  }
  const auto g =
      detail::foreign_axes(path, shape, native, "attributes grid_min/grid_max", grid);
  return detail::foreign_set(g, std::move(values), c.file);
}

}  // namespace hjtab::formats
