// The decision row of the error budget: each table of a situation gets the same cloud (from the
// stored model, hjb::make_table_cloud) in a temporary .hjt, the runtime's AS-MPC step is taken on
// it from the same states, and the argmins and minima are compared pair by pair.
#include "report_decision.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/report/errors.hpp"
#include "hjtab/hjb/report/refine.hpp"
#include "hjtab/hjb/situation_cloud.hpp"
#include "hjtab/hjt_controller.h"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"

namespace hjtab::cli {
namespace {

using nlohmann::json;
namespace rep = hjb::report;

struct Step {
  std::uint32_t point = 0, cloud = 0;
  double j = 0;
  bool ok = false;
};

// One table with the cloud next to it, opened by the runtime, stepped from every state.
class Stepper {
 public:
  Stepper(const std::filesystem::path& path, const TableSet& one, const std::vector<unsigned char>& cloud) {
    auto sections = formats::table_set_sections(one, {formats::ValueType::kFloat64, "report budget"});
    formats::HjtSection c;
    c.type = HJT_SECTION_CLOUD;
    c.codec = HJT_CODEC_NONE;
    c.payload = cloud;
    sections.push_back(std::move(c));
    formats::write_container(path, sections);
    hjt_status st;
    table_ = hjt_open(path.c_str(), &st);
    std::filesystem::remove(path);  // the runtime holds its own copy of the bytes or the mapping
    if (!table_) throw Error(ErrorCode::kIo, path.string() + ": " + hjt_status_message(st));
    hjt_controller_options o;
    hjt_controller_default_options(&o);
    ctrl_ = hjt_controller_create(table_, &o, &st);
    if (!ctrl_) throw Error(ErrorCode::kIo, path.string() + ": controller: " + hjt_status_message(st));
  }
  ~Stepper() {
    hjt_controller_destroy(ctrl_);
    hjt_close(table_);
  }
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;
  Step step(const double* x) const {
    hjt_asmpc_out r;
    Step s;
    s.ok = hjt_asmpc_step(ctrl_, x, &r) >= 0 && std::isfinite(r.value);
    s.point = r.point, s.cloud = r.cloud, s.j = r.value;
    return s;
  }
  double value(const double* x) const {
    double v = NAN;
    return hjt_controller_value(ctrl_, x, &v) >= 0 ? v : NAN;
  }

