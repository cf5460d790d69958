// MATLAB .mat files through matio in helperOC's layout; every variable read is shape-checked.
#include <hdf5.h>
#include <matio.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>

#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/mat.hpp"
#include "hjtab/formats/memory_budget.hpp"
#include "set_description.hpp"

namespace hjtab::formats {

namespace {

struct VarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using Var = std::unique_ptr<matvar_t, VarFree>;
struct MatClose {
  void operator()(mat_t* m) const { Mat_Close(m); }
};

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw Error(ErrorCode::kFormat, file + ": " + what);
}

matvar_t* column(const char* name, const std::vector<double>& v) {
  std::size_t dims[2] = {v.size(), 1};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(v.data()), 0);
}

matvar_t* text(const char* name, const std::string& s) {
  std::size_t dims[2] = {1, s.size()};
  return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(s.data()), 0);
}

matvar_t* cell(const char* name, std::vector<matvar_t*> items) {
  std::size_t dims[2] = {items.size(), 1};
  return Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, items.data(), 0);
}

std::size_t numel(const matvar_t* v) {
  std::size_t n = 1;
  for (int k = 0; k < v->rank; ++k) n *= v->dims[k];
  return n;
}

// A real numeric variable as doubles (column-major order as stored).
std::vector<double> numbers(const matvar_t* v, const std::string& file, const std::string& field) {
  if (!v) fail(file, "variable '" + field + "' is missing");
  if (v->isComplex) fail(file, "variable '" + field + "' is complex, expected real");
  const std::size_t n = numel(v);
  std::size_t size = 0;
  switch (v->class_type) {
    case MAT_C_DOUBLE:
      size = 8;
      break;
    case MAT_C_SINGLE:
      size = 4;
      break;
    case MAT_C_INT32:
    case MAT_C_UINT32:
      size = 4;
      break;
    case MAT_C_INT16:
    case MAT_C_UINT16:
      size = 2;
      break;
    case MAT_C_INT8:
    case MAT_C_UINT8:
      size = 1;
      break;
    case MAT_C_INT64:
    case MAT_C_UINT64:
      size = 8;
      break;
    default:
      fail(file,
           "variable '" + field + "' is not numeric (class " + std::to_string(v->class_type) + ")");
  }
  if (n && (!v->data || static_cast<std::size_t>(v->data_size) != size || v->nbytes < n * size))
    fail(file, "variable '" + field + "' holds " + std::to_string(v->nbytes) +
                   " bytes, its dimensions need " + std::to_string(n * size));
  std::vector<double> out(n);
  const auto* p = static_cast<const unsigned char*>(v->data);
  for (std::size_t k = 0; k < n; ++k) {
    const unsigned char* q = p + k * size;
    switch (v->class_type) {
      case MAT_C_DOUBLE: {
        double x;
        std::memcpy(&x, q, 8);
        out[k] = x;
        break;
      }
      case MAT_C_SINGLE: {
        float x;
        std::memcpy(&x, q, 4);
        out[k] = x;
        break;
      }
      case MAT_C_INT32: {
        std::int32_t x;
        std::memcpy(&x, q, 4);
        out[k] = x;
        break;
      }
      case MAT_C_UINT32: {
        std::uint32_t x;
        std::memcpy(&x, q, 4);
        out[k] = x;
        break;
      }
      case MAT_C_INT16: {
        std::int16_t x;
        std::memcpy(&x, q, 2);
        out[k] = x;
        break;
      }
      case MAT_C_UINT16: {
        std::uint16_t x;
        std::memcpy(&x, q, 2);
        out[k] = x;
        break;
      }
      case MAT_C_INT8:
        out[k] = static_cast<std::int8_t>(*q);
        break;
      case MAT_C_UINT8:
        out[k] = *q;
        break;
      case MAT_C_INT64: {
        std::int64_t x;
        std::memcpy(&x, q, 8);
        out[k] = static_cast<double>(x);
        break;
      }
      default: {
        std::uint64_t x;
        std::memcpy(&x, q, 8);
        out[k] = static_cast<double>(x);
        break;
      }
    }
  }
  return out;
}

