// A model written in a spec ([model] name = "custom"): its dynamics f(x, u, d) compiled once to
// native code and loaded, with what every consumer derives from it. The one contract between the
// expression compiler (hjb/src/custom/) and the solvers that fly it (SL, level set).
#pragma once
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace hjtab::hjb {

// f(x, u, d, params) -> dx as the generated C defines it: plain double arrays in the spec's
// order (states, controls, disturbances, parameters); d may be null when there is none.
using CompiledDynamics = void (*)(const double* x, const double* u, const double* d,
                                  const double* params, double* dx);

// A named interval: a control or disturbance component's box, or a state's domain.
struct CustomBox {
  std::string name, unit;
  double lo = 0.0, hi = 0.0;
};

struct CustomModelInfo {
  std::vector<CustomBox> states;        // the grid axes, in order, with the grid's box
  std::vector<CustomBox> controls;      // at least one
  std::vector<CustomBox> disturbances;  // may be empty (no game)
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_values;
  std::vector<std::string> dynamics;  // per state, the expression as written
  // Derived from the expression tree:
  std::vector<bool> translation;  // per state: true when f depends on no coordinate of it
  bool affine_in_u = false;       // f = a(x, d) + B(x, d) u
  bool affine_in_d = false;       // f = a(x, u) + E(x, u) d
  double lipschitz_bound = 0.0;   // K_f on states x controls x disturbances (or the user's)
  double speed_bound = 0.0;       // K, the same box (or the user's)
  bool bounds_from_user = false;  // K_f and K given in the spec
  std::array<int, 3> se2_axes{-1, -1, -1};  // x, y, heading when the spec declares them
  std::string source_hash;                  // hex hash of the generated C (the cache key)
};

struct CompiledModel {
  CustomModelInfo info;
  CompiledDynamics f = nullptr;
  std::shared_ptr<void> library;  // the loaded shared object; f is valid while this lives

  std::size_t state_dim() const { return info.states.size(); }
  std::size_t control_dim() const { return info.controls.size(); }
  std::size_t disturbance_dim() const { return info.disturbances.size(); }
  void dynamics(const double* x, const double* u, const double* d, double* dx) const {
    f(x, u, d, info.parameter_values.data(), dx);
  }
};

}  // namespace hjtab::hjb
