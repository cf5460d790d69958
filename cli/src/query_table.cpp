// Situation choice and values for query and trajectory (see query_table.hpp).
#include "query_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>

#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/formats/text_checks.hpp"

namespace hjtab::cli {
namespace {

Error bad(const std::string& what) { return Error(ErrorCode::kInvalidArgument, what); }

// The shortest text that reads back as v.
std::string num(double v) {
  char b[40];
  for (int digits : {6, 10, 15, 17}) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

bool same(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); }

std::string range_text(std::uint32_t n) {
  return n == 1 ? "index 0" : "indices 0 to " + std::to_string(n - 1);
}

// "a=1,b=2" into names and values, every name one the file stores.
void parse_assignments(const HjtFile& f, const std::string& spec, std::vector<std::size_t>& which,
                       std::vector<double>& values) {
  std::string list;
  for (const auto& n : f.names) list += (list.empty() ? "" : ", ") + n;
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t end = std::min(spec.find(',', start), spec.size());
    std::string item = spec.substr(start, end - start);
    item.erase(std::remove(item.begin(), item.end(), ' '), item.end());  // "a=1, b=2" too
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos)
      throw bad("--situation '" + formats::printable(spec) + "': '" + formats::printable(item) +
                "' is neither an index nor name=value (parameters: " +
                (list.empty() ? "none" : list) + ")");
    const std::string name = item.substr(0, eq), text = item.substr(eq + 1);
    const auto it = std::find(f.names.begin(), f.names.end(), name);
    if (it == f.names.end())
      throw bad("--situation: '" + formats::printable(name) + "' is not a parameter of " + f.path +
                " (" + (list.empty() ? "it has none" : "its parameters: " + list) + ")");
    char* stop = nullptr;
    const double v = std::strtod(text.c_str(), &stop);
    if (text.empty() || *stop != '\0' || !std::isfinite(v))
      throw bad("--situation: " + name + "='" + formats::printable(text) + "' is not a number");
    which.push_back(static_cast<std::size_t>(it - f.names.begin()));
    values.push_back(v);
    start = end + 1;
  }
}

// Why name=value matches no situation: the stored values around it (query does not interpolate).
std::string between(const HjtFile& f, std::size_t j, double v) {
  double below = -std::numeric_limits<double>::infinity(), above = -below;
  for (const auto& p : f.params) {
    if (p[j] < v) below = std::max(below, p[j]);
    if (p[j] > v) above = std::min(above, p[j]);
  }
  const std::string name = f.names[j] + "=" + num(v);
  if (std::isfinite(below) && std::isfinite(above))
    return name + " lies between the stored " + f.names[j] + "=" + num(below) + " and " +
           f.names[j] + "=" + num(above);
  return name + " lies outside the stored values; the nearest is " + f.names[j] + "=" +
         num(std::isfinite(below) ? below : above);
}

}  // namespace

HjtFile::HjtFile(const std::string& p) : path(p), handle(formats::open_hjt(p)) {
  hjt_table* t = handle.get();
  std::vector<Axis> axes;
  for (std::uint32_t k = 0; k < hjt_ndim(t); ++k) {
    hjt_axis_info a;
    hjt_axis(t, k, &a);
    axes.push_back({a.name, a.lo, a.hi, a.n, a.periodic != 0, a.unit});
  }
  grid = Grid(std::move(axes));
  for (std::uint32_t j = 0; j < hjt_param_count(t); ++j) names.emplace_back(hjt_param_name(t, j));
  for (std::uint32_t k = 0; k < hjt_situation_count(t); ++k) {
    params.emplace_back(names.size());
    hjt_situation_params(t, k, params.back().data());
  }
  const std::string text = formats::metadata_text(t, path);  // zstd METADATA too
  formats::check_json_depth(text, path + ": METADATA");
  const auto meta = nlohmann::json::parse(text, nullptr, false);
  if (meta.is_object() && meta.contains("metadata")) set_metadata = meta["metadata"].dump();
  const auto sits = meta.is_object() ? meta.value("situations", nlohmann::json::array())
                                     : nlohmann::json::array();
  for (std::uint32_t k = 0; k < count(); ++k)
    situation_metadata.push_back(sits.is_array() && k < sits.size() && sits[k].is_object() &&
                                         sits[k].contains("metadata")
                                     ? sits[k]["metadata"].dump()
                                     : "{}");
}

std::string HjtFile::label(std::uint32_t k) const {
  if (names.empty()) return "situation_" + std::to_string(k);
  std::string s;
  for (std::size_t j = 0; j < names.size(); ++j)
    s += (j ? ";" : "") + names[j] + "=" + num(params[k][j]);
  return s;
}

