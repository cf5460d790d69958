// Interval arithmetic on expression trees (rounded outwards by two ulps a step, so libm's
// sub-ulp errors stay inside) and the branch and bound that turns it into K_f and K.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>

#include "hjtab/hjb/custom/analysis.hpp"

namespace hjtab::hjb::custom {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
const Interval kWhole{-kInf, kInf};

Interval widen(double lo, double hi) {
  if (std::isnan(lo) || std::isnan(hi)) return kWhole;
  if (lo > hi) std::swap(lo, hi);
  for (int k = 0; k < 2; ++k) lo = std::nextafter(lo, -kInf), hi = std::nextafter(hi, kInf);
  return {lo, hi};
}
Interval clip(Interval a, double lo, double hi) {
  return {std::max(a.lo, lo), std::min(a.hi, hi)};
}
bool contains(const Interval& a, double v) { return a.lo <= v && v <= a.hi; }
bool point(const Interval& a) { return a.lo == a.hi; }

Interval mul(const Interval& a, const Interval& b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  double lo = kInf, hi = -kInf;
  for (double v : p) {
    if (std::isnan(v)) v = 0.0;  // 0 * inf: the finite operand is exactly 0 there
    lo = std::min(lo, v), hi = std::max(hi, v);
  }
  return widen(lo, hi);
}
Interval recip(const Interval& b) {
  if (contains(b, 0.0)) return kWhole;
  return widen(1.0 / b.hi, 1.0 / b.lo);
}
Interval div(const Interval& a, const Interval& b) {
  if (a.lo == 0.0 && a.hi == 0.0) return {0.0, 0.0};
  if (contains(b, 0.0)) return kWhole;
  return mul(a, recip(b));
}
// Does [lo, hi] contain c + 2 k pi for some integer k (conservatively)?
bool hits(const Interval& a, double c) {
  const double k = std::ceil((a.lo - c) / (2 * kPi) - 1e-9);
  return c + 2 * kPi * k <= a.hi + 1e-9;
}
Interval sin_i(const Interval& a) {
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || a.hi - a.lo >= 2 * kPi) return {-1, 1};
  const double s0 = std::sin(a.lo), s1 = std::sin(a.hi);
  Interval r = widen(std::min(s0, s1), std::max(s0, s1));
  if (hits(a, kPi / 2)) r.hi = 1;
  if (hits(a, -kPi / 2)) r.lo = -1;
  return clip(r, -1, 1);
}
Interval cos_i(const Interval& a) {
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || a.hi - a.lo >= 2 * kPi) return {-1, 1};
  const double c0 = std::cos(a.lo), c1 = std::cos(a.hi);
  Interval r = widen(std::min(c0, c1), std::max(c0, c1));
  if (hits(a, 0.0)) r.hi = 1;
  if (hits(a, kPi)) r.lo = -1;
  return clip(r, -1, 1);
}
Interval monotone(const Interval& a, double (*f)(double)) { return widen(f(a.lo), f(a.hi)); }

Interval ipow(const Interval& a, long n) {
  if (n == 0) return {1, 1};
  if (n < 0) return recip(ipow(a, -n));
  const double lo = std::pow(a.lo, static_cast<double>(n)), hi = std::pow(a.hi, static_cast<double>(n));
  if (n % 2 == 1) return widen(lo, hi);
  if (contains(a, 0.0)) return widen(0.0, std::max(lo, hi));
  return widen(std::min(lo, hi), std::max(lo, hi));
}
Interval pow_i(const Interval& a, const Interval& b) {
  if (point(b) && std::abs(b.lo) < 1e6 && b.lo == std::round(b.lo))
    return ipow(a, static_cast<long>(b.lo));
  if (a.hi < 0) return kWhole;
  const Interval base = clip(a, 0.0, kInf);  // a non-integer power is defined for a >= 0 only
  if (base.lo == 0.0) {
    if (b.lo > 0) {
      const double hi = std::max(std::pow(base.hi, b.lo), std::pow(base.hi, b.hi));
      return widen(0.0, hi);
    }
    return kWhole;
  }
  const double c[4] = {std::pow(base.lo, b.lo), std::pow(base.lo, b.hi), std::pow(base.hi, b.lo),
                       std::pow(base.hi, b.hi)};
  return widen(*std::min_element(c, c + 4), *std::max_element(c, c + 4));
}

