// Heading groups of an SE(2) cloud: the points that share a heading offset (one per turn-rate
// level), stored in group order so the scan interpolates heading once per group, not per point.
#pragma once
#include <cstdint>

#include "controller/cloud_internal.h"

namespace hjtab::runtime::detail {

struct HeadingGroups {
  std::uint32_t count = 0;           // groups; 0: the cloud has too few shared headings
  std::uint32_t padded = 0;          // points with each group padded to a multiple of 8
  std::uint32_t* start = nullptr;    // count + 1 offsets into the padded arrays
  std::uint32_t* size = nullptr;     // real points of each group
  double* heading = nullptr;         // the group's heading offset (the heading axis' input)
  double* dims = nullptr;            // state_dim x padded endpoints (pads repeat the last point)
  double* cost = nullptr;            // padded running costs
  double* index = nullptr;           // padded: each point's index in the cloud (for ties)
  // The convex hull of each group's planar endpoints (its extreme points under any rotation):
  // group q's vertices are hull_x / hull_y [hull_start[q], hull_start[q + 1]).
  std::uint32_t* hull_start = nullptr;
  double* hull_x = nullptr;
  double* hull_y = nullptr;
};

// Groups member `cloud` by exact equality of its `psi_dim` endpoints, each group sorted by
// planar radius (compact runs of 8). Leaves count = 0 where groups would average under 16
// points. False only when out of memory.
bool heading_groups_build(const CloudView& v, std::uint32_t cloud, std::uint32_t psi_dim,
                          HeadingGroups& g);
void heading_groups_free(HeadingGroups& g);

// The convex hull of the planar points (x[j], y[j]), j < n, into hx / hy (room for n): its vertex
// count, or 0 when out of memory (n = 0 gives 0 too). Any linear function of the points takes
// its extremes on these vertices, which bounds a rotated cloud tightly.
std::uint32_t planar_hull(const double* x, const double* y, std::uint32_t n, double* hx,
                          double* hy);

}  // namespace hjtab::runtime::detail
