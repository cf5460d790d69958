// The studies of `hjtab report`: attainable-set Hausdorff distances vs Prop. 2, interpolation vs
// Prop. 3 against a finer re-solve, compression errors per codec, solver convergence.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>

#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/atomic_file.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/model_params.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjb/report/attainable.hpp"
#include "hjtab/hjb/report/errors.hpp"
#include "hjtab/hjb/report/refine.hpp"
#include "hjtab/nan_aware.hpp"
#include "report_sections.hpp"
#include "report_render.hpp"

namespace hjtab::cli {

using nlohmann::json;
namespace rep = hjb::report;

namespace {

json stats_json(const rep::ErrorStats& s) {
  return {{"max", s.max}, {"mean", s.mean}, {"rms", s.rms}, {"count", s.count}};
}

json histogram_json(const std::vector<std::vector<double>>& series,
                    const std::vector<std::string>& names, std::size_t bins) {
  double top = 0;
  for (const auto& s : series)
    for (double v : s) top = nan_aware_max(top, v);
  json h = {{"bins", bins}, {"max", top}, {"edges", json::array()}};
  for (std::size_t i = 0; i <= bins; ++i) h["edges"].push_back(top * double(i) / double(bins));
  for (std::size_t k = 0; k < series.size(); ++k)
    h[names[k]] = rep::histogram(series[k], bins, top);
  return h;
}

json parse_set_value(const std::string& text) {
  const json v = json::parse(text, nullptr, false);
  return v.is_discarded() ? json(text) : v;  // numbers and booleans as such, else a string
}

// The spec `hjtab build` keeps in the metadata, from which the refined reference is solved.
bool has_build_spec(const TableSet& set) {
  const json s = json::parse(set.metadata_json, nullptr, false);
  return s.is_object() && s.contains("model") && s["model"].is_object();
}

}  // namespace

ReportModel resolve_model(const TableSet& set, const ReportArgs& a) {
  ReportModel r;
  json model;  // {"name": ..., parameter: value}
  const json s = json::parse(set.metadata_json, nullptr, false);
  if (s.is_object() && s.contains("model") && s["model"].is_object()) {
    model = s["model"];
    const json sweeps = s.value("sweep", json::array());
    for (std::size_t j = 0; sweeps.is_array() && j < sweeps.size() && j < set.parameters(0).size(); ++j) {
      const std::string key = sweeps[j].is_object() ? sweeps[j].value("key", "") : "";
      if (key.rfind("model.", 0) == 0) model[key.substr(6)] = set.parameters(0)[j];
    }
    r.parameters = "as built (situation 0)";
  }
  if (!a.model.empty() && (!model.is_object() || model.value("name", std::string()) != a.model)) {
    model = {{"name", a.model}};
    r.parameters = "--model " + a.model;
  }
  if (model.is_null()) {  // a converted table may still name its model
    const json t = json::parse(set.table(0).metadata_json, nullptr, false);
    if (t.is_object() && t.contains("model") && t["model"].is_string() &&
        hjb::is_model_name(t["model"].get<std::string>())) {
      model = {{"name", t["model"]}};
      r.parameters = "model defaults";
    }
  }
  if (model.is_null()) {
    if (!a.sets.empty())
      throw Error(ErrorCode::kInvalidArgument,
                  a.in + ": --set needs a model: the metadata holds no [model] spec, give --model NAME");
    return r;
  }
  for (const std::string& kv : a.sets) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error(ErrorCode::kInvalidArgument, "--set '" + kv + "': expected key=value, e.g. --set vmax=2");
    std::string key = kv.substr(0, eq);
    if (key.rfind("model.", 0) == 0) key = key.substr(6);
    model[key] = parse_set_value(kv.substr(eq + 1));
  }
  for (std::size_t i = 0; i < a.sets.size(); ++i) r.parameters += (i ? ", " : " with --set ") + a.sets[i];
  r.name = model.value("name", std::string());
  if (r.name == "custom" && a.sets.empty()) {  // a spec-written model: no built-in to study with
    r.custom = true;
    return r;
  }
  if (!hjb::is_model_name(r.name))
    throw Error(ErrorCode::kInvalidArgument, a.in + ": model '" + r.name + "' is not a known model");
  r.built = hjb::model_from_json(model, a.model.empty() && a.sets.empty() ? a.in + " (stored spec)"
                                                                           : "--model/--set");
  return r;
}

