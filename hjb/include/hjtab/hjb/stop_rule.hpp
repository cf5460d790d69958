// Stop rules in the table's units (docs/spec.md, "Stop rule"). A sweep operator that contracts by
// beta in the sup norm gives the a-posteriori bound |v_k - v*| <= beta / (1 - beta) |v_k - v_{k-1}|;
// for minimum time that Kruzkov bound e becomes seconds of T = -log(1 - v) over the nodes with
// T <= a horizon H: T* lies in [-log(1 - v + e), -log(1 - v - e)], so |T - T*| <=
// -log(1 - e / (1 - v_m)) with v_m the largest Kruzkov value at or below 1 - exp(-H).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/problem.hpp"

namespace hjtab::hjb {

// What the stop rule needs from a sweep's values: the largest Kruzkov value the bound covers
// (v <= 1 - exp(-H)), how many it does not (T > H, unreached included; cost tables: infinite
// values), and the largest finite |v| (the scale of rounding).
struct ValueScan {
  double covered_max = -std::numeric_limits<double>::infinity();
  double magnitude = 0.0;
  std::size_t beyond = 0;
};

// The verdict on one sweep: its error bound in the table's units (s or cost), the sweep change
// that would meet the tolerance at these values, and whether the change sits at the rounding floor.
struct StopAssessment {
  double bound = std::numeric_limits<double>::infinity();
  double needed_change = 0.0;
  bool met = false;
  bool at_floor = false;
};

class StopRule {
 public:
  // Rounding floor of a sweep's change: a few ulps of the values' scale (measured changes at
  // convergence stay below 2 eps); a change below it cannot shrink the bound any further.
  static constexpr double kFloorUlps = 8.0;
  // Consecutive sweeps at the floor, the bound not met, before termination "precision_limit".
  static constexpr std::size_t kFloorSweeps = 10;

  // `beta`: the contraction per sweep (exp(-h) minimum time, exp(-lambda h) discounted);
  // `horizon_limit` [s]: the largest T the seconds bound is asked to cover (the spec's time_cap).
  StopRule(ProblemKind kind, double beta, double tolerance, double horizon_limit)
      : min_time_(kind == ProblemKind::kMinimumTime), beta_(beta), tol_(tolerance) {
    if (!(tolerance > 0.0))
      throw Error(ErrorCode::kInvalidArgument,
                  "solver_options.tolerance = " + std::to_string(tolerance) + ": expected > 0");
    if (!(beta >= 0.0 && beta < 1.0))
      throw Error(ErrorCode::kInvalidArgument,
                  "stop rule: contraction factor " + std::to_string(beta) +
                      " is not in [0, 1) (time step or discount rate 0?)");
    factor_ = beta / (1.0 - beta);
    // The largest T at which the tolerance is reachable at the rounding floor: e^-T (1 - e^-tol)
    // >= factor x floor; beyond it double precision cannot resolve T to the tolerance.
    const double resolvable = std::log(-std::expm1(-tolerance) / (factor_ * kFloorUlps * kEps));
    horizon_ = std::max(0.0, std::min(horizon_limit, resolvable));
    kruzkov_cap_ = -std::expm1(-horizon_);
  }

  bool minimum_time() const { return min_time_; }
  double tolerance() const { return tol_; }
  double contraction() const { return beta_; }
  const char* unit() const { return min_time_ ? "s" : "cost"; }
  // Minimum time: the bound covers nodes with T <= horizon() [s] (+inf for cost tables).
  double horizon() const { return min_time_ ? horizon_ : std::numeric_limits<double>::infinity(); }

  ValueScan scan(const double* v, std::size_t count) const {
    const long n = static_cast<long>(count);
    double top = -std::numeric_limits<double>::infinity(), mag = 0.0;
    std::size_t beyond = 0;
    const double cap = min_time_ ? kruzkov_cap_ : std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(max : top, mag) reduction(+ : beyond)
    for (long i = 0; i < n; ++i) {
      const double x = v[i];
      if (!std::isfinite(x)) {
        ++beyond;
        continue;
      }
      mag = std::max(mag, std::abs(x));
      if (x <= cap)
        top = std::max(top, x);
      else
        ++beyond;
    }
    return {top, mag, beyond};
  }

