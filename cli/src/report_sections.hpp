// The studies of `hjtab report` (cmd_report.cpp): its options, the model they use, and one JSON
// section per study (attainable sets, value slice, interpolation, compression, convergence).
#pragma once
#include <chrono>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hjtab/hjb/model_params.hpp"
#include "hjtab/tables/table.hpp"
#include "report_closed_loop.hpp"
#include "report_decision.hpp"

namespace hjtab::cli {

struct ReportArgs {
  std::string in, out;
  std::size_t points = 2000, refine = 2, refine_situations = 1, bins = 30,
              max_refined_nodes = 300000;
  std::string codec = "tiled";
  double tol = 1e-3;  // relative to each situation's value range
  std::vector<double> horizons{0.25, 0.5, 1.0, 2.0}, state;
  std::vector<std::size_t> levels{2, 3, 5, 9};
  std::size_t reference_levels = 17, reference_sequences = 20000, reference_switches = 3;
  std::uint64_t seed = 1;
  bool quiet = false;
  std::string model;              // --model: for a table whose metadata has no [model] spec
  std::vector<std::string> sets;  // --set key=value: model parameters over the metadata's/--model's
  bool closed_loop = false;       // --closed-loop: the Proposition 1 section
  ClosedLoopArgs loop;
  DecisionArgs decision;          // the budget's AS-MPC decision row (horizon 0: largest --horizons)
};

class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet), start_(std::chrono::steady_clock::now()) {}
  void operator()(const std::string& line) const {
    if (quiet_) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "report [%7.1f s] %s\n", s, line.c_str());
  }

 private:
  bool quiet_;
  std::chrono::steady_clock::time_point start_;
};

// The model the studies use and where its parameters come from: the spec's [model] object kept in
// the set's metadata (with situation 0's "model.*" sweep values), else --model, with --set on top;
// a table that only names its model uses that model's defaults. Empty name: no model known.
struct ReportModel {
  std::string name, parameters;   // parameters: "as built (situation 0)", "model defaults", ...
  std::optional<hjb::AnyModel> built;
  bool custom = false;  // a custom model (name = "custom"): the model studies are skipped
};

ReportModel resolve_model(const TableSet& set, const ReportArgs& a);

nlohmann::json attainable_section(const TableSet& set, const ReportArgs& a,
                                  const ReportModel& model, const Progress& progress);
// Value isolines on the first two axes at the state, with the clouds from that state (Fig. 1).
nlohmann::json value_slice(const TableSet& set, const ReportArgs& a, const ReportModel& model);
// Finer re-solves of up to --refine-situations situations; their tables go to `fine_tables`.
nlohmann::json interpolation_section(const TableSet& set, const ReportArgs& a,
                                     const Progress& progress, nlohmann::json& refinement,
                                     std::map<std::size_t, Table>& fine_tables);
nlohmann::json compression_section(const TableSet& set, const nlohmann::json& file_meta,
                                   const ReportArgs& a, const Progress& progress);
nlohmann::json convergence_section(const TableSet& set);

}  // namespace hjtab::cli
