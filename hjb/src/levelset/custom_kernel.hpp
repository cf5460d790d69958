// The level-set kernels of a Custom model (the Engine's Kernel<R> contract, levelset/solver.hpp)
// over CustomTables, and CustomAt<D, K>: the compile-time model that detail::solve instantiates.
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string_view>
#include <type_traits>
#include <vector>

#include "custom_tables.hpp"

namespace hjtab::levelset::detail {

// The tables in the kernel's precision (shared, not copied, in double).
template <class R>
std::shared_ptr<const std::vector<R>> as_precision(const std::shared_ptr<const std::vector<double>>& v) {
  if constexpr (std::is_same_v<R, double>) {
    return v;
  } else {
    return std::make_shared<const std::vector<R>>(v->begin(), v->end());
  }
}

// Affine: H = p . a + sign (sum_j |p . r_j B_j| - sum_l |p . r_l E_l|), per layer record
// [a, r_1 B_1 .. r_nu B_nu, r_1 E_1 .. r_nd E_nd].
template <class R, std::size_t D>
struct CustomAffineKernel {
  std::shared_ptr<const std::vector<R>> store;
  const R* t = nullptr;
  std::array<std::size_t, D> st{};  // layer stride x record width per axis
  int nu = 0, nd = 0;
  R sign = R(-1);

  const R* record(const std::size_t* idx) const {
    std::size_t o = 0;
    for (std::size_t k = 0; k < D; ++k) o += idx[k] * st[k];
    return t + o;
  }
  static R dot(const R* p, const R* c) {
    R s = p[0] * c[0];
    for (std::size_t k = 1; k < D; ++k) s += p[k] * c[k];
    return s;
  }
  R hamiltonian(const R*, const std::size_t* idx, const R* p) const {
    const R* c = record(idx);
    const R h = dot(p, c);
    R u = R(0), d = R(0);
    for (int j = 0; j < nu; ++j) u += std::abs(dot(p, c + D * (1 + j)));
    for (int l = 0; l < nd; ++l) d += std::abs(dot(p, c + D * (1 + nu + l)));
    return h + sign * (u - d);
  }
  // The exact bound of |f_k| over the boxes: |a_k| + sum of the columns' |entries|.
  void alpha(const R*, const std::size_t* idx, R* a) const {
    const R* c = record(idx);
    for (std::size_t k = 0; k < D; ++k) a[k] = std::abs(c[k]);
    for (int j = 0; j < nu + nd; ++j)
      for (std::size_t k = 0; k < D; ++k) a[k] += std::abs(c[D * (1 + j) + k]);
  }
};

// The same with the bound over a costate box [lo, hi]: dH/dp = a + sum_c s_c sgn(p . col_c) col_c
// (s_c = sign for a control column, -sign for a disturbance's); a column whose p . col keeps one
// sign on the box adds to the fixed part, one that can change sign adds |col_k| either way.
template <class R, std::size_t D>
struct CustomAffineCostateKernel : CustomAffineKernel<R, D> {
  void alpha_range(const R*, const std::size_t* idx, const R* lo, const R* hi, R* a) const {
    const R* c = this->record(idx);
    std::array<R, D> fixed{}, free{};
    for (std::size_t k = 0; k < D; ++k) fixed[k] = c[k];
    const int cols = this->nu + this->nd;
    for (int j = 0; j < cols; ++j) {
      const R* col = c + D * (1 + j);
      R qlo = R(0), qhi = R(0);
      for (std::size_t k = 0; k < D; ++k) {
        qlo += col[k] >= 0 ? col[k] * lo[k] : col[k] * hi[k];
        qhi += col[k] >= 0 ? col[k] * hi[k] : col[k] * lo[k];
      }
      const R s = j < this->nu ? this->sign : -this->sign;
      if (qlo > 0) {
        for (std::size_t k = 0; k < D; ++k) fixed[k] += s * col[k];
      } else if (qhi < 0) {
        for (std::size_t k = 0; k < D; ++k) fixed[k] -= s * col[k];
      } else {
        for (std::size_t k = 0; k < D; ++k) free[k] += std::abs(col[k]);
      }
    }
    for (std::size_t k = 0; k < D; ++k) a[k] = std::abs(fixed[k]) + free[k];
  }
};

// Sampled: H = min_s max_t p . f(x, u_s, d_t) (reach) or max_s min_t (avoid), from the stored
// samples or, over the memory bound, by calling f; alpha = max over samples of |f_k| per layer.
template <class R, std::size_t D>
struct CustomSampledKernel {
  std::shared_ptr<const std::vector<R>> store, alpha_store;
  const R* t = nullptr;      // null: call f
  const R* bound = nullptr;  // per layer, D each
  std::array<std::size_t, D> layer{};
  std::size_t width = 0, u_count = 1, d_count = 1, nu = 0, nd = 0;
  R sign = R(-1);
  std::shared_ptr<const CustomTables> tables;  // samples, f and coordinates for the call path

