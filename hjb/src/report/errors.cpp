// Interpolation and compression errors at random points; Proposition 3's estimate and bound.
#include "hjtab/hjb/report/errors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/nan_aware.hpp"

namespace hjtab::hjb::report {
namespace {

std::string point_text(std::span<const double> x) {
  std::string s = "[";
  for (std::size_t k = 0; k < x.size(); ++k) s += (k ? ", " : "") + std::to_string(x[k]);
  return s + "]";
}

[[noreturn]] void refuse_nan(const std::string& what) {
  throw Error(ErrorCode::kNumerical, what + " is NaN; refusing to report an error measure over it");
}

}  // namespace

std::vector<double> random_points(const Grid& grid, std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::size_t d = grid.ndim();
  std::vector<double> p(count * d);
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t k = 0; k < d; ++k) {
      const Axis& a = grid.axis(k);
      p[i * d + k] = a.lo + unit(rng) * (a.hi - a.lo);
    }
  return p;
}

double simplex_estimate(const Grid& grid, std::span<const double> values, std::span<const double> x,
                        double* spread) {
  const std::size_t d = grid.ndim();
  const Location loc = grid.locate(x);
  std::array<std::size_t, kMaxDims> order{}, idx{};
  std::array<double, kMaxDims> h{}, g{}, off{};
  for (std::size_t k = 0; k < d; ++k)
    order[k] = k, idx[k] = loc.lower[k], h[k] = grid.axis(k).spacing();
  std::stable_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(d),
                   [&](std::size_t a, std::size_t b) { return loc.weight[a] > loc.weight[b]; });
  std::array<double, kMaxDims + 1> vert{};
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t i = 0; i <= d; ++i) {
    if (i > 0) idx[order[i - 1]] = loc.upper[order[i - 1]];
    vert[i] = values[grid.flat_index({idx.data(), d})];
    lo = nan_aware_min(lo, vert[i]);  // a NaN vertex makes the spread (and the bound) NaN
    hi = nan_aware_max(hi, vert[i]);
  }
  if (spread) *spread = hi - lo;
  for (std::size_t i = 0; i < d; ++i) g[order[i]] = (vert[i + 1] - vert[i]) / h[order[i]];
  for (std::size_t k = 0; k < d; ++k) off[k] = loc.weight[k] * h[k];  // x - x_0
  double num = 0, den = 0;
  for (std::size_t i = 0; i <= d; ++i) {
    if (i > 0) off[order[i - 1]] -= h[order[i - 1]];
    double dist2 = 0, vi = vert[i];
    for (std::size_t k = 0; k < d; ++k) dist2 += off[k] * off[k], vi += g[k] * off[k];
    if (dist2 < 1e-24) return vert[i];
    num += vi / std::sqrt(dist2);
    den += 1 / std::sqrt(dist2);
  }
  return num / den;
}

double gradient_bound(const Grid& grid, std::span<const double> values) {
  const std::size_t d = grid.ndim();
  std::array<double, kMaxDims> worst{};
  std::array<std::size_t, kMaxDims> idx{};
  for (std::size_t flat = 0; flat < grid.size(); ++flat) {
    grid.multi_index(flat, {idx.data(), d});
    for (std::size_t k = 0; k < d; ++k) {
      const Axis& a = grid.axis(k);
      if (!a.periodic && idx[k] + 1 >= a.n) continue;
      const std::size_t next =
          a.periodic && idx[k] + 1 == a.n ? flat - idx[k] * grid.stride(k) : flat + grid.stride(k);
      const double g = std::abs(values[next] - values[flat]) / a.spacing();
      if (std::isnan(g))
        refuse_nan("gradient bound: the difference between nodes " + std::to_string(flat) +
                   " and " + std::to_string(next));
      worst[k] = std::max(worst[k], g);
    }
  }
  double c2 = 0;
  for (std::size_t k = 0; k < d; ++k) c2 += worst[k] * worst[k];
  return std::sqrt(c2);
}

double cell_diagonal(const Grid& grid) {
  double s = 0;
  for (const Axis& a : grid.axes()) s += a.spacing() * a.spacing();
  return std::sqrt(s);
}

ErrorStats error_stats(const std::vector<double>& e) {
  ErrorStats s;
  s.count = e.size();
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double v = e[i];
    if (std::isnan(v)) refuse_nan("error statistics: error " + std::to_string(i));
    s.max = std::max(s.max, v), s.mean += v, s.rms += v * v;
  }
  if (!e.empty()) s.mean /= double(e.size()), s.rms = std::sqrt(s.rms / double(e.size()));
  return s;
}

InterpolationStudy interpolation_study(
    const Grid& grid, std::span<const double> values,
    const std::function<double(std::span<const double>)>& reference,
    const std::vector<double>& points) {
  InterpolationStudy s;
  const std::size_t d = grid.ndim();
  s.c = gradient_bound(grid, values);
  s.delta = cell_diagonal(grid);
  for (std::size_t i = 0; i < points.size() / d; ++i) {
    const std::span<const double> x(&points[i * d], d);
    const double ref = reference(x);
    double spread = 0;
    const double simplex = simplex_estimate(grid, values, x, &spread);
    const double multilinear = grid.interpolate(values, x);
    const std::string where = " at point " + std::to_string(i) + " " + point_text(x);
    if (std::isnan(ref)) refuse_nan("interpolation study: the reference" + where);
    if (std::isnan(multilinear)) refuse_nan("interpolation study: the multilinear value" + where);
    if (std::isnan(simplex) || std::isnan(spread))
      refuse_nan("interpolation study: the simplex estimate" + where);
    s.multilinear_errors.push_back(std::abs(multilinear - ref));
    s.simplex_errors.push_back(std::abs(simplex - ref));
    s.bounds.push_back(spread + s.c * s.delta);
    if (!(s.simplex_errors.back() <= s.bounds.back())) ++s.bound_violations;
  }
  s.multilinear = error_stats(s.multilinear_errors);
  s.simplex = error_stats(s.simplex_errors);
  return s;
}

CompressionStudy compression_study(const Grid& grid, std::span<const double> raw,
                                   std::span<const double> decoded,
                                   const std::vector<double>& points) {
  CompressionStudy s;
  MaxAbsError node;
  for (std::size_t i = 0; i < raw.size(); ++i) node.add(decoded[i] - raw[i], i);
  if (node.has_nan())
    refuse_nan("compression study: the error at node " + std::to_string(node.first_nan) +
               " (decoded " + std::to_string(decoded[node.first_nan]) + ", raw " +
               std::to_string(raw[node.first_nan]) + ")");
  s.node_max = node.max;
  const std::size_t d = grid.ndim();
  for (std::size_t i = 0; i < points.size() / d; ++i) {
    const std::span<const double> x(&points[i * d], d);
    s.point_errors.push_back(std::abs(grid.interpolate(decoded, x) - grid.interpolate(raw, x)));
  }
  s.points = error_stats(s.point_errors);
  return s;
}

std::vector<std::size_t> histogram(const std::vector<double>& values, std::size_t bins,
                                   double max) {
  std::vector<std::size_t> h(bins, 0);
  if (bins == 0) return h;
  for (double v : values) {
    const double t = max > 0 ? v / max : 0.0;
    h[std::min(bins - 1, static_cast<std::size_t>(std::max(0.0, t) * double(bins)))]++;
  }
  return h;
}

}  // namespace hjtab::hjb::report
