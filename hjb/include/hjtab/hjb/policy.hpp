// Optimal feedback from a solved table (issue 21): the gradient of the interpolated value and the
// optimal control (and, for games, disturbance) of the model that a built table's metadata names.
#pragma once
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

// V(x) as the caller serves it (the runtime's hjt_value, or a decoded table).
using ValueFn = std::function<double(std::span<const double> x)>;

// Central differences of `value` with the axis spacing h as step: (V(x+h) - V(x-h)) / 2h, one-sided
// (V(x) - V(x-h)) / h or (V(x+h) - V(x)) / h where the other step would leave a non-periodic axis
// of the grid's box; periodic axes wrap (the value function does it). For multilinear V this is
// the multilinear interpolant of the nodes' central differences.
std::vector<double> value_gradient(const Grid& grid, const ValueFn& value,
                                   std::span<const double> x);

// The optimal feedback of one situation of a set that `hjtab build` wrote (SL or level set).
struct Policy {
  std::string solver;                                         // "semi_lagrangian" or "levelset"
  std::string model;                                          // the model's spec name
  std::vector<std::string> control_names, disturbance_names;  // disturbance: games only
  // u*(x, p): argmin over the model's control set of [running control cost +] p . f(x, u) for
  // reaching (level-set "max" mode: argmax); SL: over the solve's control samples.
  std::function<std::vector<double>(std::span<const double> x, std::span<const double> p)> control;
  // d*(x, p), the disturbance playing against the control; empty for models without one.
  std::function<std::vector<double>(std::span<const double> x, std::span<const double> p)>
      disturbance;
  // f(x, u, d) into dx (d empty for models without a disturbance).
  std::function<void(std::span<const double> x, std::span<const double> u,
                     std::span<const double> d, std::span<double> dx)>
      dynamics;
  // Signed target function, <= 0 inside the target; empty when the problem has none.
  ValueFn target;
};

// The policy of the situation with `parameters` (named `names`, as stored in the set) from the
// set's metadata JSON (the spec without [grid], with its [[sweep]] list, as hjtab build stores it):
// each parameter's value is put at its sweep's key before the model and target are read.
// Throws hjtab::Error(kInvalidArgument) naming `source` when the metadata holds no spec.
Policy policy_from_metadata(const std::string& set_metadata_json, const Grid& grid,
                            const std::vector<std::string>& names,
                            std::span<const double> parameters, const std::string& source);

}  // namespace hjtab::hjb
