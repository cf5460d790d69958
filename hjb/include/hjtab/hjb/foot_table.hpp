// Precomputed characteristic feet for the semi-Lagrangian sweep: when f does not depend on some
// states (translation axes), a foot's cell offset and weights depend only on the other states.
#pragma once
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "hjtab/error.hpp"
#include "hjtab/hjb/grid_axes.hpp"
#include "hjtab/tables/grid.hpp"

namespace hjtab::hjb {

// The states f(x, u) does not depend on: a model may declare
//   static constexpr std::array<bool, kStateDim> kTranslationAxes
// (true where f is independent of that state); otherwise none is assumed.
template <class M>
constexpr std::array<bool, M::kStateDim> translation_axes() {
  if constexpr (requires { M::kTranslationAxes; })
    return M::kTranslationAxes;
  else
    return {};
}
// The same for a model value: a model whose translation axes are known only at run time (a
// custom model) has a member translation_axes(), which the solver prefers.
template <class M>
std::array<bool, M::kStateDim> translation_axes(const M& model) {
  if constexpr (requires { model.translation_axes(); })
    return model.translation_axes();
  else
    return translation_axes<M>();
}

namespace detail {

// One foot of one (layer, control): the flat offsets of its 2^D corners relative to the node and
// their weights; `exit` when it leaves along a layer axis; `self` the node's own weight among
// the corners (Gauss-Seidel solves for it).
template <std::size_t D>
struct FootEntry {
  static constexpr std::size_t kCorners = std::size_t{1} << D;
  std::array<double, kCorners> w{};
  std::array<std::int32_t, kCorners> off{};
  std::array<std::int32_t, D> cell{};  // lower corner's offset in cells along translation axes
  double self = 0.0;
  double inv_den = 1.0;  // 1 / (1 - beta0 self), see FootTable::set_discount
  std::int32_t exit = 0;
};

// The feet of every (layer, control) and each node's layer. A layer is a node of the grid spanned
// by the non-translation axes. Nodes whose feet could cross the box of a translation axis
// (within `reach` of its ends) are marked (edge_layer) and check each foot against their window.
template <std::size_t D>
class FootTable {
 public:
  static constexpr std::size_t kCorners = std::size_t{1} << D;

