// Grid indexing, point location with periodic wrap and clamping, and multilinear interpolation.
#include "hjtab/tables/grid.hpp"

#include <cmath>

#include "hjtab/error.hpp"

namespace hjtab {

Grid::Grid(std::vector<Axis> axes) : axes_(std::move(axes)) {
  if (axes_.empty() || axes_.size() > kMaxDims)
    throw Error(ErrorCode::kInvalidArgument,
                "grid has " + std::to_string(axes_.size()) + " axes, expected 1 .. " + std::to_string(kMaxDims));
  strides_.assign(axes_.size(), 1);
  size_ = 1;
  for (std::size_t k = axes_.size(); k-- > 0;) {
    axes_[k].validate();
    strides_[k] = size_;
    if (size_ > (std::size_t{1} << 40) / axes_[k].n)
      throw Error(ErrorCode::kInvalidArgument, "grid has more than 2^40 nodes");
    size_ *= axes_[k].n;
  }
}

std::vector<std::size_t> Grid::shape() const {
  std::vector<std::size_t> s(axes_.size());
  for (std::size_t k = 0; k < axes_.size(); ++k) s[k] = axes_[k].n;
  return s;
}

std::size_t Grid::flat_index(std::span<const std::size_t> index) const {
  std::size_t flat = 0;
  for (std::size_t k = 0; k < axes_.size(); ++k) flat += index[k] * strides_[k];
  return flat;
}

void Grid::multi_index(std::size_t flat, std::span<std::size_t> index) const {
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    index[k] = flat / strides_[k];
    flat -= index[k] * strides_[k];
  }
}

void Grid::node_coordinates(std::size_t flat, std::span<double> x) const {
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    const std::size_t i = flat / strides_[k];
    flat -= i * strides_[k];
    x[k] = axes_[k].coordinate(i);
  }
}

Location Grid::locate(std::span<const double> x) const {
  Location loc;
  double outside2 = 0.0;
  for (std::size_t k = 0; k < axes_.size(); ++k) {
    const Axis& a = axes_[k];
    const double h = a.spacing();
    const auto n = static_cast<double>(a.n);
    if (a.periodic) {
      double t = (x[k] - a.lo) / h;
      t -= n * std::floor(t / n);
      if (t >= n) t = 0.0;  // a tiny negative t rounds up to n
      const auto i = static_cast<std::size_t>(t);
      loc.lower[k] = i;
      loc.upper[k] = i + 1 == a.n ? 0 : i + 1;
      loc.weight[k] = t - static_cast<double>(i);
      continue;
    }
    double xc = x[k];
    if (xc < a.lo) {
      outside2 += (a.lo - xc) * (a.lo - xc);
      xc = a.lo;
    } else if (xc > a.hi) {
      outside2 += (xc - a.hi) * (xc - a.hi);
      xc = a.hi;
    }
    const double t = (xc - a.lo) / h;
    std::size_t i = static_cast<std::size_t>(t);
    if (i > a.n - 2) i = a.n - 2;
    loc.lower[k] = i;
    loc.upper[k] = i + 1;
    loc.weight[k] = std::min(t - static_cast<double>(i), 1.0);
  }
  loc.outside_distance = std::sqrt(outside2);
  return loc;
}

double Grid::interpolate(std::span<const double> values, const Location& loc) const {
  const std::size_t d = axes_.size();
  double sum = 0.0;
  for (std::size_t corner = 0; corner < (std::size_t{1} << d); ++corner) {
    std::size_t flat = 0;
    double weight = 1.0;
    for (std::size_t k = 0; k < d; ++k) {
      const bool up = (corner >> k) & 1u;
      flat += (up ? loc.upper[k] : loc.lower[k]) * strides_[k];
      weight *= up ? loc.weight[k] : 1.0 - loc.weight[k];
    }
    sum += weight * values[flat];
  }
  return sum;
}

double Grid::interpolate(std::span<const double> values, std::span<const double> x) const {
  return interpolate(values, locate(x));
}

}  // namespace hjtab
