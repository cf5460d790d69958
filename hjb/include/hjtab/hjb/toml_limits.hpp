// The bound every TOML reader (build spec, level-set spec, scenario) checks before toml++ parses:
// toml++ recurses and copies per header component, dotted-key part, array and inline table.
#pragma once
#include <string>
#include <string_view>

namespace hjtab::hjb {

// Most containers (tables of a header or dotted key, arrays, inline tables) on one path from
// the root; the examples use 4.
inline constexpr int kMaxTomlDepth = 64;

// Throws Error(kInvalidSpec) "SOURCE:LINE: ..." at the first table header, dotted key, array or
// inline table deeper than kMaxTomlDepth. Text this scan cannot follow is left to toml++, which
// refuses it at or before that point.
void check_toml_depth(std::string_view text, const std::string& source);

}  // namespace hjtab::hjb