  // foot(x, j, y) writes the foot of state x under control j. Returns false (table unused) when
  // no axis is a translation axis or the table would exceed max_bytes.
  template <class FootFn>
  bool build(const Grid& grid, const std::array<bool, D>& free, std::size_t controls, bool clamp,
             FootFn&& foot, double max_bytes = 64e6) {
    enabled_ = false;
    controls_ = controls;
    std::size_t layers = 1, nfree = 0;
    for (std::size_t k = 0; k < D; ++k) {
      if (free[k])
        ++nfree;
      else
        layers *= grid.axis(k).n;
    }
    const double bytes =
        static_cast<double>(layers) * static_cast<double>(controls) * sizeof(FootEntry<D>) +
        4.0 * static_cast<double>(grid.size());
    if (nfree == 0 || bytes > max_bytes ||
        grid.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
      return false;
    const GridAxes<D> axes(grid);
    const std::array<std::size_t, D> n = axes.n, stride = axes.stride;
    entries_.assign(layers * controls, FootEntry<D>{});
    reach_lo_.fill(0);
    reach_hi_.fill(0);
    std::array<double, D> x{};
    std::array<std::size_t, D> idx{};
    for (std::size_t l = 0; l < layers; ++l) {
      // The layer's representative node: translation axes at index 0.
      std::size_t rest = l;
      for (std::size_t k = D; k-- > 0;) {
        if (free[k]) {
          idx[k] = 0;
        } else {
          idx[k] = rest % n[k];
          rest /= n[k];
        }
      }
      std::size_t flat = 0;
      for (std::size_t k = 0; k < D; ++k) flat += idx[k] * stride[k];
      grid.node_coordinates(flat, x);
      for (std::size_t j = 0; j < controls; ++j) {
        double y[D];
        foot(x.data(), j, y);
        for (std::size_t k = 0; k < D; ++k)
          if (!std::isfinite(y[k])) refuse_foot(x, j, k, y[k]);
        FootEntry<D>& e = entries_[l * controls + j];
        std::array<double, D> t{};
        std::array<std::int64_t, D> lo{}, hi{};
        for (std::size_t k = 0; k < D; ++k) {
          const double inv_h = axes.inv_h[k];
          const auto st = static_cast<std::int64_t>(stride[k]);
          if (free[k]) {
            const double s = (y[k] - x[k]) * inv_h;  // offset in cells, the same for every node
            const double o = std::floor(s);
            const auto oi = static_cast<std::int64_t>(o);
            t[k] = s - o;
            e.cell[k] = static_cast<std::int32_t>(oi);
            lo[k] = oi * st;
            hi[k] = (oi + 1) * st;
            reach_lo_[k] = std::min<std::int64_t>(reach_lo_[k], oi);
            reach_hi_[k] = std::max<std::int64_t>(reach_hi_[k], oi + 1);
            continue;
          }
          std::size_t i0;  // GridKernel's cell (GridAxes::locate); outside and not clamped: exit
          if (!axes.locate(k, y[k], clamp, i0, t[k])) {
            e.exit = 1;
            continue;
          }
          const std::size_t i1 = axes.next(k, i0);
          const auto here = static_cast<std::int64_t>(idx[k]);
          lo[k] = (static_cast<std::int64_t>(i0) - here) * st;
          hi[k] = (static_cast<std::int64_t>(i1) - here) * st;
        }
        if (e.exit) continue;  // weights 0: the solver uses the exit cost
        // Corner m takes the upper end along axis k where bit D-1-k of m is set (GridKernel's
        // order).
        for (std::size_t m = 0; m < kCorners; ++m) {
          std::int64_t o = 0;
          double w = 1.0;
          for (std::size_t k = 0; k < D; ++k) {
            const bool up = (m >> (D - 1 - k)) & 1u;
            o += up ? hi[k] : lo[k];
            w *= up ? t[k] : 1.0 - t[k];
          }
          e.off[m] = static_cast<std::int32_t>(o);
          e.w[m] = w;
          if (o == 0) e.self += w;
        }
      }
    }
    // Each node's layer, or -1 near the ends of a translation axis.
    layer_of_.assign(grid.size(), -1);
    for (std::size_t i = 0; i < grid.size(); ++i) {
      std::size_t rest = i, l = 0, scale = 1;
      bool inside = true;
      for (std::size_t k = D; k-- > 0;) {
        const auto ik = static_cast<std::int64_t>(rest % n[k]);
        rest /= n[k];
        if (free[k]) {
          inside = inside && ik + reach_lo_[k] >= 0 &&
                   ik + reach_hi_[k] <= static_cast<std::int64_t>(n[k]) - 1;
        } else {
          l += static_cast<std::size_t>(ik) * scale;
          scale *= n[k];
        }
      }
      layer_of_[i] = inside ? static_cast<std::int32_t>(l) : -2 - static_cast<std::int32_t>(l);
    }
    free_ = free;
    n_ = n;
    stride_ = stride;
    enabled_ = true;
    return true;
  }

  // Precomputes inv_den of every entry for the discount factor beta0 most nodes share.
  void set_discount(double beta0) {
    for (auto& e : entries_) e.inv_den = 1.0 / (1.0 - beta0 * e.self);
  }

  bool enabled() const { return enabled_; }
  // The layer of node i, or a negative number for a node near the end of a translation axis.
  std::int32_t layer_of(std::size_t i) const { return layer_of_[i]; }
  // For such a node: its layer, and the window of cell offsets whose corners stay on the grid.
  static std::int32_t edge_layer(std::int32_t code) { return -2 - code; }
  struct Window {
    std::array<std::int32_t, D> lo, hi;
  };
  Window window(std::size_t i) const {
    Window w;
    for (std::size_t k = 0; k < D; ++k) {
      const auto ik = static_cast<std::int32_t>((i / stride_[k]) % n_[k]);
      w.lo[k] = free_[k] ? -ik : std::numeric_limits<std::int32_t>::min();
      w.hi[k] = free_[k] ? static_cast<std::int32_t>(n_[k]) - 2 - ik
                         : std::numeric_limits<std::int32_t>::max();
    }
    return w;
  }
  // Whether every corner of e lies on the grid for a node with window w (then the table's foot
  // is the per-node foot: no clamping, no exit along a translation axis).
  static bool fits(const FootEntry<D>& e, const Window& w) {
    bool ok = true;
    for (std::size_t k = 0; k < D; ++k) ok = ok && e.cell[k] >= w.lo[k] && e.cell[k] <= w.hi[k];
    return ok;
  }
  const FootEntry<D>* layer(std::int32_t l) const {
    return &entries_[static_cast<std::size_t>(l) * controls_];
  }
  // Cells a foot moves along axis k at most, down (<= 0) and up (>= 1, the upper corner).
  std::int64_t reach_lo(std::size_t k) const { return reach_lo_[k]; }
  std::int64_t reach_hi(std::size_t k) const { return reach_hi_[k]; }

  // Multilinear interpolation of v at the foot e of node i (not an exit entry), summed as a tree.
  static double interpolate(const double* v, std::size_t i, const FootEntry<D>& e) {
    const double* vi = v + i;
    double c[kCorners];
    for (std::size_t m = 0; m < kCorners; ++m) c[m] = e.w[m] * vi[e.off[m]];
    for (std::size_t half = kCorners / 2; half > 0; half /= 2)
      for (std::size_t m = 0; m < half; ++m) c[m] += c[m + half];
    return c[0];
  }

 private:
  // A non-finite foot cannot be located on the grid (its cell index would be undefined).
  [[noreturn]] static void refuse_foot(const std::array<double, D>& x, std::size_t control,
                                       std::size_t axis, double value) {
    std::string at = "[";
    for (std::size_t k = 0; k < D; ++k) at += (k ? ", " : "") + std::to_string(x[k]);
    throw Error(ErrorCode::kNumerical,
                "semi-Lagrangian: the foot of x = " + at + "] under control " +
                    std::to_string(control) + " is " + std::to_string(value) + " on axis " +
                    std::to_string(axis) + "; the model's dynamics give a non-finite state there");
  }

  bool enabled_ = false;
  std::size_t controls_ = 0;
  std::vector<FootEntry<D>> entries_;
  std::vector<std::int32_t> layer_of_;
  std::array<std::int64_t, D> reach_lo_{}, reach_hi_{};
  std::array<bool, D> free_{};
  std::array<std::size_t, D> n_{}, stride_{};
};

}  // namespace detail
}  // namespace hjtab::hjb
