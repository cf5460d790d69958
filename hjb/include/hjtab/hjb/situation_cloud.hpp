// The models a built table's situations were solved with, and one attainable-set cloud for all of
// them: situations that differ only by a uniform current share the cloud, each with its drift.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/model_params.hpp"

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

// The cloud of a built table's situations (`parameters`, one entry per situation kept): from the
// model its metadata stores, each situation's current its drift. `model`, when not empty, must
// name that model; when the metadata stores none, `model`'s default parameters are used (and
// `*defaults_used` set), and an empty `model` is refused. Errors name `source`.
std::vector<unsigned char> make_table_cloud(const std::string& set_metadata_json,
                                            const std::vector<std::vector<double>>& parameters,
                                            const std::string& model, const CloudOptions& options,
                                            const std::string& source, bool* defaults_used = nullptr);

}  // namespace hjtab::hjb
