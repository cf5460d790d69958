// Per-situation models from a table's metadata, and the shared cloud with per-situation drifts.
#include "hjtab/hjb/situation_cloud.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "hjtab/error.hpp"

namespace hjtab::hjb {

std::optional<std::vector<AnyModel>> situation_models(
    const std::string& set_metadata_json, const std::vector<std::vector<double>>& parameters,
    const std::string& source) {
  using nlohmann::json;
  const json s = json::parse(set_metadata_json, nullptr, false);
  if (!s.is_object() || !s.contains("model") || !s["model"].is_object()) return std::nullopt;
  const json sweeps = s.value("sweep", json::array());
  std::vector<AnyModel> out;
  out.reserve(parameters.size());
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    json model = s["model"];
    for (std::size_t j = 0; sweeps.is_array() && j < sweeps.size() && j < parameters[k].size(); ++j) {
      const std::string key = sweeps[j].is_object() ? sweeps[j].value("key", "") : "";
      if (key.rfind("model.", 0) == 0) model[key.substr(6)] = parameters[k][j];
    }
    out.push_back(model_from_json(model, source + " (stored spec, situation " + std::to_string(k) + ")"));
  }
  return out;
}

namespace {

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

}  // namespace

std::vector<unsigned char> make_situation_cloud(const std::vector<AnyModel>& models,
                                                const CloudOptions& options) {
  if (models.empty()) throw Error(ErrorCode::kInvalidArgument, "cloud: no situations");
  return std::visit(
      [&](const auto& first) {
        using M = std::decay_t<decltype(first)>;
        const M still = still_water(first);
        std::vector<std::vector<double>> drifts;
        bool any = false, all_equal = true;
        for (std::size_t s = 0; s < models.size(); ++s) {
          const M* m = std::get_if<M>(&models[s]);
          if (!m)
            throw Error(ErrorCode::kUnsupported, "cloud: situation " + std::to_string(s) +
                                                     " has another model than situation 0");
          if (!same_still_dynamics(still, still_water(*m), options))
            throw Error(ErrorCode::kUnsupported,
                        "cloud: situation " + std::to_string(s) + " differs from situation 0 in more "
                        "than its current (one cloud serves several situations only when they "
                        "differ by a uniform current)");
          drifts.push_back(model_drift(*m));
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
            detail::check_drift_is_additive(&std::get<M>(models[s]), &still, &detail::dynamics_of<M>,
                                            M::kStateDim, drifts[s], alphabet, at.data(), M::kName);
        }
        return make_cloud_section(still, o);
      },
      models.front());
}

std::vector<unsigned char> make_table_cloud(const std::string& set_metadata_json,
                                            const std::vector<std::vector<double>>& parameters,
                                            const std::string& model, const CloudOptions& options,
                                            const std::string& source, bool* defaults_used) {
  if (defaults_used) *defaults_used = false;
  const auto models = situation_models(set_metadata_json, parameters, source);
  if (!models) {
    if (model.empty())
      throw Error(ErrorCode::kInvalidArgument,
                  source + " holds no [model] spec (not written by hjtab build): name a model "
                           "(--model NAME, model=...) for a cloud of its default parameters");
    if (defaults_used) *defaults_used = true;
    return make_cloud_section(model, options);
  }
  const std::string stored = std::visit([](const auto& m) { return std::string(m.kName); }, models->front());
  if (!model.empty() && model != stored)
    throw Error(ErrorCode::kInvalidArgument,
                "model '" + model + "' but " + source + " was built with model '" + stored + "'");
  return make_situation_cloud(*models, options);
}

}  // namespace hjtab::hjb