// Tri-state truth of a comparison over boxes: 1 true, 0 false, -1 either.
int truth(const Expr& c, const Interval& a, const Interval& b) {
  switch (c.cmp) {
    case Cmp::kLt: return a.hi < b.lo ? 1 : a.lo >= b.hi ? 0 : -1;
    case Cmp::kLe: return a.hi <= b.lo ? 1 : a.lo > b.hi ? 0 : -1;
    case Cmp::kGt: return a.lo > b.hi ? 1 : a.hi <= b.lo ? 0 : -1;
    case Cmp::kGe: return a.lo >= b.hi ? 1 : a.hi < b.lo ? 0 : -1;
    case Cmp::kEq:
      return point(a) && point(b) && a.lo == b.lo ? 1 : (a.hi < b.lo || b.hi < a.lo) ? 0 : -1;
    case Cmp::kNe:
      return point(a) && point(b) && a.lo == b.lo ? 0 : (a.hi < b.lo || b.hi < a.lo) ? 1 : -1;
  }
  return -1;
}

Interval call_i(const Expr& e, const Interval& a, const Interval& b) {
  switch (e.fn) {
    case Fn::kSin: return sin_i(a);
    case Fn::kCos: return cos_i(a);
    case Fn::kTan:
      if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || a.hi - a.lo >= kPi || hits(a, kPi / 2) ||
          hits(a, -kPi / 2))
        return kWhole;
      return monotone(a, std::tan);
    case Fn::kAtan2: {  // atan2(y = a, x = b): corners, unless the box meets the cut x <= 0, y = 0
      if (b.lo <= 0 && contains(a, 0.0)) return {-kPi, kPi};
      const double c[4] = {std::atan2(a.lo, b.lo), std::atan2(a.lo, b.hi), std::atan2(a.hi, b.lo),
                           std::atan2(a.hi, b.hi)};
      return clip(widen(*std::min_element(c, c + 4), *std::max_element(c, c + 4)), -kPi, kPi);
    }
    case Fn::kExp: return clip(monotone(a, std::exp), 0.0, kInf);
    case Fn::kLog:
      if (a.hi < 0) return kWhole;
      return a.lo <= 0 ? Interval{-kInf, widen(std::log(a.hi), std::log(a.hi)).hi}
                       : monotone(a, std::log);
    case Fn::kSqrt:
      if (a.hi < 0) return kWhole;
      return clip(widen(std::sqrt(std::max(a.lo, 0.0)), std::sqrt(a.hi)), 0.0, kInf);
    case Fn::kAbs:
      if (contains(a, 0.0)) return {0.0, a.mag()};
      return {std::min(std::abs(a.lo), std::abs(a.hi)), a.mag()};
    case Fn::kMin: return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)};
    case Fn::kMax: return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
    case Fn::kTanh: return clip(monotone(a, std::tanh), -1, 1);
    case Fn::kHypot: {
      const double la = contains(a, 0.0) ? 0.0 : std::min(std::abs(a.lo), std::abs(a.hi));
      const double lb = contains(b, 0.0) ? 0.0 : std::min(std::abs(b.lo), std::abs(b.hi));
      return clip(widen(std::hypot(la, lb), std::hypot(a.mag(), b.mag())), 0.0, kInf);
    }
    case Fn::kSign: {
      auto s = [](double v) { return static_cast<double>((v > 0) - (v < 0)); };
      return {s(a.lo), s(a.hi)};
    }
    case Fn::kPow: return pow_i(a, b);
  }
  return kWhole;
}

}  // namespace

double Interval::mag() const { return std::max(std::abs(lo), std::abs(hi)); }

