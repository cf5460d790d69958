// Step 1 of a build: the spec file planned, and a level-set plan with kept times turned into one
// situation per (situation, time), each its own checkpoint, so --resume works per time as well.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "hjtab/error.hpp"
#include "hjtab/pipeline/build.hpp"

namespace hjtab::pipeline {

hjb::BuildPlan plan_file(const std::string& spec_path, const std::vector<std::string>& overrides,
                         double max_memory_bytes) {
  std::ifstream in(spec_path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, spec_path + ": cannot read the spec file");
  std::ostringstream text;
  text << in.rdbuf();
  return hjb::plan_build(text.str(), spec_path, overrides, max_memory_bytes);
}

TimedPlan time_axis_plan(const hjb::BuildPlan& plan) {
  std::vector<double> times;
  for (std::size_t k = 0; k < plan.situations.size(); ++k) {
    const std::vector<double> t =
        hjb::levelset::situation_output_times(plan.situations[k].toml, plan.source);
    if (k == 0) times = t;
    if (t != times)
      throw Error(ErrorCode::kInvalidSpec,
                  plan.source + ": field 'levelset.output_times': situation " +
                      std::to_string(k + 1) +
                      " keeps other times than situation 1; a time axis needs the same times in "
                      "every situation (sweep final_time without output_times)");
  }
  TimedPlan timed{plan, times.empty() ? 1 : times.size()};
  if (times.empty()) return timed;
  const std::size_t nt = times.size();
  if (plan.situations.size() * nt > hjb::kMaxSituations)
    throw Error(ErrorCode::kInvalidSpec, plan.source + ": the sweeps times the " +
                                             std::to_string(nt) + " output times exceed " +
                                             std::to_string(hjb::kMaxSituations) + " situations");
  timed.plan.parameter_names.push_back("t");
  timed.plan.situations.clear();
  for (const hjb::SituationSpec& s : plan.situations)
    for (double t : times) {
      hjb::SituationSpec e = s;
      e.parameters.push_back(t);
      char tag[64];
      std::snprintf(tag, sizeof tag, "\n# output time %.17g\n", t);
      e.hash = hjb::fnv1a64(s.toml + tag);  // one checkpoint per kept time
      timed.plan.situations.push_back(std::move(e));
    }
  return timed;
}

}  // namespace hjtab::pipeline