std::vector<std::uint32_t> pick_situations(const HjtFile& f, const std::string& spec, bool all) {
  const std::uint32_t n = f.count();
  if (all && !spec.empty()) throw bad("give --situation or --all-situations, not both");
  if (all) {
    std::vector<std::uint32_t> every(n);
    for (std::uint32_t k = 0; k < n; ++k) every[k] = k;
    return every;
  }
  if (spec.empty()) {
    if (n == 1) return {0};
    std::string example = f.names.empty() ? "" : " or --situation " + f.label(0);
    std::replace(example.begin(), example.end(), ';', ',');
    throw bad(f.path + " holds " + std::to_string(n) + " situations: pick one with --situation " +
              "INDEX (" + range_text(n) + ")" + example +
              ", or answer every one with --all-situations (see hjtab info)");
  }
  if (spec.find_first_not_of("0123456789") == std::string::npos) {
    const unsigned long long k = spec.size() > 10 ? ~0ULL : std::stoull(spec);
    if (k >= n)
      throw bad("--situation " + spec + ": " + f.path + " has " + std::to_string(n) + " situation" +
                (n == 1 ? "" : "s") + " (" + range_text(n) + ")");
    return {static_cast<std::uint32_t>(k)};
  }
  std::vector<std::size_t> which;
  std::vector<double> values;
  parse_assignments(f, spec, which, values);
  std::vector<std::uint32_t> hits;
  for (std::uint32_t k = 0; k < n; ++k) {
    bool ok = true;
    for (std::size_t i = 0; i < which.size(); ++i)
      ok = ok && same(f.params[k][which[i]], values[i]);
    if (ok) hits.push_back(k);
  }
  if (hits.size() == 1) return hits;
  if (hits.empty()) {
    std::string why;
    for (std::size_t i = 0; i < which.size(); ++i) {
      bool stored = false;
      for (const auto& p : f.params) stored = stored || same(p[which[i]], values[i]);
      if (!stored) why += (why.empty() ? "" : "; ") + between(f, which[i], values[i]);
    }
    if (why.empty()) why = "no situation has all of these values together";
    throw bad("--situation " + formats::printable(spec) + ": " + why +
              " (query does not interpolate between situations: pick a stored one, see hjtab "
              "info)");
  }
  std::string list;
  for (std::size_t i = 0; i < hits.size() && i < 4; ++i)
    list += (i ? ", " : "") + std::to_string(hits[i]) + ": " + f.label(hits[i]);
  throw bad("--situation " + formats::printable(spec) + " matches " + std::to_string(hits.size()) +
            " situations (" + list + (hits.size() > 4 ? ", ..." : "") +
            "): give the other parameters too");
}

SituationValue::SituationValue(const HjtFile& f, std::uint32_t k) : file_(&f), situation_(k) {
  std::vector<double> probe(f.grid.ndim());
  for (std::size_t a = 0; a < probe.size(); ++a) probe[a] = f.grid.axis(a).lo;
  double v = 0.0;
  if (hjt_value(f.handle.get(), k, probe.data(), &v) != HJT_ERR_CODEC) return;
  // An archival codec (zfp, lossless zstd): decoded here, the runtime stays dependency-free.
  for (std::uint32_t i = 0; i < hjt_section_count(f.handle.get()); ++i) {
    hjt_section_view s;
    hjt_section(f.handle.get(), i, &s);
    if (s.type != HJT_SECTION_VALUES || s.situation != k) continue;
    decoded_ = compress::decode(
        f.grid, s.codec,
        {static_cast<const unsigned char*>(s.data), static_cast<std::size_t>(s.length)});
    return;
  }
  throw Error(ErrorCode::kFormat, f.path + ": situation " + std::to_string(k) + " has no values");
}

hjt_status SituationValue::operator()(std::span<const double> x, double* value) const {
  if (decoded_.empty()) return hjt_value(file_->handle.get(), situation_, x.data(), value);
  for (double c : x)
    if (!std::isfinite(c)) return HJT_ERR_ARGUMENT;
  const Location loc = file_->grid.locate(x);
  const double v = file_->grid.interpolate(decoded_, loc);
  if (loc.outside_distance > 0) {
    *value = v + hjt_outside_slope(file_->handle.get()) * loc.outside_distance;
    return HJT_OUTSIDE;
  }
  *value = v;
  return HJT_OK;
}

double SituationValue::value(std::span<const double> x) const {
  double v = 0.0;
  const hjt_status s = (*this)(x, &v);
  if (s < 0)
    throw Error(
        ErrorCode::kInvalidArgument,
        file_->path + ": situation " + std::to_string(situation_) + ": " + hjt_status_message(s));
  return v;
}

hjb::Policy situation_policy(const HjtFile& f, std::uint32_t k) {
  return hjb::policy_from_metadata(f.set_metadata, f.grid, f.names, f.params[k],
                                   f.path + " situation " + std::to_string(k));
}

}  // namespace hjtab::cli