Interval evaluate(const Expr& e, const Interval* x, const Interval* u, const Interval* d,
                  const double* p) {
  auto ev = [&](std::size_t k) { return evaluate(*e.args[k], x, u, d, p); };
  switch (e.op) {
    case Op::kNumber: return {e.value, e.value};
    case Op::kVar:
      switch (e.kind) {
        case VarKind::kState: return x[e.index];
        case VarKind::kControl: return u[e.index];
        case VarKind::kDisturbance: return d[e.index];
        case VarKind::kParameter: return {p[e.index], p[e.index]};
      }
      return kWhole;
    case Op::kNeg: {
      const Interval a = ev(0);
      return {-a.hi, -a.lo};
    }
    case Op::kAdd: {
      const Interval a = ev(0), b = ev(1);
      return widen(a.lo + b.lo, a.hi + b.hi);
    }
    case Op::kSub: {
      const Interval a = ev(0), b = ev(1);
      return widen(a.lo - b.hi, a.hi - b.lo);
    }
    case Op::kMul: {
      const Interval a = ev(0), b = ev(1);
      if (&*e.args[0] == &*e.args[1]) return ipow(a, 2);  // a * a >= 0
      return mul(a, b);
    }
    case Op::kDiv: return div(ev(0), ev(1));
    case Op::kPow: return pow_i(ev(0), ev(1));
    case Op::kIf: {
      const Expr& c = *e.args[0];
      const int t = truth(c, evaluate(*c.args[0], x, u, d, p), evaluate(*c.args[1], x, u, d, p));
      if (t == 1) return ev(1);
      if (t == 0) return ev(2);
      const Interval a = ev(1), b = ev(2);
      return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
    }
    case Op::kCmp: return {0, 1};
    case Op::kCall: {
      const Interval a = ev(0), b = e.args.size() > 1 ? ev(1) : Interval{};
      return call_i(e, a, b);
    }
  }
  return kWhole;
}

BoundProblem bound_problem(const std::vector<ExprPtr>& f, std::vector<Interval> x,
                           std::vector<Interval> u, std::vector<Interval> d, std::vector<double> p) {
  BoundProblem b{f, {}, std::move(x), std::move(u), std::move(d), std::move(p)};
  for (const auto& fi : f) {
    std::vector<ExprPtr> row;
    for (std::size_t j = 0; j < f.size(); ++j)
      row.push_back(derivative(fi, VarKind::kState, static_cast<int>(j)));
    b.jacobian.push_back(std::move(row));
  }
  return b;
}

namespace {

// An upper bound on the spectral norm of every matrix J with |J_ij| <= m_ij: ||m||_2 (monotone
// on nonnegative matrices) by the Collatz-Wielandt bound on m^T m, and at most Frobenius.
double spectral_upper(const std::vector<double>& m, std::size_t n) {
  double frob = 0.0;
  for (double v : m) frob += v * v;
  frob = std::sqrt(frob);
  if (frob == 0.0 || !std::isfinite(frob)) return frob;
  std::vector<double> a(n * n, 0.0), x(n, 1.0), y(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < n; ++k) a[i * n + j] += m[k * n + i] * m[k * n + j];
  auto apply = [&] {
    for (std::size_t i = 0; i < n; ++i) {
      y[i] = 0.0;
      for (std::size_t j = 0; j < n; ++j) y[i] += a[i * n + j] * x[j];
    }
  };
  for (int it = 0; it < 40; ++it) {
    apply();
    const double top = *std::max_element(y.begin(), y.end());
    if (!(top > 0)) break;
    for (std::size_t i = 0; i < n; ++i) x[i] = std::max(y[i] / top, 1e-6);
  }
  apply();
  double cw = 0.0;
  for (std::size_t i = 0; i < n; ++i) cw = std::max(cw, y[i] / x[i]);
  return std::min(frob, std::sqrt(cw) * (1 + 1e-12));
}

// ||J||_2 at a point, from below (power iteration's Rayleigh quotient).
double spectral_lower(const std::vector<double>& j, std::size_t n) {
  std::vector<double> v(n, 1.0), w(n), z(n);
  double sigma = 0.0;
  for (int it = 0; it < 40; ++it) {
    double vv = 0.0, ww = 0.0;
    for (std::size_t r = 0; r < n; ++r) {
      w[r] = 0.0;
      for (std::size_t c = 0; c < n; ++c) w[r] += j[r * n + c] * v[c];
      ww += w[r] * w[r];
    }
    for (double e : v) vv += e * e;
    if (vv > 0) sigma = std::max(sigma, std::sqrt(ww / vv));
    for (std::size_t c = 0; c < n; ++c) {
      z[c] = 0.0;
      for (std::size_t r = 0; r < n; ++r) z[c] += j[r * n + c] * w[r];
    }
    double norm = 0.0;
    for (double e : z) norm = std::max(norm, std::abs(e));
    if (!(norm > 0) || !std::isfinite(norm)) break;
    for (std::size_t c = 0; c < n; ++c) v[c] = z[c] / norm;
  }
  return std::isfinite(sigma) ? sigma : 0.0;
}

struct Box {
  double upper;
  std::vector<Interval> iv;  // x, then u, then d
  bool operator<(const Box& o) const { return upper < o.upper; }
};

// The maximum over the box of an objective given by its interval upper bound and point value.
template <class Upper, class Lower>
void branch_and_bound(const std::vector<Interval>& root, const std::vector<bool>& relevant,
                      Upper&& upper, Lower&& lower, double rel_tol, std::size_t max_boxes,
                      double& bound, double& best) {
  auto center = [](const std::vector<Interval>& iv) {
    std::vector<double> c(iv.size());
    for (std::size_t k = 0; k < iv.size(); ++k) c[k] = 0.5 * (iv[k].lo + iv[k].hi);
    return c;
  };
  best = lower(center(root));
  std::priority_queue<Box> queue;
  queue.push({upper(root), root});
  for (std::size_t n = 0; n < max_boxes; ++n) {
    const Box top = queue.top();
    if (top.upper <= best * (1 + rel_tol) + 1e-12) break;
    std::size_t split = root.size();
    double widest = 0.0;
    for (std::size_t k = 0; k < root.size(); ++k) {
      const double w0 = root[k].hi - root[k].lo;
      if (!relevant[k] || !(w0 > 0)) continue;
      const double w = (top.iv[k].hi - top.iv[k].lo) / w0;
      if (w > widest) widest = w, split = k;
    }
    if (split == root.size() || widest < 1e-9) break;
    queue.pop();
    const double mid = 0.5 * (top.iv[split].lo + top.iv[split].hi);
    for (int half = 0; half < 2; ++half) {
      Box b{0.0, top.iv};
      (half ? b.iv[split].lo : b.iv[split].hi) = mid;
      b.upper = std::min(top.upper, upper(b.iv));
      best = std::max(best, lower(center(b.iv)));
      queue.push(std::move(b));
    }
  }
  bound = queue.top().upper;
}

}  // namespace

