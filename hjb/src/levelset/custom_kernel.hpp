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

namespace hjtab::hjb::levelset::detail {

// The tables in the kernel's precision (shared, not copied, in double).
template <class R>
std::shared_ptr<const std::vector<R>> as_precision(const std::shared_ptr<const std::vector<double>>& v) {
  if constexpr (std::is_same_v<R, double>) {
    return v;
  } else {
    return std::make_shared<const std::vector<R>>(v->begin(), v->end());
  }
}

// Affine: H = p . a + sum_c s_c |p . col_c| (s_c = sign for the nu control columns r_j B_j,
// -sign for the disturbance columns r_l E_l); entry e of [a, col_1 .. col_C] read from its own
// table (the axes it varies along). C > 0 fixes the column count at compile time (the loops
// unroll: most models have one to three columns); C = 0 reads it at run time.
template <class R, std::size_t D, std::size_t C = 0>
struct CustomAffineKernel {
  static constexpr std::size_t kEntries = D * (1 + C);
  template <class T>
  using List = std::conditional_t<C != 0, std::array<T, kEntries>, std::vector<T>>;
  std::shared_ptr<const std::vector<R>> store;
  List<const R*> tab{};
  List<std::array<std::size_t, D>> st{};  // per entry, its table's stride per axis (0: constant)
  std::size_t nu = 0, cols = 0;
  R sign = R(-1);

  std::size_t columns() const { return C ? C : cols; }
  R entry(std::size_t e, const std::size_t* idx) const {
    std::size_t o = 0;
    for (std::size_t k = 0; k < D; ++k) o += idx[k] * st[e][k];
    return tab[e][o];
  }
  R dot(const R* p, std::size_t first, const std::size_t* idx) const {
    R s = p[0] * entry(first, idx);
    for (std::size_t k = 1; k < D; ++k) s += p[k] * entry(first + k, idx);
    return s;
  }
  // Summed in the order of the built-ins' Hamiltonians (air3D's to the bit).
  R hamiltonian(const R*, const std::size_t* idx, const R* p) const {
    R h = dot(p, 0, idx);
    for (std::size_t j = 0; j < columns(); ++j)
      h += (j < nu ? sign : -sign) * std::abs(dot(p, D * (1 + j), idx));
    return h;
  }
  // The exact bound of |f_k| over the boxes: |a_k| + sum of the columns' |entries|.
  void alpha(const R*, const std::size_t* idx, R* a) const {
    for (std::size_t k = 0; k < D; ++k) a[k] = std::abs(entry(k, idx));
    for (std::size_t j = 0; j < columns(); ++j)
      for (std::size_t k = 0; k < D; ++k) a[k] += std::abs(entry(D * (1 + j) + k, idx));
  }
};

// The same with the bound over a costate box [lo, hi]: dH/dp = a + sum_c s_c sgn(p . col_c) col_c
// (s_c = sign for a control column, -sign for a disturbance's); a column whose p . col keeps one
// sign on the box adds to the fixed part, one that can change sign adds |col_k| either way.
template <class R, std::size_t D>
struct CustomAffineCostateKernel : CustomAffineKernel<R, D, 0> {
  void alpha_range(const R*, const std::size_t* idx, const R* lo, const R* hi, R* a) const {
    std::array<R, D> fixed{}, free{}, col{};
    for (std::size_t k = 0; k < D; ++k) fixed[k] = this->entry(k, idx);
    for (std::size_t j = 0; j < this->cols; ++j) {
      R qlo = R(0), qhi = R(0);
      for (std::size_t k = 0; k < D; ++k) {
        col[k] = this->entry(D * (1 + j) + k, idx);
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
  const std::size_t entries = tb.width;
  if constexpr (requires { k.tab.resize(entries); }) {
    k.tab.resize(entries);
    k.st.resize(entries);
  }
  for (std::size_t e = 0; e < entries; ++e) {
    k.tab[e] = k.store->data() + tb.entry_offset[e];
    for (std::size_t a = 0; a < D; ++a) k.st[e][a] = tb.entry_stride[e * D + a];
  }
  k.nu = tb.nu;
  k.cols = tb.nu + tb.nd;
  k.sign = static_cast<R>(tb.sign);
}

template <std::size_t C>
struct CustomAffine {  // the family of C columns
  template <std::size_t D>
  struct At {
    template <class R>
    using Kernel = CustomAffineKernel<R, D, C>;
  };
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

}  // namespace hjtab::hjb::levelset::detail
