// `hjtab report TABLE.hjt -o DIR`: the error-bound report (seed section IV-B): attainable-set
// Hausdorff distances vs Prop. 2, interpolation vs Prop. 3, compression errors, solver convergence.
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt.hpp"
#include "report_budget.hpp"
#include "report_render.hpp"
#include "report_sections.hpp"

namespace hjtab::cli {
namespace {

using nlohmann::json;

void run_report(const ReportArgs& a) {
  formats::check_output_dir(a.out);  // before the studies, which take minutes
  const Progress progress(a.quiet);
  progress("reading " + a.in);
  const TableSet set = formats::read_hjt(a.in);
  if (set.size() == 0) throw Error(ErrorCode::kFormat, a.in + ": no situations to report on");
  const json file_meta = json::parse(formats::read_metadata_text(a.in), nullptr, false);
  json r = {{"table", a.in},
            {"grid_nodes", set.grid().size()},
            {"situations", set.size()},
            {"parameter_names", set.parameter_names()}};
  const ReportModel model = resolve_model(set, a);  // before the studies: --model/--set errors
  r["model"] = model.name;
  json skipped = json::array();
  if (model.built) {
    r["attainable"] = attainable_section(set, a, model, progress);
  } else {
    const std::string why =
        model.custom ? "a custom model (name = \"custom\"): the report's model studies take "
                       "built-in models only for now (--model NAME studies a built-in instead)"
                     : "no [model] spec in the metadata and no --model NAME [--set key=value ...]";
    r["attainable"] = {{"note", why + ": attainable-set study skipped"}, {"rows", json::array()}};
    skipped.push_back({{"section", "attainable sets"}, {"reason", why}});
    skipped.push_back({{"section", "attainable-set clouds of the value figure"}, {"reason", why}});
  }
  r["value_slice"] = value_slice(set, a, model);
  json refinement = json::array();
  std::map<std::size_t, Table> fine_tables;
  r["interpolation"] = interpolation_section(set, a, progress, refinement, fine_tables);
  if (r["interpolation"]["situations"].empty())
    skipped.push_back({{"section", "interpolation and grid refinement"},
                       {"reason", r["interpolation"]["note"]}});
  r["compression"] = compression_section(set, file_meta, a, progress);
  r["convergence"] = {{"situations", convergence_section(set)}, {"refinement", refinement}};
  if (r["convergence"]["situations"].empty())
    skipped.push_back({{"section", "solver convergence"},
                       {"reason", "the metadata holds no residual history (not solved by hjtab build)"}});
  r["budget"] = budget_section(set, r, [&progress](const std::string& m) { progress(m); });
  {
    DecisionArgs d = a.decision;
    if (!(d.horizon > 0)) d.horizon = *std::max_element(a.horizons.begin(), a.horizons.end());
    d.codec = a.codec, d.tol_relative = a.tol, d.seed = a.seed;
    const json fc = file_meta.is_object() && file_meta.contains("compression") &&
                            file_meta["compression"].is_object()
                        ? file_meta["compression"].value("situations", json())
                        : json();
    json dec = json::array();
    std::string why = "the metadata holds no [model] spec to make a cloud from";
    if (d.states == 0) {
      why = "--decision-states 0";
    } else {
      try {  // a spec without solver controls and no --decision-levels: skipped, with the reason
        dec = decision_section(a.in, set, fc, r["budget"]["situations"], fine_tables, d, a.out,
                               [&progress](const std::string& m) { progress(m); });
      } catch (const Error& err) {
        why = err.what();
      }
    }
    for (const auto& q : dec) r["budget"]["situations"][q["situation"].get<std::size_t>()]["decision"] = q;
    if (dec.empty()) skipped.push_back({{"section", "budget: AS-MPC decisions"}, {"reason", why}});
  }
  if (a.closed_loop) {
    ClosedLoopArgs loop = a.loop;
    loop.seed = a.seed;  // --seed also draws the random starts
    r["closed_loop"] = closed_loop_section(a.in, set, loop, a.out, progress);
    if (r["closed_loop"].contains("note"))
      skipped.push_back({{"section", "closed loop (Proposition 1)"}, {"reason", r["closed_loop"]["note"]}});
  }
  r["skipped"] = skipped;
  progress("writing " + a.out + " (plots by /usr/bin/python3)");
  write_report(a.out, r);
  std::printf("wrote %s/report.md, report.html, report.json\n", a.out.c_str());
  for (const auto& k : skipped)
    std::printf("skipped %s: %s\n", k["section"].get<std::string>().c_str(),
                k["reason"].get<std::string>().c_str());
}

void register_report(CLI::App& app, Action& action) {
  auto* cmd = app.add_subcommand(
      "report",
      "Error-bound report of a .hjt: attainable sets, interpolation, compression, convergence");
  auto a = std::make_shared<ReportArgs>();
  cmd->add_option("input", a->in, "input .hjt file")->required();
  cmd->add_option("-o,--output", a->out, "output folder (created)")->required();
  cmd->add_option("--points", a->points, "random off-grid points per study (default 2000)");
  cmd->add_option("--refine", a->refine,
                  "refinement factor of the reference solve (default 2; < 2: none)");
  cmd->add_option("--refine-situations", a->refine_situations,
                  "situations solved again finer (default 1)");
  cmd->add_option("--max-refined-nodes", a->max_refined_nodes,
                  "skip the finer solve above this size (300000)");
  cmd->add_option("--codec", a->codec, "codec of the compression study (default tiled)");
  cmd->add_option("--tol", a->tol,
                  "compression tolerance, relative to the value range (default 1e-3)");
  cmd->add_option("--horizons", a->horizons, "Delta values of the attainable-set study [s]")
      ->delimiter(',');
  cmd->add_option("--levels", a->levels, "Omega_eps levels per control axis (default 2,3,5,9)")
      ->delimiter(',');
  cmd->add_option("--reference-levels", a->reference_levels,
                  "reference constant controls per axis (default 17)");
  cmd->add_option("--reference-sequences", a->reference_sequences,
                  "reference random switching sequences (20000)");
  cmd->add_option("--reference-switches", a->reference_switches,
                  "switches of those sequences (default 3)");
  cmd->add_option("--state", a->state,
                  "state of the value/attainable-set figure (default: grid centre)")
      ->delimiter(',');
  cmd->add_option("--seed", a->seed, "random seed (default 1)");
  cmd->add_option("--model", a->model,
                  "model of the attainable-set study when the metadata has no [model] spec "
                  "(a converted table), e.g. unicycle");
  cmd->add_option("--set", a->sets, "model parameter key=value over the stored or --model "
                                    "defaults (repeatable), e.g. --set vmax=2");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress lines");
  cmd->add_option("--decision-states", a->decision.states,
                  "budget: sampled states of the AS-MPC decision comparison (default 200; 0: none)");
  cmd->add_option("--decision-horizon", a->decision.horizon,
                  "budget: Delta of that comparison's cloud [s] (default: the largest --horizons)");
  cmd->add_option("--decision-levels", a->decision.levels,
                  "budget: its cloud levels per control axis (default: the spec's solver controls)")
      ->delimiter(',');
  cmd->add_option("--tol-fraction", a->decision.tol_fraction,
                  "budget: an uncompressed table is compressed at this x its solve-error estimate "
                  "for the decision comparison, as compress --tol auto (default 0.1)");
  cmd->add_flag("--closed-loop", a->closed_loop,
                "add the Proposition 1 section: closed-loop AS-MPC cost vs V(x0) per Delta");
  cmd->add_option("--closed-loop-deltas", a->loop.deltas, "horizons Delta [s] (default 1,0.5,0.25,0.125)")
      ->delimiter(',');
  cmd->add_option("--closed-loop-starts", a->loop.starts,
                  "start states, flattened (x,y,psi,x,y,psi,...; default: --closed-loop-runs random)")
      ->delimiter(',');
  cmd->add_option("--closed-loop-runs", a->loop.runs, "random starts when none are given (default 5)");
  cmd->add_option("--closed-loop-levels", a->loop.levels,
                  "cloud levels per control axis (default: the spec's solver controls)")
      ->delimiter(',');
  cmd->add_option("--closed-loop-situation", a->loop.situation, "situation flown (default 0)");
  cmd->callback([&action, a] { action = [a] { run_report(*a); }; });
}

const CommandRegistrar registrar{"report", register_report};

}  // namespace
}  // namespace hjtab::cli