 private:
  hjt_table* table_ = nullptr;
  hjt_controller* ctrl_ = nullptr;
};

TableSet one_situation(const TableSet& set, std::size_t k, const Table& t) {
  TableSet s(t.grid, set.parameter_names());
  s.add(set.parameters(k), t);
  s.metadata_json = set.metadata_json;
  s.outside_slope = set.outside_slope;
  return s;
}

std::vector<std::size_t> cloud_levels(const std::string& source, const TableSet& set, const DecisionArgs& a) {
  if (!a.levels.empty()) return a.levels;
  std::vector<std::size_t> levels;
  const json spec = json::parse(set.metadata_json, nullptr, false);
  const json so = spec.is_object() ? spec.value("solver_options", json::object()) : json::object();
  if (so.is_object() && so.contains("controls") && so["controls"].is_array())
    for (const json& c : so["controls"])
      if (c.is_number_unsigned()) levels.push_back(c.get<std::size_t>());
  if (levels.empty())
    throw Error(ErrorCode::kInvalidArgument,
                source + ": the spec names no solver controls; give --decision-levels, e.g. 3,9");
  return levels;
}

// The file's record of situation k when it is stored lossy (else null).
json lossy_record(const json& file_compression, std::size_t k) {
  if (!file_compression.is_array()) return nullptr;
  for (const auto& e : file_compression)
    if (e.is_object() && e.value("situation", std::size_t(-1)) == k) {
      const std::string codec = e.value("codec", std::string());
      return codec.empty() || codec == "lossless" ? json(nullptr) : e;
    }
  return nullptr;
}

json pair_json(const char* a, const char* b, const std::vector<Step>& sa, const std::vector<Step>& sb,
               const std::vector<std::size_t>& used) {
  std::size_t changed = 0;
  double dmax = 0, dsum = 0;
  for (std::size_t i : used) {
    if (sa[i].point != sb[i].point || sa[i].cloud != sb[i].cloud) ++changed;
    const double d = std::abs(sa[i].j - sb[i].j);
    dmax = std::max(dmax, d);
    dsum += d;
  }
  const double n = static_cast<double>(used.size());
  return {{"a", a},
          {"b", b},
          {"changed", changed},
          {"rate", used.empty() ? json(nullptr) : json(double(changed) / n)},
          {"dj_max", used.empty() ? json(nullptr) : json(dmax)},
          {"dj_mean", used.empty() ? json(nullptr) : json(dsum / n)}};
}

}  // namespace

json decision_section(const std::string& source, const TableSet& set, const json& file_compression,
                      const json& budget_rows, const std::map<std::size_t, Table>& fine,
                      const DecisionArgs& a, const std::string& scratch,
                      const std::function<void(const std::string&)>& progress) {
  json out = json::array();
  const json spec = json::parse(set.metadata_json, nullptr, false);
  if (!spec.is_object() || !spec.contains("model") || !spec["model"].is_object()) return out;
  hjb::CloudOptions co;
  co.horizon = a.horizon;
  co.levels = cloud_levels(source, set, a);
  const std::size_t n = set.grid().ndim();
  const std::vector<double> states = rep::random_points(set.grid(), a.states, a.seed + 3);
  std::filesystem::create_directories(scratch);
  const std::filesystem::path tmp = std::filesystem::path(scratch) / "budget_decision.hjt";
  for (std::size_t k = 0; k < set.size(); ++k) {
    progress("budget: AS-MPC decisions of situation " + std::to_string(k + 1) + "/" +
             std::to_string(set.size()) + " (" + std::to_string(a.states) + " states)");
    const std::vector<unsigned char> cloud =
        hjb::make_table_cloud(set.metadata_json, {set.parameters(k)}, {set.grid().axes(), {}}, "",
                              co, source);
    json row = {{"situation", k}, {"horizon", a.horizon}, {"levels", co.levels}, {"tables", json::object()}};
    // raw and compressed
    const json lossy = lossy_record(file_compression, k);
    std::optional<Table> raw, comp;
    if (lossy.is_null()) {
      raw = set.table(k);
      row["tables"]["raw"] = "as stored in the file";
      const std::vector<double>& v = raw->values;
      compress::EncodeOptions o;
      o.codec = compress::parse_codec(a.codec);
      const json& solve = budget_rows.is_array() && k < budget_rows.size() ? budget_rows[k]["solve"] : json();
      std::string why;
      if (solve.is_object() && solve.contains("estimate") && solve["estimate"].get<double>() > 0) {
        o.tolerance = a.tol_fraction * solve["estimate"].get<double>();
        why = std::to_string(a.tol_fraction) + " x the solve-error estimate (as --tol auto)";
      } else {
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        o.tolerance = a.tol_relative * std::max(*hi - *lo, 1e-300);
        why = std::to_string(a.tol_relative) + " x the value range (no solve-error estimate)";
      }
      const compress::Encoded e = compress::encode(set.grid(), v, o);
      comp = Table{set.grid(), compress::decode(set.grid(), e.codec_id, e.payload), set.table(k).metadata_json};
      row["tables"]["compressed"] = std::string(compress::codec_name(e.codec)) + " at tolerance " +
                                    std::to_string(e.tolerance) + " = " + why;
      row["compressed_tolerance"] = e.tolerance;
    } else {
      comp = set.table(k);
      row["tables"]["compressed"] = "as stored in the file (" + lossy["codec"].get<std::string>() + ")";
      row["compressed_tolerance"] = lossy["tolerance"];
      progress("budget: the file stores situation " + std::to_string(k + 1) +
               " lossy: its raw table solved again (" + std::to_string(set.grid().size()) + " nodes)");
      try {
        raw = rep::solve_on_grid(set, k, set.grid());
        row["tables"]["raw"] = "solved again from the stored spec on the table's grid";
      } catch (const Error& err) {
        row["tables"]["raw"] = nullptr;
        row["note"] = std::string("no raw table: ") + err.what();
      }
    }
    const auto it = fine.find(k);
    row["tables"]["exact"] = it == fine.end() ? json(nullptr)
                                              : json("the interpolation study's refined solve (" +
                                                     std::to_string(it->second.grid.size()) + " nodes)");
    // Every table stepped from every state; a state counts when the raw (else the compressed)
    // table's value there is positive and finite (off the target) and every step succeeded.
    std::vector<std::pair<const char*, std::vector<Step>>> steps;
    std::vector<double> v_gate(a.states, NAN);
    const auto run = [&](const char* name, const Table& t, bool gate) {
      const Stepper s(tmp, one_situation(set, k, t), cloud);
      std::vector<Step> r(a.states);
      for (std::size_t i = 0; i < a.states; ++i) {
        r[i] = s.step(&states[i * n]);
        if (gate) v_gate[i] = s.value(&states[i * n]);
      }
      steps.emplace_back(name, std::move(r));
    };
    if (it != fine.end()) run("exact", it->second, false);
    if (raw) run("raw", *raw, true);
    run("compressed", *comp, !raw);
    std::vector<std::size_t> used;
    for (std::size_t i = 0; i < a.states; ++i) {
      bool ok = std::isfinite(v_gate[i]) && v_gate[i] > 0;
      for (const auto& s : steps) ok = ok && s.second[i].ok;
      if (ok) used.push_back(i);
    }
    row["states_sampled"] = a.states;
    row["states_used"] = used.size();
    const auto find = [&](const char* name) -> const std::vector<Step>* {
      for (const auto& s : steps)
        if (std::string(s.first) == name) return &s.second;
      return nullptr;
    };
    json pairs = json::array();
    for (const auto& [pa, pb] : {std::pair{"raw", "exact"}, {"compressed", "exact"}, {"compressed", "raw"}})
      if (find(pa) && find(pb)) pairs.push_back(pair_json(pa, pb, *find(pa), *find(pb), used));
    row["pairs"] = pairs;
    out.push_back(row);
  }
  return out;
}

}  // namespace hjtab::cli