  // The bound after a sweep whose sup-norm change was `change` and whose values gave `s`.
  StopAssessment assess(double change, const ValueScan& s) const {
    StopAssessment a;
    const double e = factor_ * change;  // in the solver's units (Kruzkov for minimum time)
    if (min_time_) {
      // The worst covered node is the largest v; v <= 0 (T = 0) is bounded as v = 0.
      const double w = 1.0 - std::max(std::isfinite(s.covered_max) ? s.covered_max : 0.0, 0.0);
      a.bound = e < w ? -std::log1p(-e / w) : std::numeric_limits<double>::infinity();
      a.needed_change = w * -std::expm1(-tol_) / factor_;
    } else {
      a.bound = e;
      a.needed_change = tol_ / factor_;
    }
    if (std::isnan(change)) a.bound = std::numeric_limits<double>::quiet_NaN();
    a.met = a.bound <= tol_;
    a.at_floor = change <= kFloorUlps * kEps * std::max(1.0, s.magnitude);
    return a;
  }

 private:
  static constexpr double kEps = std::numeric_limits<double>::epsilon();
  bool min_time_;
  double beta_, tol_, factor_ = 0.0, horizon_ = 0.0, kruzkov_cap_ = 0.0;
};

// The observed contraction per sweep: the geometric mean of the last (up to 4) ratios of
// successive changes; NaN while unknown (under 3 sweeps, a zero change, or not contracting).
inline double observed_contraction(const std::vector<double>& changes) {
  const std::size_t n = changes.size();
  if (n < 3) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t k = std::min<std::size_t>(4, n - 1);
  double log_sum = 0.0;
  for (std::size_t j = n - k; j < n; ++j) {
    if (!(changes[j - 1] > 0.0) || !(changes[j] > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    log_sum += std::log(changes[j] / changes[j - 1]);
  }
  const double rate = std::exp(log_sum / static_cast<double>(k));
  return rate < 1.0 ? rate : std::numeric_limits<double>::quiet_NaN();
}

// Sweeps until the change reaches `needed` at contraction `rate` (0 once it has; NaN: unknown).
inline double sweeps_to_go(double change, double needed, double rate) {
  if (change <= needed) return 0.0;
  if (!(rate > 0.0 && rate < 1.0) || !(needed > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return std::ceil(std::log(change / needed) / -std::log(rate));
}

// The drivers' side of the stop rule: fills the summary's stop-rule fields, records each sweep
// (change, bound) in the summary, tells the observer, and counts sweeps at the rounding floor.
class StopTracker {
 public:
  StopTracker(const StopRule& rule, bool rigorous, SolveSummary& summary,
              const SolveObserver& observer)
      : rule_(rule), summary_(summary), observer_(observer) {
    summary.tolerance_unit = rule.unit();
    summary.tolerance = rule.tolerance();
    summary.contraction = rule.contraction();
    summary.bound_horizon = rule.horizon();
    summary.bound_rigorous = rigorous;
  }

  const StopRule& rule() const { return rule_; }

  StopAssessment record(double change, const ValueScan& scan) {
    const StopAssessment a = rule_.assess(change, scan);
    summary_.residuals.push_back(change);
    summary_.error_bounds.push_back(a.bound);
    summary_.error_bound = a.bound;
    summary_.nodes_beyond_horizon = scan.beyond;
    summary_.converged = a.met;
    ++summary_.iterations;
    floor_count_ = a.at_floor && !a.met ? floor_count_ + 1 : 0;
    SweepProgress p;
    p.sweep = summary_.iterations;
    p.change = change;
    p.bound = a.bound;
    p.tolerance = rule_.tolerance();
    p.unit = rule_.unit();
    p.rate = observed_contraction(summary_.residuals);
    p.sweeps_left = sweeps_to_go(change, a.needed_change, p.rate);
    observer_(p);
    return a;
  }
  StopAssessment record(double change, const std::vector<double>& values) {
    return record(change, rule_.scan(values.data(), values.size()));
  }
  // The change has sat at the rounding floor for StopRule::kFloorSweeps sweeps, the bound unmet.
  bool stalled() const { return floor_count_ >= StopRule::kFloorSweeps; }

 private:
  StopRule rule_;
  SolveSummary& summary_;
  const SolveObserver& observer_;
  std::size_t floor_count_ = 0;
};

// The contraction per sweep of `problem` at time step h (penalties only lower minimum time's).
inline double sweep_contraction(const Problem& problem, double h) {
  return problem.kind == ProblemKind::kMinimumTime ? std::exp(-h) : std::exp(-problem.discount_rate * h);
}

}  // namespace hjtab::hjb
