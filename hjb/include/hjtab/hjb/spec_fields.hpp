// Strict reading of one TOML table: typed getters that name the field, the value found and what
// is allowed, and a final check that rejects unknown keys (typos never pass silently). The one
// reader of semi-Lagrangian specs (hjb/src/spec), level-set specs (hjb/src/levelset/spec.cpp),
// custom models (hjb/src/custom) and scenario files (sim/src/scenario.cpp), so all refuse alike:
//   FILE: field 'TABLE.KEY': found VALUE, expected WHAT IS ALLOWED
//   FILE: field 'TABLE.KEY': unknown key; allowed here: A, B, C
#pragma once
#include <cmath>
#include <cstdint>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <toml++/toml.h>
#include <vector>

#include "hjtab/error.hpp"

namespace hjtab::hjb {

class Fields {
 public:
  static constexpr std::size_t kNoLimit = static_cast<std::size_t>(INT64_MAX);
  Fields(const toml::table& table, std::string path, std::string source)
      : t_(table), path_(std::move(path)), source_(std::move(source)) {}

  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& found,
                         const std::string& expected) const {
    throw Error(ErrorCode::kInvalidSpec, source_ + ": field '" + field(key) + "': found " + found +
                                             ", expected " + expected);
  }
  // The same shape for a reason that is not a found/expected pair (a check made elsewhere).
  [[noreturn]] void refuse(const std::string& key, const std::string& why) const {
    throw Error(ErrorCode::kInvalidSpec, source_ + ": field '" + field(key) + "': " + why);
  }
  static std::string show(const toml::node& n) {
    if (n.is_table()) return "a table";
    if (n.is_string()) return "\"" + *n.value<std::string>() + "\"";
    std::ostringstream s;
    n.visit([&](auto&& v) { s << v; });
    std::string out = s.str();
    for (char& c : out)
      if (c == '\n') c = ' ';
    return out;
  }

  bool has(const std::string& key) { used_.insert(key); return t_.contains(key); }
  const toml::node* node(const std::string& key) {
    used_.insert(key);
    return t_.get(key);
  }

