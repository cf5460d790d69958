// What the custom-model code derives from the expression trees: dependencies (translation
// axes), affinity in the controls and disturbances, symbolic derivatives, and the bounds K_f and
// K by interval arithmetic with branch and bound over the state x control x disturbance box.
#pragma once
#include <array>
#include <vector>

#include "hjtab/hjb/custom/expr.hpp"

namespace hjtab::hjb::custom {

// Per kind (state, control, disturbance), the indices an expression reads.
struct Dependencies {
  std::vector<bool> states, controls, disturbances;
};
Dependencies dependencies(const std::vector<ExprPtr>& f, std::size_t nx, std::size_t nu,
                          std::size_t nd);

// Whether every component of f is affine in the variables of `kind` (a linearity walk on the
// tree: products of two dependent factors, dependent divisors, exponents, functions and
// conditions on them are not affine). Conservative: false may be returned for an affine f
// written in a non-affine way (u*u - u*u).
bool affine_in(const std::vector<ExprPtr>& f, VarKind kind);

// d e / d var(kind, index), simplified (0 and 1 folded). Derivatives of the kinks of abs, min,
// max, sign and if are taken on either side (a Lipschitz bound then holds piecewise).
ExprPtr derivative(const ExprPtr& e, VarKind kind, int index);

// Plain evaluation (the reference for the generated C; used for the bounds' lower estimates).
double evaluate(const Expr& e, const double* x, const double* u, const double* d,
                const double* p);

// A closed interval; lo > hi never occurs (an empty result is widened to the whole line).
struct Interval {
  double lo = 0.0, hi = 0.0;
  double mag() const;  // max |v| over the interval
};
// Interval evaluation over boxes of x, u, d (p is exact), rounded outwards: contains e(x, u, d)
// for every point of the boxes where e is defined.
Interval evaluate(const Expr& e, const Interval* x, const Interval* u, const Interval* d,
                  const double* p);

// The box and the trees the bounds are computed on.
struct BoundProblem {
  std::vector<ExprPtr> f;                        // per state
  std::vector<std::vector<ExprPtr>> jacobian;    // [i][j] = d f_i / d x_j
  std::vector<Interval> x, u, d;                 // the boxes
  std::vector<double> p;                         // parameter values
};
BoundProblem bound_problem(const std::vector<ExprPtr>& f, std::vector<Interval> x,
                           std::vector<Interval> u, std::vector<Interval> d, std::vector<double> p);

struct Bounds {
  double lipschitz = 0.0;        // K_f >= sup ||df/dx||_2 over the box
  double speed = 0.0;            // K >= sup |f|_2 over the box
  double lipschitz_lower = 0.0;  // the largest value found at a point (K_f is at most ... above)
  double speed_lower = 0.0;
};
// Branch and bound: the box is split along its widest relevant dimension until the interval
// bound is within `rel_tol` of the best point value or `max_boxes` boxes were examined.
Bounds derive_bounds(const BoundProblem& b, double rel_tol = 0.01, std::size_t max_boxes = 4000);

}  // namespace hjtab::hjb::custom