std::string chars(const matvar_t* v, const std::string& file, const std::string& field) {
  if (!v || v->class_type != MAT_C_CHAR) fail(file, "variable '" + field + "' is not a char array");
  const std::size_t n = numel(v);
  if (n && (!v->data || v->data_size < 1 || v->nbytes < n * static_cast<std::size_t>(v->data_size)))
    fail(file, "variable '" + field + "' is shorter than its dimensions");
  std::string s(n, '\0');
  const auto* p = static_cast<const unsigned char*>(v->data);
  for (std::size_t k = 0; k < n; ++k)
    s[k] = static_cast<char>(
        p[k * static_cast<std::size_t>(v->data_size)]);  // UTF-16 code units: low byte
  return s;
}

// A v5 file is a 128-byte header and a sequence of tagged elements that must end at EOF; matio
// reads a truncated variable without complaint, so the element lengths are checked first.
// Checks the v5 element chain and returns the most value bytes its elements can hold: their
// stored bytes, a compressed element's at zlib's maximum ratio (1032:1); 0 for v7.3 (HDF5).
double check_v5_structure(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::FILE* f = std::fopen(file.c_str(), "rb");
  if (!f) throw Error(ErrorCode::kIo, file + ": cannot open");
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, &std::fclose);
  unsigned char head[128];
  if (std::fread(head, 1, 128, f) != 128) fail(file, "shorter than the 128-byte MAT header");
  const std::uint16_t version_le = static_cast<std::uint16_t>(head[124] | (head[125] << 8));
  const bool little = head[126] == 'I' && head[127] == 'M';
  const bool big = head[126] == 'M' && head[127] == 'I';
  if (!little && !big) fail(file, "MAT header endian indicator is neither 'IM' nor 'MI'");
  const std::uint16_t version =
      little ? version_le : static_cast<std::uint16_t>((version_le >> 8) | (version_le << 8));
  if (version == 0x0200) {  // v7.3 is HDF5 behind a 512-byte header: HDF5 checks its own length
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t h = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (h < 0) fail(file, "MAT v7.3 (HDF5) file cannot be opened (truncated or corrupt)");
    H5Fclose(h);
    return 0.0;
  }
  if (version != 0x0100)
    fail(file, "MAT header version " + std::to_string(version) +
                   ", expected 0x0100 (v5) or 0x0200 (v7.3)");
  std::fseek(f, 0, SEEK_END);
  const auto size = static_cast<std::uint64_t>(std::ftell(f));
  std::uint64_t at = 128;
  double capacity = 0.0;
  while (at < size) {
    unsigned char tag[8];
    std::fseek(f, static_cast<long>(at), SEEK_SET);
    if (size - at < 8 || std::fread(tag, 1, 8, f) != 8)
      fail(file, "variable element at offset " + std::to_string(at) + " is truncated");
    auto u32 = [&](const unsigned char* p) {
      return little ? std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
                          std::uint32_t(p[3]) << 24
                    : std::uint32_t(p[3]) | std::uint32_t(p[2]) << 8 | std::uint32_t(p[1]) << 16 |
                          std::uint32_t(p[0]) << 24;
    };
    const std::uint32_t type = u32(tag), bytes = u32(tag + 4);
    if (type != 14 && type != 15)
      fail(file, "element at offset " + std::to_string(at) + " has type " + std::to_string(type) +
                     ", expected a matrix or compressed variable");
    std::uint64_t next = at + 8 + bytes;
    if (type == 14) next = at + 8 + (std::uint64_t{bytes} + 7) / 8 * 8;
    if (next > size && !(type == 15 && at + 8 + bytes <= size))
      fail(file, "variable at offset " + std::to_string(at) + " claims " + std::to_string(bytes) +
                     " bytes, the file ends after " + std::to_string(size - at - 8) +
                     " (truncated)");
    capacity += static_cast<double>(bytes) * (type == 15 ? 1032.0 : 1.0);
    at = std::min(next, size);
  }
  return capacity;
}

