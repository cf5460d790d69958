// Internal: a TableSet's grid, parameters and metadata as one JSON object, for formats whose own
// attributes cannot hold all of it (npz, h5, mat, sidecars); the reader rebuilds the set from it.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hjtab/formats/foreign_grid.hpp"
#include "hjtab/tables/table.hpp"

namespace hjtab::formats::detail {

// {"hjtab_layout":1, "axes":[{name,lo,hi,n,periodic,unit}], "parameter_names", "parameters",
//  "metadata", "situation_metadata", "outside_slope"}
nlohmann::json describe_set(const TableSet& set);

// The "axes" array of a description: [{name, lo, hi, n, periodic, unit}, ...].
nlohmann::json describe_axes(const std::vector<Axis>& axes);

// Axes from a description, strictly: unknown keys (named, with the allowed ones), wrong types and
// ranges are refused; throws hjtab::Error naming `file` and the field.
std::vector<Axis> axes_from_description(const nlohmann::json& d, const std::string& file);

// Rebuilds the set from a description and one value vector per situation (each grid.size()).
TableSet set_from_description(const nlohmann::json& d, std::vector<std::vector<double>> values,
                              const std::string& file);

// "x<k>", the name of an axis a file does not name (built by append: GCC 12's -Wrestrict
// misfires on "x" + std::to_string(k)).
std::string axis_name(std::size_t k);

// Axes x0, x1, ... over node indices 0 .. n-1, for arrays that arrive without a grid.
std::vector<Axis> index_axes(const std::vector<std::size_t>& shape);

// Parses a JSON object; throws kFormat naming `file` and `field` when it is not one.
nlohmann::json parse_json_object(const std::string& text, const std::string& file,
                                 const std::string& field);

// Row-major (C) <-> column-major (Fortran) reordering of a d-dimensional array.
std::vector<double> c_to_fortran(const std::vector<double>& c,
                                 const std::vector<std::size_t>& shape);
std::vector<double> fortran_to_c(const std::vector<double>& f,
                                 const std::vector<std::size_t>& shape);

// The whole file; throws kIo naming it when it cannot be read.
std::vector<unsigned char> read_file(const std::filesystem::path& path);

// A set with one situation and no parameters.
TableSet single_table_set(Grid grid, std::vector<double> values, const std::string& file);

// One axis as a foreign file's own grid fields state it (npz/h5 grid_min/grid_max, mat g.min/g.max):
// `max` is the LAST NODE, also on a periodic axis (helperOC's createGrid convention).
struct NativeAxis {
  std::string name;
  double min = 0, max = 0;
  std::size_t n = 0;
  bool periodic = false;
};

// The grid of a foreign array, and where it came from (foreign_grid.cpp).
struct ForeignAxes {
  std::vector<Axis> axes;
  nlohmann::json sidecar;  // the sidecar's description when it gave the grid, else null
  std::string source;      // "--grid", the sidecar's path, or the native fields' name
};

// The grid of a foreign array of `shape` from, first that applies: --grid, the sidecar FILE.json,
// the file's own fields `native` (named `native_field` in messages); --periodic on top. Refuses,
// showing the sidecar to write for `shape`, when there is none; refuses a sidecar beside a file
// with grid fields, and a periodic axis whose bound reads as the other convention (both readings
// shown). trailing_situations: the shape may have one more (situation) axis than the grid.
ForeignAxes foreign_axes(const std::filesystem::path& file, const std::vector<std::size_t>& shape,
                         const std::optional<std::vector<NativeAxis>>& native,
                         const std::string& native_field, const formats::ForeignGrid& option,
                         bool trailing_situations = false);

// The set of values on a foreign grid: the sidecar's parameters, names and metadata when it gave
// the grid; else one situation, or several numbered by parameter 'situation'.
TableSet foreign_set(const ForeignAxes& g, std::vector<std::vector<double>> values,
                     const std::string& file);

// Throws when --grid/--periodic are given for a file that carries hjtab's own description.
void refuse_grid_option(const formats::ForeignGrid& option, const std::string& file);

}  // namespace hjtab::formats::detail
