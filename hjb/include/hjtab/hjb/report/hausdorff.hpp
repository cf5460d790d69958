// Hausdorff distance between finite point clouds (attainable-set reports, seed Proposition 2):
// exact for point sets, nearest neighbours from a nanoflann k-d tree instead of all pairs.
#pragma once
#include <cstddef>
#include <vector>

namespace hjtab::hjb::report {

// Points stored row-major: point i is coords[i * dim .. i * dim + dim).
struct PointCloud {
  std::size_t dim = 0;
  std::vector<double> coords;
  std::size_t size() const { return dim ? coords.size() / dim : 0; }
};

// sup_{a in A} min_{b in B} |a - b| (Euclidean). Throws hjtab::Error on empty clouds or a
// dimension mismatch. OpenMP over the points of A.
double directed_hausdorff(const PointCloud& a, const PointCloud& b);
// max of both directed distances.
double hausdorff(const PointCloud& a, const PointCloud& b);
// The same by all pairs, O(|A| |B|): the tests' reference.
double hausdorff_brute_force(const PointCloud& a, const PointCloud& b);

}  // namespace hjtab::hjb::report