json attainable_section(const TableSet& set, const ReportArgs& a, const ReportModel& model,
                        const Progress& progress) {
  rep::AttainableOptions o;
  o.horizons = a.horizons;
  o.levels = a.levels;
  o.reference_levels = a.reference_levels;
  o.reference_sequences = a.reference_sequences;
  o.reference_switches = a.reference_switches;
  o.seed = a.seed;
  progress("attainable sets: " + model.name + ", " + std::to_string(a.horizons.size()) + " horizons x " +
           std::to_string(a.levels.size()) + " alphabets");
  const rep::AttainableStudy s = rep::attainable_study(*model.built, o);
  json rows = json::array();
  for (const auto& r : s.rows)
    rows.push_back({{"horizon", r.horizon},
                    {"levels", r.levels},
                    {"alphabet_size", r.alphabet_size},
                    {"eps", r.eps},
                    {"bound", r.bound},
                    {"hausdorff", r.hausdorff},
                    {"points", r.points},
                    {"reference_points", r.reference_points},
                    {"lipschitz_bound", r.lipschitz_bound},
                    {"speed_bound", r.speed_bound},
                    {"drift_rate", r.drift_rate}});
  json out = {{"model", s.model},
              {"parameters", model.parameters},
              {"lipschitz_bound", s.lipschitz_bound},
              {"speed_bound", s.speed_bound},
              {"state", "0"},
              {"reference_levels", a.reference_levels},
              {"reference_sequences", a.reference_sequences},
              {"reference_switches", a.reference_switches},
              {"seed", a.seed},
              {"rows", rows}};
  // The stored bounds of the table must be the study's; a mismatch means the metadata is not the
  // spec the table was built from, or the model defaults were used: say so.
  const json m = json::parse(set.table(0).metadata_json, nullptr, false);
  const double kf = m.is_object() ? m.value("lipschitz_bound", s.lipschitz_bound) : s.lipschitz_bound;
  const double k = m.is_object() ? m.value("speed_bound", s.speed_bound) : s.speed_bound;
  if (std::abs(kf - s.lipschitz_bound) > 1e-12 * (1 + kf) ||
      std::abs(k - s.speed_bound) > 1e-12 * (1 + k))
    out["note"] = "the table's model has K_f = " + std::to_string(kf) + ", K = " +
                  std::to_string(k) + "; this study's model has K_f = " +
                  std::to_string(s.lipschitz_bound) + ", K = " + std::to_string(s.speed_bound) +
                  " (" + model.parameters + ")";
  return out;
}

// Value isolines on the first two axes at the state, with the clouds from that state (Fig. 1).
json value_slice(const TableSet& set, const ReportArgs& a, const ReportModel& model) {
  const Grid& g = set.grid();
  std::vector<double> x(g.ndim());
  for (std::size_t k = 0; k < g.ndim(); ++k)
    x[k] = a.state.size() > k ? a.state[k]
                              : (g.axis(k).periodic ? 0.0 : 0.5 * (g.axis(k).lo + g.axis(k).hi));
  const std::size_t nx = 80, ny = 80;
  json xs = json::array(), ys = json::array(), vs = json::array();
  const Axis &ax = g.axis(0), &ay = g.ndim() > 1 ? g.axis(1) : g.axis(0);
  for (std::size_t i = 0; i < nx; ++i)
    xs.push_back(ax.lo + (ax.hi - ax.lo) * double(i) / double(nx - 1));
  for (std::size_t j = 0; j < ny; ++j)
    ys.push_back(ay.lo + (ay.hi - ay.lo) * double(j) / double(ny - 1));
  std::vector<double> p = x;
  for (std::size_t j = 0; j < ny && g.ndim() > 1; ++j) {
    json row = json::array();
    for (std::size_t i = 0; i < nx; ++i) {
      p[0] = xs[i];
      p[1] = ys[j];
      row.push_back(g.interpolate(set.table(0).values, p));
    }
    vs.push_back(row);
  }
  const double horizon = *std::max_element(a.horizons.begin(), a.horizons.end());
  json eps_xy = json::array(), ref_xy = json::array();
  const auto slice = [&](const auto& m) {
    using M = std::decay_t<decltype(m)>;
    if (M::kStateDim != g.ndim() || M::kStateDim < 2) return;
    const auto add = [&](json& out, const std::vector<double>& controls, std::size_t segments) {
      const rep::PointCloud c = rep::endpoints(m, x, controls, segments, horizon);
      for (std::size_t i = 0; i < c.size(); ++i)
        out.push_back({c.coords[i * c.dim], c.coords[i * c.dim + 1]});
    };
    add(eps_xy, rep::uniform_controls(m, a.levels.back()), 1);
    std::vector<double> seq;  // bang-bang switching from the reference alphabet, a sample
    const std::vector<double> fine = rep::uniform_controls(m, 5);
    const std::size_t K = fine.size() / M::kControlDim;
    for (std::size_t i = 0; i < K; ++i)
      for (std::size_t j = 0; j < K; ++j)
        for (std::size_t s = 0; s < 2; ++s) {
          const double* u = &fine[(s ? j : i) * M::kControlDim];
          seq.insert(seq.end(), u, u + M::kControlDim);
        }
    add(ref_xy, seq, 2);
  };
  if (model.built) std::visit(slice, *model.built);  // without a model: the values, no clouds
  return {{"situation", 0},
          {"axes", {ax.name, ay.name}},
          {"state", x},
          {"horizon", horizon},
          {"x", xs},
          {"y", ys},
          {"values", vs},
          {"cloud_eps", eps_xy},
          {"cloud_switching", ref_xy}};
}

