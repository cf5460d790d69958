// Strict reading of one TOML table: typed getters that name the field, the value found and what
// is allowed, and a final check that rejects unknown keys (typos never pass silently). One reader
// for build specs (hjb/src/spec) and scenario files (sim/src/scenario.cpp), so both refuse alike.
#pragma once
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <toml++/toml.h>
#include <vector>

#include "hjtab/error.hpp"

namespace hjtab::hjb {

class Fields {
 public:
  Fields(const toml::table& table, std::string path, std::string source)
      : t_(table), path_(std::move(path)), source_(std::move(source)) {}

  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void fail(const std::string& key, const std::string& found,
                         const std::string& expected) const {
    throw Error(ErrorCode::kInvalidSpec, source_ + ": field '" + field(key) + "': found " + found +
                                             ", expected " + expected);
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
  std::size_t count(const std::string& key, std::size_t def, std::size_t lo = 0) {
    const toml::node* n = node(key);
    if (!n) return def;
    const auto v = n->value<std::int64_t>();
    if (!n->is_integer() || !v || *v < static_cast<std::int64_t>(lo))
      fail(key, show(*n), "an integer >= " + std::to_string(lo));
    return static_cast<std::size_t>(*v);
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
