// MATLAB .mat files read through matio in helperOC's layout; every variable read is shape-checked.
#include <hdf5.h>
#include <matio.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>

#include "hjtab/error.hpp"
#include "hjtab/formats/mat.hpp"
#include "hjtab/formats/memory_budget.hpp"
#include "mat_common.hpp"
#include "set_description.hpp"

namespace hjtab::formats {

using namespace mat_detail;

namespace {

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

}  // namespace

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