json interpolation_section(const TableSet& set, const ReportArgs& a, const Progress& progress,
                           json& refinement, std::map<std::size_t, Table>& fine_tables) {
  json out = {{"reference", "refined solve x" + std::to_string(a.refine)},
              {"points", a.points},
              {"seed", a.seed},
              {"situations", json::array()}};
  if (a.refine < 2) {
    out["note"] = "--refine < 2: no reference solve, interpolation study skipped";
    return out;
  }
  if (!has_build_spec(set)) {
    out["note"] = "the metadata holds no build spec ([model], [problem]; a converted table): no "
                  "refined reference solve, interpolation study and grid refinement skipped";
    return out;
  }
  const std::size_t fine_nodes = rep::refined_grid(set.grid(), a.refine).size();
  if (fine_nodes > a.max_refined_nodes) {
    out["note"] = "the refined grid has " + std::to_string(fine_nodes) +
                  " nodes, over --max-refined-nodes " + std::to_string(a.max_refined_nodes) +
                  ": interpolation study skipped";
    return out;
  }
  const std::vector<double> pts = rep::random_points(set.grid(), a.points, a.seed);
  for (std::size_t k = 0; k < std::min(a.refine_situations, set.size()); ++k) {
    progress("interpolation: refined solve x" + std::to_string(a.refine) + " of situation " +
             std::to_string(k) + " (" +
             std::to_string(rep::refined_grid(set.grid(), a.refine).size()) + " nodes)");
    const Table& fine = fine_tables[k] = rep::solve_refined(set, k, a.refine);  // the budget's "exact"
    const auto ref = [&](std::span<const double> x) {
      return fine.grid.interpolate(fine.values, x);
    };
    const rep::InterpolationStudy s =
        rep::interpolation_study(set.grid(), set.table(k).values, ref, pts);
    double bmin = INFINITY, bmax = 0;
    for (double b : s.bounds) bmin = nan_aware_min(bmin, b), bmax = nan_aware_max(bmax, b);
    out["situations"].push_back(
        {{"situation", k},
         {"parameters", set.parameters(k)},
         {"c", s.c},
         {"delta", s.delta},
         {"multilinear", stats_json(s.multilinear)},
         {"simplex", stats_json(s.simplex)},
         {"bound", {{"min", bmin}, {"max", bmax}}},
         {"bound_violations", s.bound_violations},
         {"histogram", histogram_json({s.multilinear_errors, s.simplex_errors},
                                      {"multilinear", "simplex"}, a.bins)}});
    // Grid refinement: the coarse nodes are fine nodes, so compare there.
    double node_max = 0;
    std::vector<double> xn(set.grid().ndim());
    for (std::size_t i = 0; i < set.grid().size(); ++i) {
      set.grid().node_coordinates(i, xn);
      node_max = nan_aware_max(node_max, std::abs(set.table(k).values[i] - ref(xn)));
    }
    refinement.push_back({{"situation", k},
                          {"factor", a.refine},
                          {"coarse_nodes", set.grid().size()},
                          {"fine_nodes", fine.grid.size()},
                          {"node_max_difference", node_max}});
    // A second refinement where it fits: successive differences at the coarse nodes give the
    // observed order p = log2(|V_h - V_h/r| / |V_h/r - V_h/2r|) of the scheme on this problem.
    const std::size_t factor2 = 2 * a.refine;
    if (rep::refined_grid(set.grid(), factor2).size() > a.max_refined_nodes) continue;
    progress("convergence: refined solve x" + std::to_string(factor2) + " of situation " +
             std::to_string(k) + " (" +
             std::to_string(rep::refined_grid(set.grid(), factor2).size()) + " nodes)");
    const Table finer = rep::solve_refined(set, k, factor2);
    double node_max2 = 0, successive = 0;
    for (std::size_t i = 0; i < set.grid().size(); ++i) {
      set.grid().node_coordinates(i, xn);
      const double v2 = finer.grid.interpolate(finer.values, xn);
      node_max2 = nan_aware_max(node_max2, std::abs(set.table(k).values[i] - v2));
      successive = nan_aware_max(successive, std::abs(ref(xn) - v2));
    }
    json row = {{"situation", k},
                {"factor", factor2},
                {"coarse_nodes", set.grid().size()},
                {"fine_nodes", finer.grid.size()},
                {"node_max_difference", node_max2},
                {"successive_difference", successive}};
    if (node_max > 0 && successive > 0)
      row["observed_order"] = std::log(node_max / successive) / std::log(2.0);
    refinement.push_back(row);
  }
  return out;
}

