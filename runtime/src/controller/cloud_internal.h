// A validated view of one CLOUD section (zero-copy into the table's bytes) and the controller.
#pragma once
#include <cstddef>
#include <cstdint>

#include "hjtab/hjt_controller.h"
#include "table/table_internal.h"

namespace hjtab::runtime::detail {

struct CloudView {
  hjt_cloud_header h;
  hjt_cloud_family_axis family[HJT_CLOUD_MAX_FAMILY];
  std::uint32_t family_stride[HJT_CLOUD_MAX_FAMILY];
  const double* alphabet;        // alphabet_size * control_dim
  const unsigned char* clouds;   // cloud_count blocks of cloud_bytes
  std::uint64_t cloud_bytes;
  std::uint64_t cost_offset, sequence_offset, path_offset;
  const double* drift;  // h.drift_count vectors of state_dim (null when none)

  const double* endpoints(std::uint32_t c, std::uint32_t dim) const {
    return reinterpret_cast<const double*>(clouds + c * cloud_bytes) + std::uint64_t{dim} * h.point_count;
  }
  const double* cost(std::uint32_t c) const {
    return reinterpret_cast<const double*>(clouds + c * cloud_bytes + cost_offset);
  }
  const std::uint32_t* sequence(std::uint32_t c) const {
    return reinterpret_cast<const std::uint32_t*>(clouds + c * cloud_bytes + sequence_offset);
  }
  // State after k sub-steps (1..ras_steps) of alphabet control a, in the cloud's frame.
  const double* path(std::uint32_t c, std::uint32_t a, std::uint32_t k) const {
    return reinterpret_cast<const double*>(clouds + c * cloud_bytes + path_offset) +
           (std::uint64_t{a} * h.ras_steps + (k - 1)) * h.state_dim;
  }
};

// Parses and checks the index-th CLOUD section of the table; writes a reason on failure.
hjt_status parse_cloud(const hjt_table* table, std::uint32_t index, CloudView* view);

// Whether `drift` (state_dim values) moves only what a uniform current may move.
bool drift_allowed(const CloudView& view, const double* drift);

// The family member whose reference is nearest to the state's family coordinates (clamped).
std::uint32_t pick_cloud(const CloudView& view, const double* state);

constexpr std::uint32_t kMaxBlend = HJT_MAX_DIMS + 1;

struct Fast3;  // scan3.cpp: bounds and patch buffers of the 3-D fast path

}  // namespace hjtab::runtime::detail

struct hjt_controller {
  const hjt_table* table;
  hjtab::runtime::detail::CloudView cloud;
  hjt_controller_options options;
  std::uint32_t table_ndim;
  std::uint32_t table_axes[HJT_MAX_DIMS];
  std::uint32_t blend_count;
  std::uint32_t blend_situation[hjtab::runtime::detail::kMaxBlend];
  double blend_weight[hjtab::runtime::detail::kMaxBlend];
  bool raw;  // every VALUES section is RAW_F64 / RAW_F32: the step reads them directly
  hjt_obstacle* obstacles;
  std::uint32_t obstacle_count;
  std::uint32_t* scratch_index;  // situation_count entries, for set_params
  double* scratch_distance;
  double* param_box;  // 2 * param_count: per parameter the swept [lo, hi], set_params clamps to it
  hjtab::runtime::detail::Fast3* fast3;     // null when the fast path does not apply
  std::uint64_t blend_generation;  // bumped when the situation blend changes (patch reuse key)
  // The uniform drift velocity the steps add (the blend of the cloud's per-situation drifts, or
  // hjt_controller_set_drift's); drifting is false when it is zero, so steps skip the shift.
  double drift[HJT_MAX_DIMS];
  bool drifting;
  bool drift_from_user;
};