  double number(const std::string& key, double def, double lo = -INFINITY, double hi = INFINITY,
                bool open_lo = false) {
    const toml::node* n = node(key);
    if (!n) return def;
    return check_number(key, *n, lo, hi, open_lo);
  }
  double required_number(const std::string& key, double lo = -INFINITY, double hi = INFINITY,
                         bool open_lo = false) {
    const toml::node* n = node(key);
    if (!n) fail(key, "nothing", "a number (this field is required)");
    return check_number(key, *n, lo, hi, open_lo);
  }
  // An integer lo..hi (hi unbounded by default).
  std::size_t count(const std::string& key, std::size_t def, std::size_t lo = 0,
                    std::size_t hi = kNoLimit) {
    const toml::node* n = node(key);
    if (!n) return def;
    return check_count(key, *n, lo, hi);
  }
  std::size_t required_count(const std::string& key, std::size_t lo = 0,
                             std::size_t hi = kNoLimit) {
    const toml::node* n = node(key);
    if (!n) fail(key, "nothing", "an integer (this field is required)");
    return check_count(key, *n, lo, hi);
  }
  bool boolean(const std::string& key, bool def) {
    const toml::node* n = node(key);
    if (!n) return def;
    if (!n->is_boolean()) fail(key, show(*n), "true or false");
    return *n->value<bool>();
  }
  std::string string(const std::string& key, const std::string& def) {
    const toml::node* n = node(key);
    if (!n) return def;
    if (!n->is_string()) fail(key, show(*n), "a string");
    return *n->value<std::string>();
  }
  std::string required_string(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) fail(key, "nothing", "a string (this field is required)");
    return string(key, "");
  }
  // One of `allowed`; returns its index.
  std::size_t choice(const std::string& key, const std::vector<std::string>& allowed,
                     std::size_t def) {
    const toml::node* n = node(key);
    if (!n) return def;
    const std::string v = n->is_string() ? *n->value<std::string>() : std::string();
    for (std::size_t i = 0; i < allowed.size(); ++i)
      if (v == allowed[i]) return i;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
    fail(key, show(*n), "one of " + list);
  }
  // One of `allowed` by name, `def` when absent.
  std::string one_of(const std::string& key, const std::vector<std::string>& allowed,
                     const std::string& def) {
    return has(key) ? allowed[choice(key, allowed, 0)] : def;
  }
  // An array of numbers; `size` 0 accepts any length.
  std::vector<double> numbers(const std::string& key, const std::vector<double>& def,
                              std::size_t size = 0) {
    const toml::node* n = node(key);
    if (!n) return def;
    const toml::array* a = n->as_array();
    const std::string what = size ? "an array of " + std::to_string(size) + " numbers"
                                  : "an array of numbers";
    if (!a || (size && a->size() != size)) fail(key, show(*n), what);
    std::vector<double> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const toml::node& e = *a->get(i);
      if (!e.is_number()) fail(key, show(*n), what);
      const double v = *e.value<double>();
      // nan and inf are valid TOML floats: no field of a spec means them.
      if (!std::isfinite(v)) fail(key + "[" + std::to_string(i) + "]", show(e), "a finite number");
      out.push_back(v);
    }
    return out;
  }
  const toml::table* table(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) return nullptr;
    if (!n->is_table()) fail(key, show(*n), "a table");
    return n->as_table();
  }
  const toml::array* array(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) return nullptr;
    if (!n->is_array()) fail(key, show(*n), "an array");
    return n->as_array();
  }
  // Rejects, before anything is read, keys outside `allowed` (listing them all), so a typo is the
  // first error even where a required field would be missing; finish() still runs at the end.
  void allow(std::initializer_list<std::string_view> allowed) const {
    std::set<std::string, std::less<>> sorted;
    for (std::string_view k : allowed) sorted.emplace(k);
    std::string known;
    for (const auto& k : sorted) known += (known.empty() ? "" : ", ") + k;
    for (const auto& [k, v] : t_)
      if (!sorted.count(k.str()))
        throw Error(ErrorCode::kInvalidSpec, source_ + ": field '" + field(std::string(k.str())) +
                                                 "': unknown key; allowed here: " + known);
  }
  // Rejects keys that no getter asked for.
  void finish() const {
    std::string known;
    for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
    for (const auto& [k, v] : t_)
      if (!used_.count(std::string(k.str())))
        throw Error(ErrorCode::kInvalidSpec,
                    source_ + ": field '" + field(std::string(k.str())) + "': unknown key" +
                        (known.empty() ? "" : "; allowed here: " + known));
  }
  const std::string& path() const { return path_; }
  const std::string& source() const { return source_; }

 private:
  std::size_t check_count(const std::string& key, const toml::node& n, std::size_t lo,
                          std::size_t hi) {
    const auto v = n.value<std::int64_t>();
    if (!n.is_integer() || !v || *v < static_cast<std::int64_t>(lo) ||
        static_cast<std::uint64_t>(*v) > hi)
      fail(key, show(n),
           hi == kNoLimit ? "an integer >= " + std::to_string(lo)
                          : "an integer " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<std::size_t>(*v);
  }
  double check_number(const std::string& key, const toml::node& n, double lo, double hi,
                      bool open_lo) {
    if (!n.is_number()) fail(key, show(n), "a number");
    const double v = *n.value<double>();
    const bool low_ok = open_lo ? v > lo : v >= lo;
    if (!std::isfinite(v) || !low_ok || v > hi) {
      std::string range = "a finite number";
      if (std::isfinite(lo)) range += std::string(open_lo ? " > " : " >= ") + std::to_string(lo);
      if (std::isfinite(hi)) range += " <= " + std::to_string(hi);
      fail(key, show(n), range);
    }
    return v;
  }

  const toml::table& t_;
  std::string path_, source_;
  std::set<std::string> used_;
};

namespace detail {
using hjb::Fields;  // the spec readers' spelling
}  // namespace detail

}  // namespace hjtab::hjb