json compression_section(const TableSet& set, const json& file_meta, const ReportArgs& a,
                         const Progress& progress) {
  const std::vector<double> pts = rep::random_points(set.grid(), a.points, a.seed + 1);
  json out = {{"codec", a.codec},
              {"tolerance_relative", a.tol},
              {"points", a.points},
              {"situations", json::array()}};
  for (std::size_t k = 0; k < set.size(); ++k) {
    progress("compression: situation " + std::to_string(k + 1) + "/" + std::to_string(set.size()));
    const std::vector<double>& v = set.table(k).values;
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    compress::EncodeOptions o;
    o.codec = compress::parse_codec(a.codec);
    o.tolerance = a.tol * std::max(*hi - *lo, 1e-300);
    const compress::Encoded e = compress::encode(set.grid(), v, o);
    const std::vector<double> d = compress::decode(set.grid(), e.codec_id, e.payload);
    const rep::CompressionStudy s = rep::compression_study(set.grid(), v, d, pts);
    out["situations"].push_back(
        {{"situation", k},
         {"codec", compress::codec_name(e.codec)},
         {"tolerance", e.tolerance},
         {"bytes", e.payload.size()},
         {"raw_bytes", v.size() * sizeof(double)},
         {"node_max", s.node_max},
         {"encoder_max_error", e.max_error},
         {"random_points", stats_json(s.points)},
         {"histogram", histogram_json({s.point_errors}, {"points"}, a.bins)}});
  }
  // `hjtab compress` records its measurements at the top of the file's METADATA (not in the set's
  // "metadata" object that TableSet keeps), with each VALUES section's codec and size.
  if (file_meta.is_object() && file_meta.contains("compression"))
    out["file_compression"] = file_meta["compression"];
  return out;
}

json convergence_section(const TableSet& set) {
  json out = json::array();
  for (std::size_t k = 0; k < set.size(); ++k) {
    const json m = json::parse(set.table(k).metadata_json, nullptr, false);
    if (!m.is_object() || !m.contains("residuals")) continue;
    out.push_back({{"situation", k},
                   {"parameters", set.parameters(k)},
                   {"scheme", m.value("scheme", "")},
                   {"termination", m.value("termination", "")},
                   {"iterations", m.value("iterations", 0)},
                   {"linear_solves", m.value("linear_solves", 0)},
                   {"wall_seconds", m.value("wall_seconds", 0.0)},
                   {"residuals", m["residuals"]}});
  }
  return out;
}

}  // namespace hjtab::cli
