// The semi-Lagrangian solve behind a spec: the situation solved (whole or as this rank's slab)
// and stored in its unit with the solve summary and metadata.
#include <nlohmann/json.hpp>

#include "hjtab/hjb/distributed/sl_slab.hpp"
#include "hjtab/hjb/distributed/slab_spec.hpp"
#include "sl_settings.hpp"

namespace hjtab::hjb::detail {
namespace {
using sl::parse;
using sl::read_settings;
using sl::Settings;
using sl::with_model;

// Discrete Lipschitz constant of node values over the non-periodic axes: L_k the largest
// |V_i - V_j| / spacing between neighbours along axis k, combined as sqrt(sum L_k^2), so that
// |V_i - V_j| <= L |x_i - x_j| for any two nodes that differ only along non-periodic axes.
double lipschitz_estimate(const Grid& grid, const std::vector<double>& v) {
  double sum = 0.0;
  for (std::size_t k = 0; k < grid.ndim(); ++k) {
    const Axis& a = grid.axis(k);
    if (a.periodic) continue;
    const std::size_t st = grid.stride(k);
    double lk = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if ((i / st) % a.n + 1 < a.n) lk = std::max(lk, std::abs(v[i + st] - v[i]));
    lk /= a.spacing();
    sum += lk * lk;
  }
  return std::sqrt(sum);
}

// Values in the stored unit (minimum time from the Kruzkov transform, or as solved).
void to_stored_unit(const Settings& s, std::vector<double>& v) {
  if (s.store == "time")
    for (double& x : v) x = kruzkov_to_time(x, s.time_cap);
}

// The stop rule's record (docs/spec.md "Stop rule"): tolerance and achieved bound in the table's
// units; null for the finite horizon, which does not iterate. A non-finite bound is null too.
nlohmann::json stop_rule_metadata(const SolveSummary& sum) {
  if (sum.tolerance_unit.empty()) return nullptr;
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json bounds = nlohmann::json::array();
  for (double b : sum.error_bounds) bounds.push_back(num(b));
  nlohmann::json j = {
      {"unit", sum.tolerance_unit},
      {"tolerance", sum.tolerance},
      {"error_bound", num(sum.error_bound)},
      {"error_bounds", bounds},
      {"contraction", sum.contraction},
      {"rigorous", sum.bound_rigorous},
  };
  if (sum.tolerance_unit == "s") {
    j["horizon"] = sum.bound_horizon;
    j["nodes_beyond_horizon"] = sum.nodes_beyond_horizon;
  }
  return j;
}

// The metadata of a solved situation; `lipschitz` is the stored values' (cost tables only).
template <class M>
std::string sl_metadata(const M& model, const Grid& grid, const Settings& s,
                        const SolveSummary& sum, double lipschitz) {
  // Out-of-domain slope (docs/format.md): a time needs at least d / K to cover a distance d
  // (|f| <= K); a cost table extends with its own Lipschitz constant.
  const double k_speed = model.speed_bound();
  const double slope = s.store == "cost" ? lipschitz
                       : k_speed > 0.0   ? 1.0 / k_speed
                                         : 0.0;
  nlohmann::json meta = {
      {"values", s.store == "time" ? "minimum time T [s]"
                 : s.store == "kruzkov" ? "Kruzkov transform v = 1 - exp(-T)"
                                        : "cost"},
      {"store", s.store},
      {"solver", "semi_lagrangian"},
      {"scheme", sum.scheme},
      {"sweeps", sum.sweeps},
      {"termination", sum.termination},
      {"iterations", sum.iterations},
      {"linear_solves", sum.linear_solves},
      {"linear_solvers", sum.linear_solvers},
      {"residuals", sum.residuals},
      {"wall_seconds", sum.wall_seconds},
      {"dt", sum.dt},
      {"foot", s.options.foot == FootScheme::kEuler ? "euler" : "heun"},
      {"controls", sum.controls},
      {"nodes", sum.nodes},
      {"node_control_updates", sum.node_control_updates},
      {"shape", grid.shape()},
      {"model", std::string(M::kName)},
      {"lipschitz_bound", model.lipschitz_bound()},
      {"speed_bound", model.speed_bound()},
      {"se2_invariant", model.se2_invariant()},
      {"outside_slope", slope},
  };
  if (s.store == "time") meta["time_cap"] = s.time_cap;
  meta["converged"] = sum.converged;
  meta["stop_rule"] = stop_rule_metadata(sum);
  if constexpr (requires { model.metadata_json(); })  // a custom model: enough to rebuild it
    meta["custom_model"] = nlohmann::json::parse(model.metadata_json());
  if (s.options.order != 1) meta["order"] = s.options.order;  // order-1 metadata unchanged
  if (sum.disturbances > 0) {  // a game: the upper value over these disturbance samples
    meta["disturbances"] = sum.disturbances;
    std::vector<std::size_t> counts = s.options.disturbance_samples;
    if (counts.empty()) counts.assign(game_dim<M>(), SolverOptions::kDefaultDisturbanceSamples);
    meta["disturbance_samples"] = counts;
  }
  return meta.dump();
}

// The table of a solved situation: values in the stored unit and the solve summary.
template <class M>
Table sl_table(const M& model, const Grid& grid, const Settings& s, const SolveSummary& sum,
               std::vector<double> v) {
  to_stored_unit(s, v);
  const double lip = s.store == "cost" ? lipschitz_estimate(grid, v) : 0.0;
  return Table(grid, std::move(v), sl_metadata(model, grid, s, sum, lip));
}

// lipschitz_estimate over slabs: each rank's owned differences, the one across its lower slab
// boundary from the left neighbour's last slab, combined by max-reductions (the same number).
double lipschitz_estimate_slab(const Grid& grid, const std::vector<double>& v,
                               const SlabLayout& l, SlabComm& comm) {
  const Axis& a0 = grid.axis(0);
  std::vector<unsigned char> last;
  if (!a0.periodic && !v.empty()) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data() + v.size() - l.slab);
    last.assign(p, p + l.slab * sizeof(double));
  }
  const std::vector<unsigned char> left = a0.periodic ? std::vector<unsigned char>{}
                                                      : comm.shift_right(last);
  double sum = 0.0;
  for (std::size_t k = 0; k < grid.ndim(); ++k) {
    const Axis& a = grid.axis(k);
    if (a.periodic) continue;
    const std::size_t st = grid.stride(k);
    const std::size_t first = l.begin * l.slab;
    double lk = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (((first + i) / st) % a.n + 1 < a.n && i + st < v.size())
        lk = std::max(lk, std::abs(v[i + st] - v[i]));
    if (k == 0 && left.size() == l.slab * sizeof(double)) {
      const auto* prev = reinterpret_cast<const double*>(left.data());
      for (std::size_t i = 0; i < l.slab; ++i) lk = std::max(lk, std::abs(v[i] - prev[i]));
    }
    lk = comm.max(lk);
    lk /= a.spacing();
    sum += lk * lk;
  }
  return std::sqrt(sum);
}

}  // namespace

