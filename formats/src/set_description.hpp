// Internal: a TableSet's grid, parameters and metadata as one JSON object, for formats whose own
// attributes cannot hold all of it (npz, h5, mat, sidecars); the reader rebuilds the set from it.
#pragma once
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hjtab/tables/table.hpp"

namespace hjtab::detail {

// {"hjtab_layout":1, "axes":[{name,lo,hi,n,periodic,unit}], "parameter_names", "parameters",
//  "metadata", "situation_metadata", "outside_slope"}
nlohmann::json describe_set(const TableSet& set);

// Axes from a description; throws hjtab::Error naming `file` and the field.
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

}  // namespace hjtab::detail