bool is_time_name(const std::string& s) { return s == "t" || s == "time" || s == "tau"; }

}  // namespace

void write_mat(const std::filesystem::path& path, const TableSet& set, const MatWriteOptions& o) {
  if (set.size() == 0) throw Error(ErrorCode::kInvalidArgument, "cannot write an empty table set");
  const Grid& g = set.grid();
  const std::size_t d = g.ndim(), s = set.size();
  // data: the grid shape, then the situations; column-major with the situation index slowest.
  std::vector<std::size_t> dims = g.shape();
  if (s > 1) dims.push_back(s);
  if (dims.size() == 1) dims.push_back(1);
  std::vector<double> data;
  data.reserve(g.size() * s);
  for (std::size_t k = 0; k < s; ++k) {
    const auto f = detail::c_to_fortran(set.table(k).values, g.shape());
    data.insert(data.end(), f.begin(), f.end());
  }
  std::vector<double> mins, maxs, ns, dxs;
  std::vector<matvar_t*> vs, bdry;
  for (const Axis& a : g.axes()) {
    mins.push_back(a.lo);
    maxs.push_back(a.periodic ? a.coordinate(a.n - 1) : a.hi);  // helperOC's max is the last node
    ns.push_back(static_cast<double>(a.n));
    dxs.push_back(a.spacing());
    vs.push_back(column(nullptr, a.coordinates()));
    bdry.push_back(text(nullptr, a.periodic ? "addGhostPeriodic" : "addGhostExtrapolate"));
  }
  const char* fields[] = {"dim", "min", "max", "N", "dx", "vs", "bdry", "xs"};
  std::size_t one[2] = {1, 1};
  Var gv(Mat_VarCreateStruct("g", 2, one, fields, o.grid_xs ? 8 : 7));
  const double dim = static_cast<double>(d);
  Mat_VarSetStructFieldByName(
      gv.get(), "dim", 0,
      Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, const_cast<double*>(&dim), 0));
  Mat_VarSetStructFieldByName(gv.get(), "min", 0, column(nullptr, mins));
  Mat_VarSetStructFieldByName(gv.get(), "max", 0, column(nullptr, maxs));
  Mat_VarSetStructFieldByName(gv.get(), "N", 0, column(nullptr, ns));
  Mat_VarSetStructFieldByName(gv.get(), "dx", 0, column(nullptr, dxs));
  Mat_VarSetStructFieldByName(gv.get(), "vs", 0, cell(nullptr, vs));
  Mat_VarSetStructFieldByName(gv.get(), "bdry", 0, cell(nullptr, bdry));
  if (o.grid_xs) {  // helperOC's g.xs{k}: ndgrid's k-th array, in the grid's shape (column-major)
    std::vector<std::size_t> shape = g.shape();
    if (shape.size() == 1) shape.push_back(1);
    std::vector<matvar_t*> xs;
    std::vector<double> node(d);
    for (std::size_t k = 0; k < d; ++k) {
      std::vector<double> c(g.size());
      for (std::size_t f = 0; f < g.size(); ++f) {
        g.node_coordinates(f, node);
        c[f] = node[k];
      }
      const std::vector<double> col = detail::c_to_fortran(c, g.shape());
      // MAT_F_DONT_COPY_DATA is not set: matio copies `col` before it goes out of scope.
      xs.push_back(Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, static_cast<int>(shape.size()),
                                 shape.data(), const_cast<double*>(col.data()), 0));
    }
    Mat_VarSetStructFieldByName(gv.get(), "xs", 0, cell(nullptr, xs));
  }

  std::vector<Var> vars;
  vars.emplace_back(Mat_VarCreate(o.variable.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE,
                                  static_cast<int>(dims.size()), dims.data(), data.data(), 0));
  vars.push_back(std::move(gv));
  const auto& names = set.parameter_names();
  std::size_t time_index = names.size();
  for (std::size_t j = 0; j < names.size(); ++j)
    if (o.time_parameter.empty() ? names.size() == 1 && is_time_name(names[j])
                                 : names[j] == o.time_parameter)
      time_index = j;
  if (!o.time_parameter.empty() && time_index == names.size())
    throw Error(ErrorCode::kInvalidArgument, path.string() + ": --time-param '" + o.time_parameter +
                                                 "' is not a situation parameter");
  if (time_index < names.size()) {
    std::vector<double> tau;
    for (std::size_t k = 0; k < s; ++k) tau.push_back(set.parameters(k)[time_index]);
    std::size_t td[2] = {1, s};
    vars.emplace_back(Mat_VarCreate("tau", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, td, tau.data(), 0));
  }
  if (!names.empty() && !(names.size() == 1 && time_index == 0)) {
    std::vector<double> p(s * names.size());
    for (std::size_t k = 0; k < s; ++k)
      for (std::size_t j = 0; j < names.size(); ++j) p[j * s + k] = set.parameters(k)[j];
    std::size_t pd[2] = {s, names.size()};
    vars.emplace_back(Mat_VarCreate("parameters", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, pd, p.data(), 0));
    std::vector<matvar_t*> items;
    for (const auto& n : names) items.push_back(text(nullptr, n));
    vars.emplace_back(cell("parameter_names", items));
  }
  const std::string desc = detail::describe_set(set).dump();
  vars.emplace_back(text("hjtab", desc));
  for (const auto& v : vars)
    if (!v) throw Error(ErrorCode::kIo, path.string() + ": matio cannot create a variable");

  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  AtomicFile out(path);
  {
    std::unique_ptr<mat_t, MatClose> mat(
        Mat_CreateVer(out.temporary_path().c_str(), "MATLAB 5.0 MAT-file, written by hjtab",
                      o.version == MatVersion::kV73 ? MAT_FT_MAT73 : MAT_FT_MAT5));
    if (!mat) throw Error(ErrorCode::kIo, path.string() + ": matio cannot create the file");
    for (const auto& v : vars)
      if (Mat_VarWrite(mat.get(), v.get(),
                       o.compress ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE) != 0)
        throw Error(ErrorCode::kIo, path.string() + ": matio cannot write variable '" +
                                        (v->name ? v->name : "?") + "'");
    if (Mat_Close(mat.release()) != 0)
      throw Error(ErrorCode::kIo, path.string() + ": matio cannot close the file (disk full?)");
  }
  // matio's v5 writer ignores failed fwrite calls (a full disk gave a short file and exit 0), so
  // the synced temporary is read back and compared value for value before it takes the name.
  out.commit([&](const std::filesystem::path& temp) {
    TableSet back;
    try {
      back = read_mat(temp, o.variable);
    } catch (const Error& e) {
      throw Error(ErrorCode::kIo, path.string() +
                                      ": not written, the file matio wrote does not read back "
                                      "(disk full or a failed write?): " +
                                      e.what());
    }
    bool same = back.size() == set.size() && back.grid().shape() == g.shape();
    for (std::size_t k = 0; same && k < s; ++k)
      same = std::memcmp(back.table(k).values.data(), set.table(k).values.data(),
                         g.size() * sizeof(double)) == 0;
    if (!same)
      throw Error(ErrorCode::kIo, path.string() +
                                      ": not written, the values matio wrote differ when read "
                                      "back (disk full or a failed write?)");
  });
}

