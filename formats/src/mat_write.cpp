// MATLAB .mat files written through matio in helperOC's layout (g struct, data, tau).
#include <hdf5.h>
#include <matio.h>

#include <cstdio>
#include <cstring>
#include <memory>

#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/mat.hpp"
#include "mat_common.hpp"
#include "set_description.hpp"

namespace hjtab::formats {

using namespace mat_detail;

namespace {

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

}  // namespace hjtab::formats
