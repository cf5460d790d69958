// A model with the parameters its spec gave it, rebuilt from the [model] object that a built
// table's metadata keeps: what the report and other readers of a .hjt need beyond the model name.
#pragma once
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <variant>

#include "hjtab/hjb/models.hpp"

namespace hjtab::hjb {

using AnyModel = std::variant<Integrator2, Integrator3, Unicycle, Dubins, DoubleIntegrator,
                              Auv3dof, AuvKinematic>;

class Fields;  // hjtab/hjb/spec_fields.hpp

// The parameters of the model called `name`, read from `f` by the spec's own readers (the same
// defaults and ranges as `hjtab build`); keys other than the model's are left for f.finish().
// An unknown `name` fails on f's field "name". For readers of other files (sim's scenarios).
AnyModel read_any_model(Fields& f, const std::string& name);

// `model` is {"name": ..., parameter: value, ...} as in the spec's [model] table. The same checks
// as `hjtab build` apply (ranges, unknown keys); errors name `source` and the field.
AnyModel model_from_json(const nlohmann::json& model, const std::string& source);

}  // namespace hjtab::hjb
