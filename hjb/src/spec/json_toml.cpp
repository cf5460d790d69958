#include "json_toml.hpp"

#include <cstdint>

namespace hjtab::hjb::detail {

namespace {

toml::array to_toml_array(const nlohmann::json& a) {
  toml::array out;
  for (const nlohmann::json& e : a) {
    toml::table one;
    insert_toml(one, "v", e);
    if (const toml::node* n = one.get("v")) out.push_back(*n);
  }
  return out;
}

}  // namespace

void insert_toml(toml::table& t, const std::string& key, const nlohmann::json& v) {
  if (v.is_boolean())
    t.insert(key, v.get<bool>());
  else if (v.is_number_integer())
    t.insert(key, v.get<std::int64_t>());
  else if (v.is_number())
    t.insert(key, v.get<double>());
  else if (v.is_string())
    t.insert(key, v.get<std::string>());
  else if (v.is_array())
    t.insert(key, to_toml_array(v));
  else if (v.is_object()) {
    toml::table sub;
    for (const auto& [k, e] : v.items()) insert_toml(sub, k, e);
    t.insert(key, std::move(sub));
  }
}

}  // namespace hjtab::hjb::detail
