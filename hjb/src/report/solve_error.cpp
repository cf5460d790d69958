// Richardson's a-posteriori solve-error estimate: V_h - V ~ C h^p gives
// V_h - V ~ (V_h - V_2h) / (2^p - 1), p observed from a third, still coarser solve.
#include "hjtab/hjb/report/solve_error.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/report/refine.hpp"

namespace hjtab::hjb::report {
namespace {

// max |a - b| over the nodes of `over`, node i being node index(i) * fa of grid `ga` and
// index(i) * fb of `gb`; non-finite differences (unreached states) are skipped.
double max_node_difference(const Grid& over, const Grid& ga, const std::vector<double>& a,
                           std::size_t fa, const Grid& gb, const std::vector<double>& b,
                           std::size_t fb) {
  std::vector<std::size_t> idx(over.ndim()), ia(over.ndim()), ib(over.ndim());
  double m = 0;
  for (std::size_t i = 0; i < over.size(); ++i) {
    over.multi_index(i, idx);
    for (std::size_t d = 0; d < idx.size(); ++d) ia[d] = idx[d] * fa, ib[d] = idx[d] * fb;
    const double diff = std::abs(a[ga.flat_index(ia)] - b[gb.flat_index(ib)]);
    if (std::isfinite(diff)) m = std::max(m, diff);
  }
  return m;
}

bool divisible(const Grid& g, std::size_t factor) {
  try {
    (void)coarsened_grid(g, factor);
    return true;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace

SolveErrorEstimate richardson_estimate(const Grid& h, const std::vector<double>& v_h,
                                       const std::vector<double>& v_2h,
                                       const std::vector<double>& v_4h, double nominal_order) {
  const Grid g2 = coarsened_grid(h, 2);
  if (v_h.size() != h.size() || v_2h.size() != g2.size() ||
      (!v_4h.empty() && v_4h.size() != coarsened_grid(h, 4).size()))
    throw Error(ErrorCode::kInvalidArgument, "richardson_estimate: a value array does not match its grid");
  SolveErrorEstimate e;
  e.nodes_2h = g2.size();
  e.diff_h_2h = max_node_difference(g2, h, v_h, 2, g2, v_2h, 1);
  e.diff_2h_4h = NAN;
  e.observed_order = NAN;
  e.order = nominal_order;
  e.method = "richardson, nominal order";
  if (!v_4h.empty()) {
    const Grid g4 = coarsened_grid(h, 4);
    e.nodes_4h = g4.size();
    e.diff_2h_4h = max_node_difference(g4, g2, v_2h, 2, g4, v_4h, 1);
    // Both differences at the same (4h) nodes, so their ratio is the order and not a location.
    const double fine_at_4h = max_node_difference(g4, h, v_h, 4, g2, v_2h, 2);
    if (fine_at_4h > 0 && e.diff_2h_4h > 0) {
      e.observed_order = std::log2(e.diff_2h_4h / fine_at_4h);
      // Clamped: a pre-asymptotic ratio must not make the estimate blow up (p -> 0) or vanish.
      e.order = std::clamp(e.observed_order, 0.5, 2.0);
      e.method = "richardson, observed order";
    }
  }
  e.estimate = e.diff_h_2h / (std::exp2(e.order) - 1.0);
  return e;
}

SolveErrorEstimate estimate_solve_error(const TableSet& set, std::size_t k,
                                        const SolveObserver& observer) {
  const Grid& h = set.grid();
  const Table t2 = solve_on_grid(set, k, coarsened_grid(h, 2), observer);
  std::vector<double> v4;
  if (divisible(h, 4)) v4 = solve_on_grid(set, k, coarsened_grid(h, 4), observer).values;
  double nominal = 1;
  const auto meta = nlohmann::json::parse(set.metadata_json, nullptr, false);
  if (meta.is_object() && meta.contains("solver") && meta["solver"].is_object())
    nominal = meta["solver"].value("order", 1);
  return richardson_estimate(h, set.table(k).values, t2.values, v4, nominal);
}

}  // namespace hjtab::hjb::report
