// Queries with the same operations, in the same order, as runtime/src/query.cpp, so an
// in-memory table answers exactly what `hjtab query` answers once it is written to .hjt.
#include "query.hpp"

#include <cmath>
#include <cstdint>

namespace hjtab::python {

namespace {

struct FastAxis {
  double lo, hi, inv_spacing;
  std::uint32_t n;
  bool periodic;
  std::uint64_t stride;
};

struct Located {
  std::uint64_t lo[kMaxDims], hi[kMaxDims];
  double w[kMaxDims];
  double delta[kMaxDims];  // x - clamped x (outside a non-periodic axis), else 0
  double outside2 = 0.0;
};

void fast_axes(const Grid& g, FastAxis* ax) {
  for (std::size_t k = 0; k < g.ndim(); ++k) {
    const Axis& a = g.axis(k);
    const double spacing = (a.hi - a.lo) / static_cast<double>(a.periodic ? a.n : a.n - 1);
    ax[k] = {a.lo, a.hi, 1.0 / spacing, static_cast<std::uint32_t>(a.n), a.periodic, g.stride(k)};
  }
}

// runtime/src/query.cpp locate_axis, line for line.
double locate_axis(const FastAxis& a, double x, std::uint32_t& i0, std::uint32_t& i1, double& w,
                   double& delta) {
  delta = 0.0;
  if (a.periodic) {
    double t = (x - a.lo) * a.inv_spacing;
    t -= a.n * std::floor(t / a.n);
    if (t >= a.n) t = 0.0;
    i0 = static_cast<std::uint32_t>(t);
    w = t - i0;
    i1 = i0 + 1 == a.n ? 0 : i0 + 1;
    return 0.0;
  }
  double outside2 = 0.0;
  if (x < a.lo) {
    outside2 = (a.lo - x) * (a.lo - x);
    delta = x - a.lo;
    x = a.lo;
  } else if (x > a.hi) {
    outside2 = (x - a.hi) * (x - a.hi);
    delta = x - a.hi;
    x = a.hi;
  }
  const double t = (x - a.lo) * a.inv_spacing;
  std::uint32_t i = static_cast<std::uint32_t>(t);
  if (i > a.n - 2) i = a.n - 2;
  i0 = i;
  i1 = i + 1;
  w = t - i;
  if (w > 1.0) w = 1.0;
  return outside2;
}

Located locate(std::size_t ndim, const FastAxis* ax, const double* x) {
  Located l;
  for (std::size_t k = 0; k < ndim; ++k) {
    std::uint32_t i0 = 0, i1 = 0;
    l.outside2 += locate_axis(ax[k], x[k], i0, i1, l.w[k], l.delta[k]);
    l.lo[k] = i0 * ax[k].stride;
    l.hi[k] = i1 * ax[k].stride;
  }
  return l;
}

// runtime blend(); with `axis` < ndim the weight of that axis is replaced by -1/+1 (its slope).
double blend(const double* v, const Located& l, std::size_t ndim, std::size_t axis = kMaxDims) {
  double sum = 0.0;
  const std::uint32_t corners = 1u << ndim;
  for (std::uint32_t c = 0; c < corners; ++c) {
    std::uint64_t index = 0;
    double weight = 1.0;
    for (std::uint32_t k = 0; k < ndim; ++k) {
      const bool upper = (c >> k) & 1u;
      index += upper ? l.hi[k] : l.lo[k];
      if (k == axis)
        weight *= upper ? 1.0 : -1.0;
      else
        weight *= upper ? l.w[k] : 1.0 - l.w[k];
    }
    sum += weight * v[index];
  }
  return sum;
}

}  // namespace

std::size_t query_values(const Grid& grid, std::span<const double> values, double outside_slope,
                         const double* points, std::size_t count, double* out) {
  FastAxis ax[kMaxDims];
  fast_axes(grid, ax);
  const std::size_t d = grid.ndim();
  std::size_t outside = 0;
  for (std::size_t n = 0; n < count; ++n) {
    const Located l = locate(d, ax, points + n * d);
    const double v = blend(values.data(), l, d);
    if (l.outside2 > 0.0) {
      out[n] = v + outside_slope * std::sqrt(l.outside2);
      ++outside;
    } else {
      out[n] = v;
    }
  }
  return outside;
}

void query_gradients(const Grid& grid, std::span<const double> values, double outside_slope,
                     const double* points, std::size_t count, double* out) {
  FastAxis ax[kMaxDims];
  fast_axes(grid, ax);
  const std::size_t d = grid.ndim();
  for (std::size_t n = 0; n < count; ++n) {
    const Located l = locate(d, ax, points + n * d);
    const double dist = std::sqrt(l.outside2);
    for (std::size_t k = 0; k < d; ++k) {
      double g = l.delta[k] != 0.0 ? 0.0 : blend(values.data(), l, d, k) * ax[k].inv_spacing;
      if (dist > 0.0) g += outside_slope * l.delta[k] / dist;
      out[n * d + k] = g;
    }
  }
}

}  // namespace hjtab::python