  std::size_t layer_of(const std::size_t* idx) const {
    std::size_t o = 0;
    for (std::size_t k = 0; k < D; ++k) o += idx[k] * layer[k];
    return o;
  }
  R hamiltonian(const R*, const std::size_t* idx, const R* p) const {
    const bool minimise = sign < 0;
    R best = minimise ? std::numeric_limits<R>::infinity() : -std::numeric_limits<R>::infinity();
    std::array<double, D> x{}, dx{};
    const R* rec = t ? t + layer_of(idx) * width : nullptr;
    if (!rec)
      for (std::size_t k = 0; k < D; ++k) x[k] = tables->coords[k][idx[k]];
    for (std::size_t s = 0; s < u_count; ++s) {
      R inner = minimise ? -std::numeric_limits<R>::infinity() : std::numeric_limits<R>::infinity();
      for (std::size_t q = 0; q < d_count; ++q) {
        R v = R(0);
        if (rec) {
          const R* f = rec + (s * d_count + q) * D;
          for (std::size_t k = 0; k < D; ++k) v += p[k] * f[k];
        } else {
          tables->model->dynamics(x.data(), tables->u_samples.data() + s * nu,
                                  nd ? tables->d_samples.data() + q * nd : nullptr, dx.data());
          for (std::size_t k = 0; k < D; ++k) v += p[k] * static_cast<R>(dx[k]);
        }
        inner = minimise ? std::max(inner, v) : std::min(inner, v);
      }
      best = minimise ? std::min(best, inner) : std::max(best, inner);
    }
    return best;
  }
  void alpha(const R*, const std::size_t* idx, R* a) const {
    const R* b = bound + layer_of(idx) * D;
    for (std::size_t k = 0; k < D; ++k) a[k] = b[k];
  }
};

template <class R, std::size_t D, class K>
void fill_affine(const CustomTables& tb, K& k) {
  k.store = as_precision<R>(tb.values);
  k.t = k.store->data();
  for (std::size_t a = 0; a < D; ++a) k.st[a] = tb.layer_stride[a] * tb.width;
  k.nu = static_cast<int>(tb.nu);
  k.nd = static_cast<int>(tb.nd);
  k.sign = static_cast<R>(tb.sign);
}

template <std::size_t D>
struct CustomAffineAt {
  template <class R>
  using Kernel = CustomAffineKernel<R, D>;
};
template <std::size_t D>
struct CustomCostateAt {
  template <class R>
  using Kernel = CustomAffineCostateKernel<R, D>;
};
template <std::size_t D>
struct CustomSampledAt {
  template <class R>
  using Kernel = CustomSampledKernel<R, D>;
};

// The compile-time model detail::solve and solve_levelset_slab instantiate: D states, the kernel
// family Family, over tables built before (build_custom_tables).
template <std::size_t D, template <std::size_t> class Family>
struct CustomAt {
  static constexpr std::size_t kDim = D;
  static constexpr std::string_view kName = "custom";
  std::shared_ptr<const CustomTables> tables;

  template <class R>
  typename Family<D>::template Kernel<R> kernel(const Grid&) const {
    typename Family<D>::template Kernel<R> k;
    const CustomTables& tb = *tables;
    if constexpr (std::is_same_v<Family<D>, CustomSampledAt<D>>) {
      if (!tb.values->empty()) {
        k.store = as_precision<R>(tb.values);
        k.t = k.store->data();
      }
      k.alpha_store = as_precision<R>(tb.alpha);
      k.bound = k.alpha_store->data();
      for (std::size_t a = 0; a < D; ++a) k.layer[a] = tb.layer_stride[a];
      k.width = tb.width;
      k.u_count = tb.u_count;
      k.d_count = tb.d_count;
      k.nu = tb.nu;
      k.nd = tb.nd;
      k.sign = static_cast<R>(tb.sign);
      k.tables = tables;
    } else {
      fill_affine<R, D>(tb, k);
    }
    return k;
  }
};

}  // namespace hjtab::levelset::detail