TableSet read_mat(const std::filesystem::path& path, const std::string& variable,
                  std::uint64_t max_memory, const ForeignGrid& grid) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw Error(ErrorCode::kIo, file + ": no such file");
  const double capacity = check_v5_structure(path);
  std::unique_ptr<mat_t, MatClose> mat(Mat_Open(file.c_str(), MAT_ACC_RDONLY));
  if (!mat) fail(file, "not a MATLAB .mat file (v5 or v7.3) that matio can open");
  const std::string var = variable.empty() ? "data" : variable;
  {  // the declared dimensions, before matio allocates them
    Var info(Mat_VarReadInfo(mat.get(), var.c_str()));
    if (!info) fail(file, "variable '" + var + "' is missing or unreadable");
    double n = 1;
    std::string dims_text;
    for (int k = 0; k < info->rank; ++k) {
      n *= static_cast<double>(info->dims[k]);
      dims_text += (k ? " x " : "") + std::to_string(info->dims[k]);
    }
    check_memory(file, "variable '" + var + "' (" + dims_text + " values)",
                 n * sizeof(double) * (1.0 + kConvertCopies), max_memory);
    // A v5 value takes at least one stored byte (MATLAB may store doubles as int8): dimensions
    // beyond what the file holds would be read as zeros.
    if (capacity > 0 && n > capacity)
      fail(file, "variable '" + var + "' declares " + dims_text + " values, more than the " +
                     std::to_string(static_cast<std::uint64_t>(capacity)) +
                     " the file's elements can hold");
    Mat_Rewind(mat.get());
  }
  Var data(Mat_VarRead(mat.get(), var.c_str()));
  if (!data) fail(file, "variable '" + var + "' is missing or unreadable");
  const std::vector<double> values = numbers(data.get(), file, var);

  Var hj(Mat_VarRead(mat.get(), "hjtab"));
  if (hj) {
    detail::refuse_grid_option(grid, file);
    const auto d = detail::parse_json_object(chars(hj.get(), file, "hjtab"), file, "hjtab");
    const Grid g(detail::axes_from_description(d, file));
    const std::size_t s = d.value("parameters", nlohmann::json::array()).size();
    if (values.size() != g.size() * s)
      fail(file, "variable '" + var + "' has " + std::to_string(values.size()) +
                     " elements, expected " + std::to_string(g.size()) + " nodes x " +
                     std::to_string(s) + " situations");
    std::vector<std::vector<double>> per;
    for (std::size_t k = 0; k < s; ++k)
      per.push_back(
          detail::fortran_to_c({values.begin() + static_cast<std::ptrdiff_t>(k * g.size()),
                                values.begin() + static_cast<std::ptrdiff_t>((k + 1) * g.size())},
                               g.shape()));
    return detail::set_from_description(d, std::move(per), file);
  }

  std::optional<std::vector<detail::NativeAxis>> native;
  {  // g's declared shape before matio allocates its fields (a hostile one asked for ~1 GB)
    Mat_Rewind(mat.get());
    Var info(Mat_VarReadInfo(mat.get(), "g"));
    if (info && (info->class_type != MAT_C_STRUCT || numel(info.get()) != 1))
      fail(file, "variable 'g' is not a 1 x 1 struct");
    Mat_Rewind(mat.get());
  }
  Var gv(Mat_VarRead(mat.get(), "g"));
  if (gv) {
    if (gv->class_type != MAT_C_STRUCT) fail(file, "variable 'g' is not a struct");
    // matio leaves the field array null on a struct whose fields it could not read, and
    // Mat_VarGetStructFieldByName then dereferences it
    if (numel(gv.get()) != 1 || !gv->data || Mat_VarGetNumberOfFields(gv.get()) == 0)
      fail(file, "variable 'g' is not a 1 x 1 struct with fields");
    // By index after our own name lookup: matio's by-name lookup strcmp's every field name,
    // which a hostile file leaves null.
    const unsigned nfields = Mat_VarGetNumberOfFields(gv.get());
    char* const* names = Mat_VarGetStructFieldnames(gv.get());
    if (!names || gv->nbytes < nfields * sizeof(matvar_t*))
      fail(file, "variable 'g' is a struct whose fields matio could not read");
    auto field = [&](const char* name) -> matvar_t* {
      for (unsigned i = 0; i < nfields; ++i)
        if (names[i] && std::strcmp(names[i], name) == 0)
          return Mat_VarGetStructFieldByIndex(gv.get(), i, 0);
      return nullptr;
    };
    const auto mins = numbers(field("min"), file, "g.min"),
               maxs = numbers(field("max"), file, "g.max");
    const auto ns = numbers(field("N"), file, "g.N");
    const std::size_t d = ns.size();
    if (d < 1 || d > kMaxDims || mins.size() != d || maxs.size() != d)
      fail(file, "g.min, g.max and g.N have " + std::to_string(mins.size()) + ", " +
                     std::to_string(maxs.size()) + " and " + std::to_string(d) +
                     " entries, expected one per dimension (1 .. 8)");
    matvar_t* bdry = field("bdry");
    native.emplace();
    for (std::size_t k = 0; k < d; ++k) {
      if (!(ns[k] >= 2 && ns[k] <= 1 << 30))
        fail(file, "g.N(" + std::to_string(k + 1) + ") = " + std::to_string(ns[k]) +
                       ", expected 2 .. 2^30");
      matvar_t* b = bdry && bdry->class_type == MAT_C_CELL
                        ? Mat_VarGetCell(bdry, static_cast<int>(k))
                        : nullptr;
      // helperOC's g.max is the last node also on a periodic axis (detail::NativeAxis)
      const bool periodic = b && b->class_type == MAT_C_CHAR &&
                            chars(b, file, "g.bdry").find("Periodic") != std::string::npos;
      native->push_back({detail::axis_name(k), mins[k], maxs[k],
                         static_cast<std::size_t>(ns[k]), periodic});
    }
  }
  std::vector<std::size_t> shape(data->dims, data->dims + data->rank);
  while (shape.size() > 1 && shape.back() == 1) shape.pop_back();
  // g states the grid itself; data's dimensions must then hold it (a trailing situation axis).
  if (native) {
    shape.clear();
    for (const auto& a : *native) shape.push_back(a.n);
  }
  const auto fg = detail::foreign_axes(path, shape, native, "variable g", grid, true);
  Grid g;
  try {
    g = Grid(fg.axes);
  } catch (const Error& e) {
    fail(file, std::string("variable 'g': ") + e.what());
  }
  if (values.size() % g.size() != 0)
    fail(file, "variable '" + var + "' has " + std::to_string(values.size()) +
                   " elements, not a multiple of the " + std::to_string(g.size()) + " grid nodes");
  const std::size_t s = values.size() / g.size();
  if (!fg.sidecar.is_null()) {  // the sidecar's parameters and metadata
    std::vector<std::vector<double>> per;
    for (std::size_t k = 0; k < s; ++k)
      per.push_back(
          detail::fortran_to_c({values.begin() + static_cast<std::ptrdiff_t>(k * g.size()),
                                values.begin() + static_cast<std::ptrdiff_t>((k + 1) * g.size())},
                               g.shape()));
    return detail::foreign_set(fg, std::move(per), file);
  }
  std::vector<double> tau;
  if (Var t{Mat_VarRead(mat.get(), "tau")}) tau = numbers(t.get(), file, "tau");
  const bool timed = !tau.empty() && tau.size() == s;
  TableSet set(g, timed   ? std::vector<std::string>{"t"}
                  : s > 1 ? std::vector<std::string>{"situation"}
                          : std::vector<std::string>{});
  for (std::size_t k = 0; k < s; ++k) {
    auto c =
        detail::fortran_to_c({values.begin() + static_cast<std::ptrdiff_t>(k * g.size()),
                              values.begin() + static_cast<std::ptrdiff_t>((k + 1) * g.size())},
                             g.shape());
    std::vector<double> p;
    if (timed)
      p = {tau[k]};
    else if (s > 1)
      p = {static_cast<double>(k)};
    try {
      set.add(std::move(p), Table(g, std::move(c)));
    } catch (const Error& e) {
      fail(file, "variable '" + var + "' situation " + std::to_string(k) + ": " + e.what());
    }
  }
  return set;
}

}  // namespace hjtab::formats
