// Grid: a tensor product of axes, row-major with the last axis fastest (numpy indexing="ij").
// Locates points (cell + multilinear weights, periodic wrap) and interpolates node values.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hjtab/tables/axis.hpp"

namespace hjtab {

inline constexpr std::size_t kMaxDims = 8;  // = HJT_MAX_DIMS of the .hjt layout

// Where a point falls: per axis the lower and upper node index and the weight of the upper node.
// Out-of-domain policy: a coordinate outside a non-periodic axis is clamped to [lo, hi];
// `outside_distance` is the Euclidean distance from the point to the grid's box (0 inside).
struct Location {
  std::array<std::size_t, kMaxDims> lower{};
  std::array<std::size_t, kMaxDims> upper{};
  std::array<double, kMaxDims> weight{};
  double outside_distance = 0.0;
};

class Grid {
 public:
  Grid() = default;
  explicit Grid(std::vector<Axis> axes);  // validates; throws hjtab::Error

  std::size_t ndim() const { return axes_.size(); }
  std::size_t size() const { return size_; }
  const Axis& axis(std::size_t k) const { return axes_[k]; }
  const std::vector<Axis>& axes() const { return axes_; }
  std::size_t stride(std::size_t k) const { return strides_[k]; }
  std::vector<std::size_t> shape() const;

  // Flat index <-> multi-index.
  std::size_t flat_index(std::span<const std::size_t> index) const;
  void multi_index(std::size_t flat, std::span<std::size_t> index) const;
  // Coordinates of node `flat` into x (ndim entries).
  void node_coordinates(std::size_t flat, std::span<double> x) const;

  Location locate(std::span<const double> x) const;
  // Multilinear interpolation of node values (size() entries) at x; exact for multilinear data.
  double interpolate(std::span<const double> values, std::span<const double> x) const;
  double interpolate(std::span<const double> values, const Location& loc) const;

  bool operator==(const Grid& other) const { return axes_ == other.axes_; }

 private:
  std::vector<Axis> axes_;
  std::vector<std::size_t> strides_;
  std::size_t size_ = 0;
};

}  // namespace hjtab
