// Tree walks of the custom-model analysis: dependencies, the linearity walk behind affinity,
// symbolic derivatives and plain evaluation (the interval side is in expr_interval.cpp).
#include <cmath>

#include "hjtab/hjb/custom/analysis.hpp"

namespace hjtab::hjb::custom {

namespace {

void collect(const Expr& e, Dependencies& d) {
  if (e.op == Op::kVar) {
    const auto k = static_cast<std::size_t>(e.index);
    if (e.kind == VarKind::kState && k < d.states.size()) d.states[k] = true;
    if (e.kind == VarKind::kControl && k < d.controls.size()) d.controls[k] = true;
    if (e.kind == VarKind::kDisturbance && k < d.disturbances.size()) d.disturbances[k] = true;
  }
  for (const auto& a : e.args) collect(*a, d);
}

// 0: independent of `kind`, 1: affine in it, 2: not affine.
int degree(const Expr& e, VarKind kind) {
  auto deg = [&](std::size_t k) { return degree(*e.args[k], kind); };
  switch (e.op) {
    case Op::kNumber: return 0;
    case Op::kVar: return e.kind == kind ? 1 : 0;
    case Op::kNeg: return deg(0);
    case Op::kAdd:
    case Op::kSub: return std::max(deg(0), deg(1));
    case Op::kMul: return std::min(2, deg(0) + deg(1));
    case Op::kDiv: return deg(1) > 0 ? 2 : deg(0);
    case Op::kPow: {
      const int a = deg(0), b = deg(1);
      if (a == 0 && b == 0) return 0;
      const Expr& ex = *e.args[1];
      if (b == 0 && ex.op == Op::kNumber && ex.value == 1.0) return a;
      return 2;
    }
    case Op::kCall:
      for (std::size_t k = 0; k < e.args.size(); ++k)
        if (deg(k) > 0) return 2;
      return 0;
    case Op::kIf: return deg(0) > 0 ? 2 : std::max(deg(1), deg(2));
    case Op::kCmp: return std::max(deg(0), deg(1)) > 0 ? 2 : 0;
  }
  return 2;
}

bool is_number(const ExprPtr& e, double v) { return e->op == Op::kNumber && e->value == v; }

// Constructors that fold the zeros and ones the derivative rules produce.
ExprPtr s_add(ExprPtr a, ExprPtr b) {
  if (is_number(a, 0)) return b;
  if (is_number(b, 0)) return a;
  return binary(Op::kAdd, std::move(a), std::move(b));
}
ExprPtr s_neg(ExprPtr a) {
  if (a->op == Op::kNumber) return number(-a->value);
  return unary(Op::kNeg, std::move(a));
}
ExprPtr s_sub(ExprPtr a, ExprPtr b) {
  if (is_number(b, 0)) return a;
  if (is_number(a, 0)) return s_neg(std::move(b));
  return binary(Op::kSub, std::move(a), std::move(b));
}
ExprPtr s_mul(ExprPtr a, ExprPtr b) {
  if (is_number(a, 0) || is_number(b, 0)) return number(0);
  if (is_number(a, 1)) return b;
  if (is_number(b, 1)) return a;
  return binary(Op::kMul, std::move(a), std::move(b));
}
ExprPtr s_div(ExprPtr a, ExprPtr b) {
  if (is_number(a, 0)) return number(0);
  if (is_number(b, 1)) return a;
  return binary(Op::kDiv, std::move(a), std::move(b));
}

ExprPtr d_pow(const ExprPtr& a, const ExprPtr& b, const ExprPtr& da, const ExprPtr& db) {
  if (is_number(db, 0)) {
    if (is_number(da, 0)) return number(0);
    const ExprPtr lower = b->op == Op::kNumber ? number(b->value - 1.0) : s_sub(b, number(1));
    return s_mul(s_mul(b, binary(Op::kPow, a, lower)), da);
  }
  // a^b (b' log a + b a' / a)
  return s_mul(binary(Op::kPow, a, b),
               s_add(s_mul(db, call(Fn::kLog, {a})), s_div(s_mul(b, da), a)));
}

}  // namespace

Dependencies dependencies(const std::vector<ExprPtr>& f, std::size_t nx, std::size_t nu,
                          std::size_t nd) {
  Dependencies d{std::vector<bool>(nx), std::vector<bool>(nu), std::vector<bool>(nd)};
  for (const auto& e : f) collect(*e, d);
  return d;
}

bool affine_in(const std::vector<ExprPtr>& f, VarKind kind) {
  for (const auto& e : f)
    if (degree(*e, kind) > 1) return false;
  return true;
}

ExprPtr derivative(const ExprPtr& e, VarKind kind, int index) {
  auto d = [&](std::size_t k) { return derivative(e->args[k], kind, index); };
  const auto& a = e->args;
  switch (e->op) {
    case Op::kNumber: return number(0);
    case Op::kVar: return number(e->kind == kind && e->index == index ? 1 : 0);
    case Op::kNeg: return s_neg(d(0));
    case Op::kAdd: return s_add(d(0), d(1));
    case Op::kSub: return s_sub(d(0), d(1));
    case Op::kMul: return s_add(s_mul(d(0), a[1]), s_mul(a[0], d(1)));
    case Op::kDiv: {
      const ExprPtr da = d(0), db = d(1);
      return s_sub(s_div(da, a[1]), s_div(s_mul(a[0], db), s_mul(a[1], a[1])));
    }
    case Op::kPow: return d_pow(a[0], a[1], d(0), d(1));
    case Op::kIf: {
      const ExprPtr da = d(1), db = d(2);
      if (is_number(da, 0) && is_number(db, 0)) return number(0);
      return conditional(a[0], da, db);
    }
    case Op::kCmp: return number(0);
    case Op::kCall: break;
  }
  const ExprPtr d0 = d(0);
  const ExprPtr d1 = a.size() > 1 ? d(1) : number(0);
  if (is_number(d0, 0) && is_number(d1, 0)) return number(0);
  switch (e->fn) {
    case Fn::kSin: return s_mul(call(Fn::kCos, {a[0]}), d0);
    case Fn::kCos: return s_neg(s_mul(call(Fn::kSin, {a[0]}), d0));
    case Fn::kTan: {
      const ExprPtr t = call(Fn::kTan, {a[0]});
      return s_mul(s_add(number(1), s_mul(t, t)), d0);
    }
    case Fn::kAtan2:  // atan2(y, x): (x y' - y x') / (x^2 + y^2)
      return s_div(s_sub(s_mul(a[1], d0), s_mul(a[0], d1)),
                   s_add(s_mul(a[0], a[0]), s_mul(a[1], a[1])));
    case Fn::kExp: return s_mul(call(Fn::kExp, {a[0]}), d0);
    case Fn::kLog: return s_div(d0, a[0]);
    case Fn::kSqrt: return s_div(d0, s_mul(number(2), call(Fn::kSqrt, {a[0]})));
    case Fn::kAbs: return s_mul(call(Fn::kSign, {a[0]}), d0);
    case Fn::kMin: return conditional(compare(Cmp::kLe, a[0], a[1]), d0, d1);
    case Fn::kMax: return conditional(compare(Cmp::kGe, a[0], a[1]), d0, d1);
    case Fn::kTanh: {
      const ExprPtr t = call(Fn::kTanh, {a[0]});
      return s_mul(s_sub(number(1), s_mul(t, t)), d0);
    }
    case Fn::kHypot:
      return s_div(s_add(s_mul(a[0], d0), s_mul(a[1], d1)), call(Fn::kHypot, {a[0], a[1]}));
    case Fn::kSign: return number(0);
    case Fn::kPow: return d_pow(a[0], a[1], d0, d1);
  }
  return number(0);
}

double evaluate(const Expr& e, const double* x, const double* u, const double* d,
                const double* p) {
  auto ev = [&](std::size_t k) { return evaluate(*e.args[k], x, u, d, p); };
  switch (e.op) {
    case Op::kNumber: return e.value;
    case Op::kVar:
      switch (e.kind) {
        case VarKind::kState: return x[e.index];
        case VarKind::kControl: return u[e.index];
        case VarKind::kDisturbance: return d[e.index];
        case VarKind::kParameter: return p[e.index];
      }
      return 0.0;
    case Op::kNeg: return -ev(0);
    case Op::kAdd: return ev(0) + ev(1);
    case Op::kSub: return ev(0) - ev(1);
    case Op::kMul: return ev(0) * ev(1);
    case Op::kDiv: return ev(0) / ev(1);
    case Op::kPow: return std::pow(ev(0), ev(1));
    case Op::kIf: return ev(0) != 0.0 ? ev(1) : ev(2);
    case Op::kCmp: {
      const double a = ev(0), b = ev(1);
      switch (e.cmp) {
        case Cmp::kLt: return a < b;
        case Cmp::kLe: return a <= b;
        case Cmp::kGt: return a > b;
        case Cmp::kGe: return a >= b;
        case Cmp::kEq: return a == b;
        case Cmp::kNe: return a != b;
      }
      return 0.0;
    }
    case Op::kCall: break;
  }
  const double a = ev(0), b = e.args.size() > 1 ? ev(1) : 0.0;
  switch (e.fn) {
    case Fn::kSin: return std::sin(a);
    case Fn::kCos: return std::cos(a);
    case Fn::kTan: return std::tan(a);
    case Fn::kAtan2: return std::atan2(a, b);
    case Fn::kExp: return std::exp(a);
    case Fn::kLog: return std::log(a);
    case Fn::kSqrt: return std::sqrt(a);
    case Fn::kAbs: return std::fabs(a);
    case Fn::kMin: return b < a ? b : a;
    case Fn::kMax: return a < b ? b : a;
    case Fn::kTanh: return std::tanh(a);
    case Fn::kHypot: return std::hypot(a, b);
    case Fn::kSign: return static_cast<double>((a > 0) - (a < 0));
    case Fn::kPow: return std::pow(a, b);
  }
  return 0.0;
}

}  // namespace hjtab::hjb::custom
