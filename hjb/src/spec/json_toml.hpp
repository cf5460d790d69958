// JSON (a spec as hjtab build stored it in the metadata) back into TOML, for the spec readers that
// rebuild a table's model or [levelset] section from its metadata.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <toml++/toml.h>

namespace hjtab::hjb::detail {

// Inserts `v` as `key` into `t`: booleans, integers, numbers, strings, arrays and objects (nested
// tables); a JSON null is left out, as TOML has none.
void insert_toml(toml::table& t, const std::string& key, const nlohmann::json& v);

}  // namespace hjtab::hjb::detail
