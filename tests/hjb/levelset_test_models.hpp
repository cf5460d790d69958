// Test-only Hamiltonians for the level-set solver: isotropic expansion at speed 1 in 2D.
// A user-defined model, to show the solver template accepts models outside the library.
#pragma once
#include <cmath>
#include <span>
#include <string_view>
#include <vector>

#include "hjtab/tables/grid.hpp"

namespace hjtab::test {

// x' = u, |u| <= 1, control minimises: H(p) = -|p|; phi_0 = |x - c| - r0 gives |x - c| - r0 - t
// wherever |x - c| > t (the viscosity solution min_{|y - x| <= t} phi_0(y)).
struct Expansion2D {
  static constexpr std::size_t kDim = 2;
  static constexpr std::string_view kName = "expansion2d";
  template <class R>
  struct Kernel {
    R hamiltonian(const R*, const std::size_t*, const R* p) const {
      return -std::sqrt(p[0] * p[0] + p[1] * p[1]);
    }
    void alpha(const R*, const std::size_t*, R* a) const { a[0] = a[1] = R(1); }
  };
  template <class R>
  Kernel<R> kernel(const Grid&) const {
    return {};
  }
  std::vector<double> optimal_control(std::span<const double>, std::span<const double> p) const {
    const double n = std::hypot(p[0], p[1]);
    return n > 0 ? std::vector<double>{-p[0] / n, -p[1] / n} : std::vector<double>{0.0, 0.0};
  }
};

}  // namespace hjtab::test
