// The closed loop of the Proposition 1 study: the controller's controls applied to the model's
// own RK4 dynamics, each step in `pieces` parts so the target crossing is found within a part.
#include "hjtab/hjb/report/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <variant>

#include "hjtab/error.hpp"
#include "hjtab/hjb/cloud.hpp"

namespace hjtab::hjb::report {
namespace {

double target_distance(const std::vector<double>& x, const ClosedLoopOptions& o) {
  double s = 0;
  for (std::size_t k = 0; k < o.target_center.size(); ++k) s += (x[k] - o.target_center[k]) * (x[k] - o.target_center[k]);
  return std::sqrt(s);
}

template <class M>
ClosedLoopRun run_model(const M& m, const ClosedLoopController& controller, const ClosedLoopValue& value,
                        const std::vector<double>& start, const ClosedLoopOptions& o) {
  constexpr std::size_t n = M::kStateDim, nu = M::kControlDim;
  if (start.size() != n)
    throw Error(ErrorCode::kInvalidArgument, "closed loop: a start of " + std::string(M::kName) +
                                                 " has " + std::to_string(n) + " coordinates, got " +
                                                 std::to_string(start.size()));
  if (!(o.delta > 0) || o.pieces == 0 || o.target_center.empty() || o.target_center.size() > n ||
      !(o.target_radius > 0))
    throw Error(ErrorCode::kInvalidArgument,
                "closed loop: needs Delta > 0, pieces > 0 and a target ball on the first state axes");
  CloudOptions co;  // the running cost the cloud stores, integrated as an extra state
  co.time_weight = o.time_weight;
  co.control_weights = o.control_weights;
  const double piece = o.delta / double(o.pieces), kf = m.lipschitz_bound();
  const double step = o.max_step > 0 ? o.max_step : std::min(piece, kf > 0 ? 0.5 / kf : piece);
  ClosedLoopRun r;
  r.start = start;
  r.value0 = value(start);
  std::vector<double> x = start, next(n);
  r.path.push_back(x);
  for (double t = 0; t < o.max_time && !r.reached; t += o.delta) {
    if (target_distance(x, o) <= o.target_radius) {  // started inside: nothing to pay
      r.reached = true;
      break;
    }
    const std::vector<double> u = controller(x);
    if (u.empty() || u.size() % nu != 0)
      throw Error(ErrorCode::kInvalidArgument, "closed loop: the controller returned " +
                                                   std::to_string(u.size()) + " control values");
    const std::size_t segments = u.size() / nu;
    const double v_before = value(x);
    double paid = 0;
    for (std::size_t p = 0; p < o.pieces && !r.reached; ++p) {
      const std::size_t s = std::min(segments - 1, p * segments / o.pieces);
      double cost = 0;
      detail::integrate<M>(&m, x.data(), u.data() + s * nu, 1, piece, step, co, next.data(), &cost);
      const double d0 = target_distance(x, o), d1 = target_distance(next, o);
      if (d1 <= o.target_radius) {  // cut the part where the distance crosses the radius (linear)
        const double f = d0 > d1 ? (d0 - o.target_radius) / (d0 - d1) : 1.0;
        for (std::size_t i = 0; i < n; ++i) next[i] = x[i] + f * (next[i] - x[i]);
        cost *= f;
        r.reached = true;
      }
      paid += cost;
      x = next;
    }
    r.step_costs.push_back(paid);
    r.value_drops.push_back(v_before - (r.reached ? 0.0 : value(x)));
    r.cost += paid;
    r.path.push_back(x);
  }
  return r;
}

}  // namespace

ClosedLoopRun closed_loop_run(const AnyModel& model, const ClosedLoopController& controller,
                              const ClosedLoopValue& value, const std::vector<double>& start,
                              const ClosedLoopOptions& options) {
  return std::visit([&](const auto& m) { return run_model(m, controller, value, start, options); }, model);
}

ClosedLoopSummary summarize(double delta, const std::vector<ClosedLoopRun>& runs) {
  ClosedLoopSummary s;
  s.delta = delta;
  s.runs = runs.size();
  s.min_ratio = std::numeric_limits<double>::infinity();
  s.max_ratio = -s.min_ratio;
  double gap = 0;
  std::size_t steps = 0;
  for (const auto& r : runs) {
    if (!r.reached || !(r.value0 > 0)) continue;
    ++s.reached;
    const double q = r.cost / r.value0;
    s.mean_ratio += q;
    s.min_ratio = std::min(s.min_ratio, q);
    s.max_ratio = std::max(s.max_ratio, q);
    for (std::size_t k = 0; k < r.step_costs.size(); ++k, ++steps)
      gap += std::abs(r.step_costs[k] - r.value_drops[k]) / delta;
  }
  if (s.reached) s.mean_ratio /= double(s.reached);
  else s.min_ratio = s.max_ratio = std::numeric_limits<double>::quiet_NaN();
  s.mean_step_gap = steps ? gap / double(steps) : std::numeric_limits<double>::quiet_NaN();
  return s;
}

}  // namespace hjtab::hjb::report
