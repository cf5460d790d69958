// Scenario tables: the [table] spec solved with hjb, plus the controller's CLOUD section, cached
// by a hash of the spec text and the cloud options so test cases and reruns solve once.
#include <chrono>
#include <cstdio>

#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/spec.hpp"
#include "hjtab/sim/simulate.hpp"

namespace hjtab::sim {

std::filesystem::path prepare_table(const Scenario& sc, const std::filesystem::path& dir,
                                    bool quiet, double* seconds) {
  namespace fs = std::filesystem;
  if (seconds) *seconds = 0;
  const hjb::BuildPlan plan = hjb::plan_build(sc.table_toml, sc.source.string() + " [table]");
  std::string key = sc.table_toml + "\ncloud " + std::to_string(sc.horizon);
  for (auto l : sc.levels) key += " " + std::to_string(l);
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
  hjb::CloudOptions co;
  co.horizon = sc.horizon;
  co.levels = sc.levels;
  std::vector<unsigned char> cloud;
  if (sc.model == "unicycle") {
    hjb::Unicycle m;
    m.vmin = sc.umin, m.vmax = sc.umax, m.wmax = sc.rmax;
    cloud = hjb::make_cloud_section(m, co);
  } else {
    hjb::AuvKinematic m;  // the cloud is current-free (SE(2)); the current acts on the plant
    m.umin = sc.umin, m.umax = sc.umax, m.rmax = sc.rmax;
    cloud = hjb::make_cloud_section(m, co);
  }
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
