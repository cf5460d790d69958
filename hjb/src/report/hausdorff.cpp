// Hausdorff distance: a nanoflann k-d tree over B, one nearest-neighbour query per point of A.
#include "hjtab/hjb/report/hausdorff.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nanoflann.hpp>
#include <string>

#include "hjtab/error.hpp"

namespace hjtab::hjb::report {
namespace {

struct Adaptor {
  const PointCloud& cloud;
  std::size_t kdtree_get_point_count() const { return cloud.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const {
    return cloud.coords[i * cloud.dim + d];
  }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Adaptor>,
                                                 Adaptor, -1, std::uint32_t>;

void check(const PointCloud& a, const PointCloud& b) {
  if (a.size() == 0 || b.size() == 0)
    throw Error(ErrorCode::kInvalidArgument, "hausdorff: a cloud is empty (" +
                                                 std::to_string(a.size()) + " and " +
                                                 std::to_string(b.size()) + " points)");
  if (a.dim != b.dim)
    throw Error(ErrorCode::kInvalidArgument, "hausdorff: clouds of dimension " +
                                                 std::to_string(a.dim) + " and " +
                                                 std::to_string(b.dim) + ", expected equal");
  if (b.size() > std::numeric_limits<std::uint32_t>::max())
    throw Error(ErrorCode::kInvalidArgument, "hausdorff: more than 2^32 points");
  // A NaN coordinate compares false everywhere, so the max-reductions would silently drop it.
  for (const PointCloud* c : {&a, &b})
    for (std::size_t i = 0; i < c->coords.size(); ++i)
      if (!std::isfinite(c->coords[i]))
        throw Error(ErrorCode::kNumerical,
                    std::string("hausdorff: point ") + std::to_string(i / c->dim) + " of cloud " +
                        (c == &a ? "A" : "B") + " has coordinate " + std::to_string(i % c->dim) +
                        " = " + std::to_string(c->coords[i]) + ", expected a finite number");
}

}  // namespace

double directed_hausdorff(const PointCloud& a, const PointCloud& b) {
  check(a, b);
  const Adaptor adaptor{b};
  const Tree tree(static_cast<int>(b.dim), adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(a.size());
  double worst = 0.0;
#pragma omp parallel for reduction(max : worst) schedule(static)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    std::uint32_t index = 0;
    double d2 = 0.0;
    tree.knnSearch(&a.coords[static_cast<std::size_t>(i) * a.dim], 1, &index, &d2);
    worst = std::max(worst, d2);
  }
  return std::sqrt(worst);
}

double hausdorff(const PointCloud& a, const PointCloud& b) {
  check(a, b);  // here, so a refusal names the clouds in this call's order
  return std::max(directed_hausdorff(a, b), directed_hausdorff(b, a));
}

double hausdorff_brute_force(const PointCloud& a, const PointCloud& b) {
  check(a, b);
  auto directed = [](const PointCloud& p, const PointCloud& q) {
    double worst = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < q.size(); ++j) {
        double d2 = 0.0;
        for (std::size_t k = 0; k < p.dim; ++k) {
          const double e = p.coords[i * p.dim + k] - q.coords[j * q.dim + k];
          d2 += e * e;
        }
        best = std::min(best, d2);
      }
      worst = std::max(worst, best);
    }
    return std::sqrt(worst);
  };
  return std::max(directed(a, b), directed(b, a));
}

}  // namespace hjtab::hjb::report