Bounds derive_bounds(const BoundProblem& b, double rel_tol, std::size_t max_boxes) {
  const std::size_t nx = b.x.size(), nu = b.u.size(), nd = b.d.size();
  std::vector<Interval> root = b.x;
  root.insert(root.end(), b.u.begin(), b.u.end());
  root.insert(root.end(), b.d.begin(), b.d.end());
  const double* p = b.p.data();
  auto relevant_of = [&](const std::vector<ExprPtr>& trees) {
    const Dependencies dep = dependencies(trees, nx, nu, nd);
    std::vector<bool> r(dep.states);
    r.insert(r.end(), dep.controls.begin(), dep.controls.end());
    r.insert(r.end(), dep.disturbances.begin(), dep.disturbances.end());
    return r;
  };
  Bounds out;
  {
    auto upper = [&](const std::vector<Interval>& iv) {
      double s = 0.0;
      for (const auto& fi : b.f) {
        const double m = evaluate(*fi, iv.data(), iv.data() + nx, iv.data() + nx + nu, p).mag();
        s += m * m;
      }
      return std::nextafter(std::sqrt(s), kInf);
    };
    auto lower = [&](const std::vector<double>& c) {
      double s = 0.0;
      for (const auto& fi : b.f) {
        const double v = evaluate(*fi, c.data(), c.data() + nx, c.data() + nx + nu, p);
        s += v * v;
      }
      return std::isfinite(s) ? std::sqrt(s) : 0.0;
    };
    branch_and_bound(root, relevant_of(b.f), upper, lower, rel_tol, max_boxes, out.speed,
                     out.speed_lower);
  }
  {
    std::vector<ExprPtr> all;
    for (const auto& row : b.jacobian) all.insert(all.end(), row.begin(), row.end());
    std::vector<double> m(nx * nx);
    auto upper = [&](const std::vector<Interval>& iv) {
      for (std::size_t k = 0; k < all.size(); ++k)
        m[k] = evaluate(*all[k], iv.data(), iv.data() + nx, iv.data() + nx + nu, p).mag();
      return spectral_upper(m, nx);
    };
    auto lower = [&](const std::vector<double>& c) {
      for (std::size_t k = 0; k < all.size(); ++k)
        m[k] = evaluate(*all[k], c.data(), c.data() + nx, c.data() + nx + nu, p);
      return spectral_lower(m, nx);
    };
    branch_and_bound(root, relevant_of(all), upper, lower, rel_tol, max_boxes, out.lipschitz,
                     out.lipschitz_lower);
  }
  return out;
}

}  // namespace hjtab::hjb::custom
