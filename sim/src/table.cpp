// Scenario tables: the [table] spec solved with hjb, plus the controller's CLOUD section, cached
// by a hash of the spec text and the cloud options so test cases and reruns solve once. The cloud's
// model is the scenario's, as hjb's model reader parsed it from [table.model].
#include <chrono>
#include <cstdio>
#include <type_traits>
#include <variant>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/situation_cloud.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/sim/dynamic_table.hpp"
#include "hjtab/sim/simulate.hpp"

namespace hjtab::sim {

namespace {
hjb::CloudOptions cloud_options(const Scenario& sc) {
  hjb::CloudOptions co;
  co.horizon = sc.horizon;
  co.levels = sc.levels;
  co.ras_steps = sc.ras_steps;
  co.family = cloud_family(sc);  // 6-D tables: a family of clouds over (u, v, r)
  return co;
}

// The table models the controller flies (their plants exist); others are refused.
void check_flown(const Scenario& sc) {
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (!std::is_same_v<M, hjb::Unicycle> && !std::is_same_v<M, hjb::AuvKinematic> &&
                      !std::is_same_v<M, hjb::Auv3dof>)
          throw Error(ErrorCode::kInvalidSpec,
                      sc.source.string() + ": model '" + std::string(M::kName) + "' is not flown");
      },
      sc.model);
}
}  // namespace

std::vector<unsigned char> scenario_cloud(const Scenario& sc) {
  check_flown(sc);
  const hjb::CloudOptions co = cloud_options(sc);
  // A current in [table.model] becomes the cloud's drift (the cloud itself is still-water).
  return std::visit([&](const auto& m) { return hjb::make_cloud_section(m, co); }, sc.model);
}

std::filesystem::path prepare_table(const Scenario& sc, const std::filesystem::path& dir,
                                    bool quiet, double* seconds) {
  namespace fs = std::filesystem;
  if (seconds) *seconds = 0;
  const hjb::BuildPlan plan = hjb::plan_build(sc.table_toml, sc.source.string() + " [table]");
  std::string key = sc.table_toml + "\ncloud " + std::to_string(sc.horizon);
  for (auto l : sc.levels) key += " " + std::to_string(l);
  if (sc.ras_steps > 0) key += " ras " + std::to_string(sc.ras_steps);  // old keys unchanged
  char name[64];
  std::snprintf(name, sizeof name, "table-%016llx.hjt",
                static_cast<unsigned long long>(hjb::fnv1a64(key)));
  const fs::path path = dir / name;
  if (fs::exists(path)) return path;
  fs::create_directories(dir);
  const auto t0 = std::chrono::steady_clock::now();
  TableSet set(plan.grid, plan.parameter_names);
  for (std::size_t k = 0; k < plan.situations.size(); ++k) {
    if (!quiet)
      std::fprintf(stderr, "solving situation %zu/%zu of %s\n", k + 1, plan.situations.size(),
                   sc.source.c_str());
    set.add(plan.situations[k].parameters, hjb::solve_situation(plan, k));
  }
  set.metadata_json = plan.metadata_json;
  set.outside_slope = hjb::set_outside_slope(plan, set);
  std::vector<unsigned char> cloud;
  if (plan.situations.size() > 1) {  // swept currents: each situation's current its drift
    std::vector<std::vector<double>> params;
    for (const auto& p : plan.situations) params.push_back(p.parameters);
    if (const auto models = hjb::situation_models(plan.metadata_json, params, sc.source.string() + " [table]")) {
      check_flown(sc);
      cloud = hjb::make_situation_cloud(*models, cloud_options(sc));
    }
  }
  if (cloud.empty()) cloud = scenario_cloud(sc);
  auto sections =
      formats::table_set_sections(set, {formats::ValueType::kFloat64, "hjtab simulate"});
  formats::HjtSection s;
  s.type = HJT_SECTION_CLOUD;
  s.codec = HJT_CODEC_NONE;
  s.payload = std::move(cloud);
  sections.push_back(std::move(s));
  formats::write_checked_container(path, sections);  // the runtime opens it before the rename
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return path;
}

}  // namespace hjtab::sim