Table solve_semi_lagrangian_spec(const std::string& text, const std::string& source,
                                 const Grid& grid, const SolveObserver& observer) {
  const toml::table root = parse(text, source);
  Table table;
  with_model(root, source, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    const Settings s = read_settings<M>(root, source, grid, model);
    SolveSummary sum;
    std::vector<double> v = solve_semi_lagrangian(model, grid, s.problem, s.options, sum, observer);
    table = sl_table(model, grid, s, sum, std::move(v));
  });
  return table;
}

// The decomposed solve (distributed/ calls it through solve_situation_slab): this rank's owned
// values in the stored unit and the situation's metadata (reduced over the ranks).
SlabTable solve_semi_lagrangian_slab_spec(const std::string& text, const std::string& source,
                                          const Grid& grid, SlabComm& comm, SlabLayout& layout,
                                          const SolveObserver& observer) {
  const toml::table root = parse(text, source);
  SlabTable table;
  with_model(root, source, [&](const auto& model) {
    using M = std::decay_t<decltype(model)>;
    const Settings s = read_settings<M>(root, source, grid, model);
    SolveSummary sum;
    table.owned = solve_semi_lagrangian_slab(model, grid, s.problem, s.options, comm, sum,
                                             &layout, observer);
    to_stored_unit(s, table.owned);
    const double lip =
        s.store == "cost" ? lipschitz_estimate_slab(grid, table.owned, layout, comm) : 0.0;
    table.metadata_json = sl_metadata(model, grid, s, sum, lip);
  });
  return table;
}

}  // namespace hjtab::hjb::detail
