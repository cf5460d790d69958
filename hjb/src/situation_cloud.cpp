// Per-situation models from a table's metadata, and the shared cloud with per-situation drifts:
// built-in models through AnyModel, custom models recompiled from the stored spec; SE(2) clouds
// get a family over the table's non-pose axes.
#include "hjtab/hjb/situation_cloud.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "hjtab/error.hpp"
#include "spec/json_toml.hpp"
#include "hjtab/hjb/custom/custom_model.hpp"
#include "hjtab/hjb/custom/spec_reader.hpp"
#include "hjtab/hjt_layout.h"

namespace hjtab::hjb {

namespace {

using nlohmann::json;

// Sets `key` ("model.current_speed", "model.parameters.L", "model.tau_u[1]") of `root` to v, as
// the build applied the sweep; an integer field stays an integer.
void set_path(json& root, const std::string& key, double v, const std::string& source) {
  json* node = &root;
  std::size_t i = 0;
  while (i < key.size()) {
    if (key[i] == '.') {
      ++i;
      continue;
    }
    if (key[i] == '[') {
      const std::size_t close = key.find(']', i);
      if (close == std::string::npos)
        throw Error(ErrorCode::kInvalidSpec, source + ": sweep key '" + key + "': no closing ']'");
      const std::size_t k = std::stoul(key.substr(i + 1, close - i - 1));
      if (!node->is_array() || k >= node->size())
        throw Error(ErrorCode::kInvalidSpec, source + ": sweep key '" + key + "': no element " +
                                                 std::to_string(k) + " in the stored spec");
      node = &(*node)[k];
      i = close + 1;
    } else {
      const std::size_t end = key.find_first_of(".[", i);
      node = &(*node)[key.substr(i, end == std::string::npos ? end : end - i)];
      i = end == std::string::npos ? key.size() : end;
    }
  }
  if (node->is_number_integer() && v == std::floor(v))
    *node = static_cast<std::int64_t>(v);
  else
    *node = v;
}

// Situation k's [model] object: the stored one with the situation's "model.*" sweep values.
json situation_model_json(const json& meta, const std::vector<double>& parameters,
                          const std::string& source) {
  json spec = meta;
  const json sweeps = meta.value("sweep", json::array());
  for (std::size_t j = 0; sweeps.is_array() && j < sweeps.size() && j < parameters.size(); ++j) {
    const std::string key = sweeps[j].is_object() ? sweeps[j].value("key", "") : "";
    if (key.rfind("model.", 0) == 0) set_path(spec, key, parameters[j], source);
  }
  return spec["model"];
}

using detail::insert_toml;  // the metadata's JSON spec back into TOML (spec/json_toml.hpp)

// Whether two still-water models have the same dynamics and control box: compared at states
// spread over a few units around the reference, for every alphabet control.
template <Model M>
bool same_still_dynamics(const M& a, const M& b, const CloudOptions& o) {
  if (a.control_lower() != b.control_lower() || a.control_upper() != b.control_upper()) return false;
  const auto lo = a.control_lower(), hi = a.control_upper();
  const auto alphabet = cloud_alphabet({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, o);
  constexpr std::size_t n = M::kStateDim;
  for (int probe = 0; probe < 9; ++probe) {
    double x[n], fa[n], fb[n];
    for (std::size_t k = 0; k < n; ++k) {
      const double ref = k < o.reference.size() ? o.reference[k] : 0.0;
      x[k] = ref + std::sin(1.7 * probe + 0.9 * double(k)) * (probe == 0 ? 0.0 : 1.0);
    }
    for (const auto& u : alphabet) {
      a.dynamics(x, u.data(), fa);
      b.dynamics(x, u.data(), fb);
      for (std::size_t k = 0; k < n; ++k)
        if (fa[k] != fb[k]) return false;
    }
  }
  return true;
}

// The pose axes the cloud will rotate and translate (-1: not an SE(2) cloud).
template <Model M>
std::array<int, 3> cloud_se2_axes(const M& still) {
  if constexpr (detail::CompiledCustom<M>) {
    return still.compiled().info.se2_axes;
  } else {
    if (M::kSe2Invariant && still.se2_invariant()) return M::kSe2Axes;
    return kNoSe2Axes;
  }
}

std::string family_text(const std::vector<CloudFamilyAxis>& fam, const std::vector<Axis>& axes) {
  std::string s;
  for (const auto& a : fam) {
    if (!s.empty()) s += " x ";
    const std::string name = a.state_index < axes.size() ? axes[a.state_index].name
                                                          : "state " + std::to_string(a.state_index);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s (%zu on [%g, %g])", name.c_str(), a.n, a.lo, a.hi);
    s += buf;
  }
  return s;
}

// One cloud for `models` (one per situation, one type): situation 0 in still water, each
// situation's current its drift; the family from the grid when the caller gave none.
template <Model M>
std::vector<unsigned char> cloud_of_situations(const std::vector<M>& models, const CloudOptions& options,
                                               const TableCloudGrid* grid, const std::string& source,
                                               std::string* summary) {
  if (models.empty()) throw Error(ErrorCode::kInvalidArgument, "cloud: no situations");
  const M still = still_water(models.front());
  std::vector<std::vector<double>> drifts;
  bool any = false, all_equal = true;
  for (std::size_t s = 0; s < models.size(); ++s) {
    if (!same_still_dynamics(still, still_water(models[s]), options))
      throw Error(ErrorCode::kUnsupported,
                  "cloud: situation " + std::to_string(s) + " differs from situation 0 in more "
                  "than its current (one cloud serves several situations only when they "
                  "differ by a uniform current)");
    drifts.push_back(model_drift(models[s]));
    for (double d : drifts.back()) any = any || d != 0.0;
    all_equal = all_equal && drifts.back() == drifts.front();
  }
  CloudOptions o = options;
  o.drifts.clear();
  if (any) o.drifts = all_equal ? std::vector<std::vector<double>>{drifts.front()} : drifts;
  if (any) {  // the shift is exact only for an additive current: checked on situation 0's kind
    std::vector<double> at(M::kStateDim, 0.0);
    const auto lo = still.control_lower(), hi = still.control_upper();
    const auto alphabet = cloud_alphabet({lo.begin(), lo.end()}, {hi.begin(), hi.end()}, o);
    for (std::size_t s = 0; s < models.size(); ++s)
      detail::check_drift_is_additive(&models[s], &still, &detail::dynamics_of<M>, M::kStateDim,
                                      drifts[s], alphabet, at.data(), M::kName);
  }
  const std::array<int, 3> se2 = cloud_se2_axes(still);
  bool from_grid = false;
  if (o.family.empty() && grid && se2[0] >= 0) {
    o.family = table_family(grid->axes, M::kStateDim, se2, grid->family_nodes, source);
    from_grid = !o.family.empty();
  }
  std::vector<unsigned char> out = make_cloud_section(still, o);
  if (summary) {
    *summary = std::string("model ") + std::string(M::kName);
    if (!o.family.empty())
      *summary += ", family " + family_text(o.family, grid ? grid->axes : std::vector<Axis>{}) +
                  (from_grid ? (grid->family_nodes.empty() ? " (the table's axes)" : " (the table's ranges)") : "");
  }
  return out;
}

// A table of a custom model: every situation's [model] recompiled on the table's axes (a cache
// hit after the build), one cloud as for the built-ins.
std::vector<unsigned char> custom_table_cloud(const json& meta,
                                              const std::vector<std::vector<double>>& parameters,
                                              const TableCloudGrid& grid, const CloudOptions& options,
                                              const std::string& source, std::string* summary) {
  if (grid.axes.empty())
    throw Error(ErrorCode::kInvalidArgument,
                source + ": a custom model: its cloud needs the table's grid axes to recompile it "
                         "(hjtab cloud reads them from the table)");
  std::vector<CompiledModel> compiled;
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const json model = situation_model_json(meta, parameters[k], source);
    toml::table t;
    for (const auto& [key, e] : model.items()) insert_toml(t, key, e);
    compiled.push_back(read_custom_model(t, grid.axes,
                                         source + " (stored spec, situation " + std::to_string(k) + ")"));
  }
  if (compiled.empty()) throw Error(ErrorCode::kInvalidArgument, "cloud: no situations");
  std::vector<unsigned char> out;
  with_custom_model(compiled.front(), [&](const auto& first) {
    using M = std::decay_t<decltype(first)>;
    std::vector<M> models{first};
    for (std::size_t s = 1; s < compiled.size(); ++s)
      models.emplace_back(std::make_shared<const CompiledModel>(compiled[s]));
    out = cloud_of_situations(models, options, &grid, source, summary);
  }, source);
  return out;
}

}  // namespace

std::optional<std::vector<AnyModel>> situation_models(
    const std::string& set_metadata_json, const std::vector<std::vector<double>>& parameters,
    const std::string& source) {
  const json s = json::parse(set_metadata_json, nullptr, false);
  if (!s.is_object() || !s.contains("model") || !s["model"].is_object()) return std::nullopt;
  std::vector<AnyModel> out;
  out.reserve(parameters.size());
  for (std::size_t k = 0; k < parameters.size(); ++k)
    out.push_back(model_from_json(situation_model_json(s, parameters[k], source),
                                  source + " (stored spec, situation " + std::to_string(k) + ")"));
  return out;
}

std::vector<CloudFamilyAxis> table_family(const std::vector<Axis>& axes, std::size_t state_dim,
                                          const std::array<int, 3>& se2,
                                          const std::vector<std::size_t>& nodes,
                                          const std::string& source) {
  if (axes.size() != state_dim) return {};
  std::vector<std::size_t> body;
  std::string names;
  for (std::size_t k = 0; k < state_dim; ++k)
    if (int(k) != se2[0] && int(k) != se2[1] && int(k) != se2[2]) {
      body.push_back(k);
      names += (names.empty() ? "" : ", ") + axes[k].name;
    }
  if (!nodes.empty() && nodes.size() != body.size())
    throw Error(ErrorCode::kInvalidArgument,
                source + ": family nodes: " + std::to_string(nodes.size()) +
                    " counts, expected one per non-pose axis (" + std::to_string(body.size()) +
                    ": " + names + ")");
  if (body.size() > HJT_CLOUD_MAX_FAMILY)
    throw Error(ErrorCode::kUnsupported,
                source + ": " + std::to_string(body.size()) + " non-pose axes (" + names +
                    "): a cloud family has at most " + std::to_string(HJT_CLOUD_MAX_FAMILY) +
                    " axes (the runtime's HJT_CLOUD_MAX_FAMILY)");
  std::vector<CloudFamilyAxis> fam;
  double members = 1;
  for (std::size_t j = 0; j < body.size(); ++j) {
    const Axis& a = axes[body[j]];
    const std::size_t n = nodes.empty() ? a.n : nodes[j];
    if (n < 1 || n > 4096)
      throw Error(ErrorCode::kInvalidArgument, source + ": family nodes of axis '" + a.name +
                                                   "': " + std::to_string(n) + ", expected 1..4096");
    // A periodic axis's last node is hi - spacing (hi is node 0 again).
    const double hi = a.periodic ? a.lo + double(a.n - 1) * a.spacing() : a.hi;
    CloudFamilyAxis f;
    f.state_index = body[j];
    f.n = n;
    f.lo = n == 1 ? (a.n == 1 || nodes.empty() ? a.lo : 0.5 * (a.lo + hi)) : a.lo;
    f.hi = n == 1 ? f.lo : hi;
    fam.push_back(f);
    members *= double(n);
  }
  if (members > double(1u << 20))
    throw Error(ErrorCode::kUnsupported,
                source + ": a family of " + std::to_string(members) + " clouds over " + names +
                    ", at most 2^20 (fewer family nodes: --family-nodes)");
  return fam;
}

std::vector<unsigned char> make_situation_cloud(const std::vector<AnyModel>& models,
                                                const CloudOptions& options) {
  if (models.empty()) throw Error(ErrorCode::kInvalidArgument, "cloud: no situations");
  return std::visit(
      [&](const auto& first) {
        using M = std::decay_t<decltype(first)>;
        std::vector<M> same;
        for (std::size_t s = 0; s < models.size(); ++s) {
          const M* m = std::get_if<M>(&models[s]);
          if (!m)
            throw Error(ErrorCode::kUnsupported, "cloud: situation " + std::to_string(s) +
                                                     " has another model than situation 0");
          same.push_back(*m);
        }
        return cloud_of_situations(same, options, nullptr, "", nullptr);
      },
      models.front());
}

std::vector<unsigned char> make_table_cloud(const std::string& set_metadata_json,
                                            const std::vector<std::vector<double>>& parameters,
                                            const TableCloudGrid& grid, const std::string& model,
                                            const CloudOptions& options, const std::string& source,
                                            bool* defaults_used, std::string* summary) {
  if (defaults_used) *defaults_used = false;
  const json meta = json::parse(set_metadata_json, nullptr, false);
  if (meta.is_object() && meta.contains("model") && meta["model"].is_object() &&
      meta["model"].value("name", std::string()) == "custom") {
    if (!model.empty() && model != "custom")
      throw Error(ErrorCode::kInvalidArgument,
                  "model '" + model + "' but " + source + " was built with model 'custom'");
    return custom_table_cloud(meta, parameters, grid, options, source, summary);
  }
  const auto models = situation_models(set_metadata_json, parameters, source);
  if (!models) {
    if (model.empty())
      throw Error(ErrorCode::kInvalidArgument,
                  source + " holds no [model] spec (not written by hjtab build): name a model "
                           "(--model NAME, model=...) for a cloud of its default parameters");
    if (defaults_used) *defaults_used = true;
    std::vector<unsigned char> out;
    if (!visit_model_type(model, [&](auto m) {
          out = cloud_of_situations(std::vector<decltype(m)>{m}, options, &grid, source, summary);
        }))
      throw Error(ErrorCode::kInvalidSpec, "cloud: unknown model '" + model + "'");
    return out;
  }
  const std::string stored = std::visit([](const auto& m) { return std::string(m.kName); }, models->front());
  if (!model.empty() && model != stored)
    throw Error(ErrorCode::kInvalidArgument,
                "model '" + model + "' but " + source + " was built with model '" + stored + "'");
  return std::visit(
      [&](const auto& first) {
        using M = std::decay_t<decltype(first)>;
        std::vector<M> same;
        for (std::size_t s = 0; s < models->size(); ++s) {
          const M* m = std::get_if<M>(&(*models)[s]);
          if (!m)
            throw Error(ErrorCode::kUnsupported, "cloud: situation " + std::to_string(s) +
                                                     " has another model than situation 0");
          same.push_back(*m);
        }
        return cloud_of_situations(same, options, &grid, source, summary);
      },
      models->front());
}

}  // namespace hjtab::hjb
