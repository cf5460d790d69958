// The models a built table's situations were solved with, and one attainable-set cloud for all of
// them: situations that differ only by a uniform current share the cloud, each with its drift.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/model_params.hpp"
#include "hjtab/tables/axis.hpp"

namespace hjtab::hjb {

// Situation k's model: the stored spec's [model] object (`set_metadata_json`, as hjtab build
// writes it) with situation k's "model.*" sweep values applied. nullopt when the metadata holds
// no [model] object (a converted table). Errors name `source`.
std::optional<std::vector<AnyModel>> situation_models(
    const std::string& set_metadata_json, const std::vector<std::vector<double>>& parameters,
    const std::string& source);

// One CLOUD section for `models` (one per situation, all of one model type): built from
// situation 0 in still water, with each situation's current stored as its drift (one drift when
// they all agree, none when all are zero). Refused (kUnsupported) when two situations differ in
// more than the current: one cloud cannot serve both then.
std::vector<unsigned char> make_situation_cloud(const std::vector<AnyModel>& models,
                                                const CloudOptions& options);

// The family of a table's SE(2) clouds: one axis per state that is not a pose axis (the AUV's
// u, v, r; a car's speed), over that grid axis's range with its nodes (`nodes`, when not empty,
// one count per such axis, resamples the range). A cloud rotates and translates only the pose, so
// each member starts at its node's body state and the controller takes the nearest member. Empty
// when `axes` does not have one axis per state; refused (kUnsupported) beyond the runtime's 4
// family axes or 2^20 members. Errors name `source`.
std::vector<CloudFamilyAxis> table_family(const std::vector<Axis>& axes, std::size_t state_dim,
                                          const std::array<int, 3>& se2_axes,
                                          const std::vector<std::size_t>& nodes,
                                          const std::string& source);

// What make_table_cloud takes from the table itself: its grid axes (for the family of SE(2)
// clouds and to recompile a custom model) and the family's node counts (empty: the grid's).
struct TableCloudGrid {
  std::vector<Axis> axes;
  std::vector<std::size_t> family_nodes;
};

// The cloud of a built table's situations (`parameters`, one entry per situation kept): from the
// model its metadata stores, each situation's current its drift. `model`, when not empty, must
// name that model; when the metadata stores none, `model`'s default parameters are used (and
// `*defaults_used` set), and an empty `model` is refused. Errors name `source`.
// On a table of grid `grid`: the family of SE(2) clouds over the non-pose axes
// (table_family) unless options.family is given, and custom models ([model] name = "custom")
// recompiled from the stored spec (a cache hit) on the table's axes. `*summary`, when given, says
// which model and family the cloud has (for the CLI's report line).
std::vector<unsigned char> make_table_cloud(const std::string& set_metadata_json,
                                            const std::vector<std::vector<double>>& parameters,
                                            const TableCloudGrid& grid, const std::string& model,
                                            const CloudOptions& options, const std::string& source,
                                            bool* defaults_used = nullptr,
                                            std::string* summary = nullptr);

}  // namespace hjtab::hjb
