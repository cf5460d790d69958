// The Proposition 1 section of `hjtab report`: per Delta, a cloud of that horizon from the table's
// stored model (hjb::make_table_cloud) next to the table, the runtime controller on it, and the
// closed loops of hjb::report::closed_loop_run from the same starts.
#include "report_closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/report/closed_loop.hpp"
#include "hjtab/hjb/report/errors.hpp"
#include "hjtab/hjb/situation_cloud.hpp"
#include "hjtab/hjt_controller.h"
#include "hjtab/hjt_layout.h"
#include "hjtab/hjtab.h"

namespace hjtab::cli {
namespace {

using nlohmann::json;
namespace rep = hjb::report;

// The target of situation k: the spec's problem.target with its "problem.target.*" sweep values.
bool stored_target(const json& spec, const std::vector<double>& params, std::vector<double>& center,
                   double& radius) {
  if (!spec.contains("problem") || !spec["problem"].is_object()) return false;
  const json p = spec["problem"];
  if (p.value("kind", std::string()) != "minimum_time" || !p.contains("target")) return false;
  const json t = p["target"];
  if (!t.is_object() || !t.contains("center") || !t["center"].is_array()) return false;
  center = t["center"].get<std::vector<double>>();
  radius = t.value("radius", 0.0);
  const json sweeps = spec.value("sweep", json::array());
  for (std::size_t j = 0; sweeps.is_array() && j < sweeps.size() && j < params.size(); ++j) {
    const std::string key = sweeps[j].is_object() ? sweeps[j].value("key", "") : "";
    if (key == "problem.target.radius") radius = params[j];
    const std::string c = "problem.target.center[";
    if (key.rfind(c, 0) == 0) {
      const std::size_t i = std::stoul(key.substr(c.size()));
      if (i < center.size()) center[i] = params[j];
    }
  }
  return radius > 0;
}

struct Opened {
  hjt_table* table = nullptr;
  hjt_controller* ctrl = nullptr;
  ~Opened() {
    hjt_controller_destroy(ctrl);
    hjt_close(table);
  }
};

json run_json(const rep::ClosedLoopRun& r) {
  return {{"start", r.start},         {"value0", r.value0},
          {"cost", r.cost},           {"ratio", r.value0 > 0 ? json(r.cost / r.value0) : json()},
          {"reached", r.reached},     {"steps", r.step_costs.size()},
          {"step_costs", r.step_costs}, {"value_drops", r.value_drops}};
}

}  // namespace

json closed_loop_section(const std::string& source, const TableSet& set, const ClosedLoopArgs& a,
                         const std::string& scratch,
                         const std::function<void(const std::string&)>& progress) {
  const json spec = json::parse(set.metadata_json, nullptr, false);
  json out = {{"situation", a.situation}, {"rows", json::array()}, {"runs", json::array()}};
  if (a.situation >= set.size())
    throw Error(ErrorCode::kInvalidArgument, "--closed-loop-situation " + std::to_string(a.situation) +
                                                 ": " + source + " has " + std::to_string(set.size()) +
                                                 " situations");
  const std::vector<double>& params = set.parameters(a.situation);
  std::optional<std::vector<hjb::AnyModel>> models;
  if (spec.is_object()) models = hjb::situation_models(set.metadata_json, {params}, source);
  std::vector<double> center;
  double radius = 0;
  if (!models || !stored_target(spec, params, center, radius)) {
    out["note"] = "the metadata holds no minimum-time build spec ([model], [problem] with a target): "
                  "closed-loop study skipped";
    return out;
  }
  const std::size_t n = set.grid().ndim();
  std::vector<double> starts = a.starts;
  if (starts.size() % n != 0)
    throw Error(ErrorCode::kInvalidArgument, "--closed-loop-starts: " + std::to_string(starts.size()) +
                                                 " numbers are not whole states of " + std::to_string(n));
  if (starts.empty()) {  // random starts in the box, off the target
    const std::vector<double> pool = rep::random_points(set.grid(), 50 * a.runs, a.seed + 2);
    for (std::size_t i = 0; i < pool.size() / n && starts.size() < a.runs * n; ++i) {
      double d = 0;
      for (std::size_t k = 0; k < center.size(); ++k) d += std::pow(pool[i * n + k] - center[k], 2);
      if (std::sqrt(d) > 2 * radius) starts.insert(starts.end(), &pool[i * n], &pool[i * n] + n);
    }
  }
  std::vector<std::size_t> levels = a.levels;
  const json so = spec.value("solver_options", json::object());
  if (levels.empty() && so.is_object() && so.contains("controls") && so["controls"].is_array())
    for (const json& c : so["controls"])
      if (c.is_number_unsigned()) levels.push_back(c.get<std::size_t>());
  if (levels.empty())
    throw Error(ErrorCode::kInvalidArgument,
                source + ": the spec names no solver controls; give --closed-loop-levels, e.g. 3,9");
  out["model"] = spec["model"];
  out["target"] = {{"center", center}, {"radius", radius}};
  out["levels"] = levels;
  out["starts"] = starts.size() / n;
  std::filesystem::create_directories(scratch);
  const std::filesystem::path tmp = std::filesystem::path(scratch) / "closed_loop_cloud.hjt";
  for (const double delta : a.deltas) {
    progress("closed loop: Delta = " + std::to_string(delta) + " s, " + std::to_string(starts.size() / n) +
             " starts");
    hjb::CloudOptions co;
    co.horizon = delta;
    co.levels = levels;
    auto sections = formats::table_set_sections(set, {formats::ValueType::kFloat64, "report --closed-loop"});
    formats::HjtSection c;
    c.type = HJT_SECTION_CLOUD;
    c.codec = HJT_CODEC_NONE;
    c.payload = hjb::make_table_cloud(set.metadata_json, {params}, {set.grid().axes(), {}}, "", co, source);
    sections.push_back(std::move(c));
    formats::write_container(tmp, sections);
    Opened h;
    hjt_status st;
    h.table = hjt_open(tmp.c_str(), &st);
    if (!h.table) throw Error(ErrorCode::kIo, tmp.string() + ": " + hjt_status_message(st));
    hjt_controller_options o;
    hjt_controller_default_options(&o);
    o.situation = static_cast<std::uint32_t>(a.situation);
    h.ctrl = hjt_controller_create(h.table, &o, &st);
    if (!h.ctrl) throw Error(ErrorCode::kIo, tmp.string() + ": controller: " + hjt_status_message(st));
    hjt_cloud_info info;
    hjt_controller_cloud(h.ctrl, &info);
    const auto controller = [&](const std::vector<double>& x) {
      hjt_asmpc_out r;
      const hjt_status s = hjt_asmpc_step(h.ctrl, x.data(), &r);
      if (s < 0) throw Error(ErrorCode::kIo, std::string("closed loop: AS-MPC step: ") + hjt_status_message(s));
      return std::vector<double>(r.controls, r.controls + info.segment_count * info.control_dim);
    };
    const auto value = [&](const std::vector<double>& x) {
      double v = 0;
      const hjt_status s = hjt_value(h.table, o.situation, x.data(), &v);
      if (s < 0) throw Error(ErrorCode::kIo, std::string("closed loop: value: ") + hjt_status_message(s));
      return v;
    };
    rep::ClosedLoopOptions lo;
    lo.delta = delta;
    lo.target_center = center;
    lo.target_radius = radius;
    std::vector<rep::ClosedLoopRun> runs;
    for (std::size_t i = 0; i < starts.size() / n; ++i) {
      const std::vector<double> x0(&starts[i * n], &starts[i * n] + n);
      lo.max_time = a.max_time > 0 ? a.max_time : 3 * value(x0) + 10;
      runs.push_back(rep::closed_loop_run(models->front(), controller, value, x0, lo));
    }
    const rep::ClosedLoopSummary s = rep::summarize(delta, runs);
    out["rows"].push_back({{"delta", delta},
                           {"cloud_points", info.point_count},
                           {"runs", s.runs},
                           {"reached", s.reached},
                           {"mean_ratio", s.mean_ratio},
                           {"min_ratio", s.min_ratio},
                           {"max_ratio", s.max_ratio},
                           {"mean_step_gap", s.mean_step_gap}});
    json rj = json::array();
    for (const auto& r : runs) rj.push_back(run_json(r));
    out["runs"].push_back({{"delta", delta}, {"runs", rj}});
  }
  std::filesystem::remove(tmp);
  return out;
}

}  // namespace hjtab::cli
