// The [model] table of a custom model (name = "custom") read into a CompiledModel: names and
// boxes checked against the grid, expressions parsed and analysed, C compiled and loaded, and
// the dynamics checked for NaN / Inf on the grid nodes.
#pragma once
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "hjtab/hjb/custom/compiled_model.hpp"
#include "hjtab/tables/axis.hpp"

namespace hjtab::hjb {

// `model` is the table at `path` ("model") of the file `source`; `axes` the grid's axes in
// order (names, boxes, node counts). Throws hjtab::Error (kInvalidSpec) naming the source and
// the field, or kUnsupported when no C compiler works.
CompiledModel read_custom_model(const toml::table& model, const std::vector<Axis>& axes,
                                const std::string& source, const std::string& path = "model");

// The same with the grid read from the spec's root table ([grid] axes as parse_grid reads them;
// the plan has checked them already).
CompiledModel read_custom_model_spec(const toml::table& root, const toml::table& model,
                                     const std::string& source);

// The model as stored in a table's metadata: the table as written (states, controls,
// disturbances, parameters, dynamics, user bounds, se2) and what was derived (JSON text).
std::string custom_model_json(const CustomModelInfo& info);

}  // namespace hjtab::hjb
