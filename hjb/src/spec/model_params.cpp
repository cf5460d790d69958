// model_from_json: the stored [model] object back into TOML, then the spec's own model readers
// (read_any_model, also what sim's scenario reader calls).
#include "hjtab/hjb/model_params.hpp"

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "hjtab/hjb/spec_fields.hpp"
#include "model_reader.hpp"

namespace hjtab::hjb {
namespace {

// JSON scalars and arrays as the TOML nodes the spec parser would have produced.
void insert_value(toml::table& t, const std::string& key, const nlohmann::json& v,
                  const std::string& source);

toml::array to_toml_array(const nlohmann::json& a, const std::string& key,
                          const std::string& source) {
  toml::array out;
  for (const auto& e : a) {
    toml::table one;
    insert_value(one, "v", e, source + ": " + key);
    out.push_back(*one.get("v"));
  }
  return out;
}

void insert_value(toml::table& t, const std::string& key, const nlohmann::json& v,
                  const std::string& source) {
  if (v.is_boolean()) t.insert(key, v.get<bool>());
  else if (v.is_number_integer()) t.insert(key, v.get<std::int64_t>());
  else if (v.is_number()) t.insert(key, v.get<double>());
  else if (v.is_string()) t.insert(key, v.get<std::string>());
  else if (v.is_array()) t.insert(key, to_toml_array(v, key, source));
  else if (v.is_object()) {
    toml::table sub;
    for (const auto& [k, e] : v.items()) insert_value(sub, k, e, source);
    t.insert(key, std::move(sub));
  } else {
    throw Error(ErrorCode::kInvalidSpec,
                source + ": field 'model." + key + "': found " + v.dump() + ", expected a value");
  }
}

}  // namespace

AnyModel read_any_model(Fields& f, const std::string& name) {
  AnyModel out;
  if (!visit_model_type(name, [&](auto tag) { out = detail::read_model(f, tag); }))
    f.fail("name", "\"" + name + "\"", "a model of the semi-Lagrangian solver");
  return out;
}

AnyModel model_from_json(const nlohmann::json& model, const std::string& source) {
  if (!model.is_object())
    throw Error(ErrorCode::kInvalidSpec,
                source + ": field 'model': found " + model.dump() + ", expected a table");
  if (model.value("name", std::string()) == "custom")  // not a built-in: say what flies it
    throw Error(ErrorCode::kUnsupported,
                source + ": a custom model (name = \"custom\"): the solvers, `hjtab query "
                         "--gradient/--control` and `hjtab trajectory` fly it; clouds, the "
                         "report's model studies and sim plants take built-in models only for now");
  toml::table t;
  for (const auto& [k, v] : model.items()) insert_value(t, k, v, source);
  detail::Fields f(t, "model", source);
  const AnyModel out = read_any_model(f, f.string("name", ""));
  f.finish();
  return out;
}

}  // namespace hjtab::hjb
