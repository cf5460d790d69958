// Controller lifetime and settings: everything is allocated and validated in create, once.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "controller/scan_internal.h"

using hjtab::runtime::detail::kMaxBlend;

namespace {

// The drift of the present blend: the weighted per-situation drifts (one for all when the cloud
// stores one); the user's drift, once set, wins until it is cleared.
void update_drift(hjt_controller* c) {
  if (c->drift_from_user) return;
  const hjtab::runtime::detail::CloudView& v = c->cloud;
  const std::uint32_t n = v.h.state_dim;
  c->drifting = false;
  for (std::uint32_t k = 0; k < HJT_MAX_DIMS; ++k) c->drift[k] = 0.0;
  if (v.h.drift_count == 0) return;
  for (std::uint32_t i = 0; i < c->blend_count; ++i) {
    const std::uint32_t s = v.h.drift_count == 1 ? 0 : c->blend_situation[i];
    for (std::uint32_t k = 0; k < n; ++k)
      c->drift[k] += c->blend_weight[i] * v.drift[std::uint64_t{s} * n + k];
  }
  for (std::uint32_t k = 0; k < n; ++k) c->drifting = c->drifting || c->drift[k] != 0.0;
}

}  // namespace

extern "C" {

void hjt_controller_default_options(hjt_controller_options* o) {
  if (!o) return;
  std::memset(o, 0, sizeof *o);
  o->interpolation = HJT_INTERP_MULTILINEAR;
  o->situation_mode = HJT_SITUATION_NEAREST;
  o->value_weight = 1.0;
  o->cost_weight = 1.0;
  o->max_obstacles = 16;
  o->obstacle_weight = 10.0;
  o->safety_distance = 0.5;
  for (double& w : o->ras_weights) w = 1.0;
}

void hjt_controller_destroy(hjt_controller* c) {
  if (!c) return;
  hjtab::runtime::detail::fast3_destroy(c);
  std::free(c->obstacles);
  std::free(c->scratch_index);
  std::free(c->scratch_distance);
  std::free(c->param_box);
  std::free(c);
}

hjt_controller* hjt_controller_create(const hjt_table* t, const hjt_controller_options* options,
                                      hjt_status* status) {
  hjt_status dummy;
  hjt_status& st = status ? *status : dummy;
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  if (options) o = *options;
  if (!t || o.interpolation > HJT_INTERP_SIMPLEX || o.situation_mode > HJT_SITUATION_INTERPOLATED ||
      o.situation >= t->situation_count || o.table_axes_count > HJT_MAX_DIMS ||
      !(std::isfinite(o.value_weight) && std::isfinite(o.cost_weight)) ||
      !(std::isfinite(o.obstacle_weight) && o.obstacle_weight >= 0) ||
      !(std::isfinite(o.safety_distance) && o.safety_distance > 0) ||
      !(std::isfinite(o.ras_dead_band) && o.ras_dead_band >= 0) ||
      o.max_obstacles > (1u << 16) || o.ras_switches > 1 || o.tile_cache_tiles > (1u << 16)) {
    st = HJT_ERR_ARGUMENT;
    return nullptr;
  }
  for (double w : o.ras_weights)
    if (!(std::isfinite(w) && w >= 0)) return st = HJT_ERR_ARGUMENT, nullptr;
  auto* c = static_cast<hjt_controller*>(std::calloc(1, sizeof(hjt_controller)));
  if (!c) return st = HJT_ERR_NO_MEMORY, nullptr;
  c->table = t;
  c->options = o;
  st = hjtab::runtime::detail::parse_cloud(t, o.cloud, &c->cloud);
  if (st != HJT_OK) return hjt_controller_destroy(c), nullptr;
  c->table_ndim = t->ndim;
  const std::uint32_t n = c->cloud.h.state_dim;
  if (o.table_axes_count != 0 && o.table_axes_count != t->ndim) {
    st = HJT_ERR_ARGUMENT;
    return hjt_controller_destroy(c), nullptr;
  }
  for (std::uint32_t k = 0; k < t->ndim; ++k) {
    c->table_axes[k] = o.table_axes_count ? o.table_axes[k] : k;
    if (c->table_axes[k] >= n) {
      st = HJT_ERR_ARGUMENT;  // the table needs a coordinate the cloud's state does not have
      return hjt_controller_destroy(c), nullptr;
    }
  }
  c->raw = true;
  for (std::uint32_t s = 0; s < t->situation_count; ++s)
    if (t->values[s].codec != HJT_CODEC_RAW_F64 && t->values[s].codec != HJT_CODEC_RAW_F32)
      c->raw = false;
  c->blend_count = 1;
  c->blend_situation[0] = o.situation;
  c->blend_weight[0] = 1.0;
  c->obstacles = static_cast<hjt_obstacle*>(std::calloc(o.max_obstacles + 1, sizeof(hjt_obstacle)));
  c->scratch_index =
      static_cast<std::uint32_t*>(std::calloc(t->situation_count, sizeof(std::uint32_t)));
  c->scratch_distance = static_cast<double*>(std::calloc(t->situation_count, sizeof(double)));
  c->param_box = static_cast<double*>(std::calloc(2 * std::size_t{t->param_count} + 1, sizeof(double)));
  if (!c->obstacles || !c->scratch_index || !c->scratch_distance || !c->param_box) {
    st = HJT_ERR_NO_MEMORY;
    return hjt_controller_destroy(c), nullptr;
  }
  for (std::uint32_t k = 0; k < t->param_count; ++k) {
    double lo = INFINITY, hi = -INFINITY;
    for (std::uint32_t s = 0; s < t->situation_count; ++s) {
      const double v = t->params[std::size_t{s} * t->param_count + k];
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    c->param_box[2 * k] = lo, c->param_box[2 * k + 1] = hi;
  }
  st = hjtab::runtime::detail::fast3_create(c);
  if (st != HJT_OK) return hjt_controller_destroy(c), nullptr;
  update_drift(c);
  return c;
}

hjt_status hjt_controller_set_drift(hjt_controller* c, const double* velocity) {
  if (!c) return HJT_ERR_ARGUMENT;
  if (!velocity) {
    c->drift_from_user = false;
    update_drift(c);
    return HJT_OK;
  }
  const std::uint32_t n = c->cloud.h.state_dim;
  if (!hjtab::runtime::detail::finite_state(velocity, n) || !hjtab::runtime::detail::drift_allowed(c->cloud, velocity))
    return HJT_ERR_ARGUMENT;
  c->drift_from_user = true;
  c->drifting = false;
  for (std::uint32_t k = 0; k < HJT_MAX_DIMS; ++k) c->drift[k] = k < n ? velocity[k] : 0.0;
  for (std::uint32_t k = 0; k < n; ++k) c->drifting = c->drifting || c->drift[k] != 0.0;
  return HJT_OK;
}

hjt_status hjt_controller_drift(const hjt_controller* c, double* velocity) {
  if (!c || !velocity) return HJT_ERR_ARGUMENT;
  for (std::uint32_t k = 0; k < c->cloud.h.state_dim; ++k) velocity[k] = c->drift[k];
  return HJT_OK;
}

hjt_status hjt_controller_set_situation(hjt_controller* c, uint32_t situation) {
  if (!c || situation >= c->table->situation_count) return HJT_ERR_ARGUMENT;
  ++c->blend_generation;
  c->blend_count = 1;
  c->blend_situation[0] = situation;
  c->blend_weight[0] = 1.0;
  update_drift(c);
  return HJT_OK;
}

hjt_status hjt_controller_set_params(hjt_controller* c, const double* params) {
  if (!c) return HJT_ERR_ARGUMENT;
  const hjt_table* t = c->table;
  const std::uint32_t p = t->param_count, s_count = t->situation_count;
  if (p == 0) return hjt_controller_set_situation(c, 0);
  if (!params) return HJT_ERR_ARGUMENT;
  for (std::uint32_t k = 0; k < p; ++k)
    if (!std::isfinite(params[k])) return HJT_ERR_ARGUMENT;
  // Outside the swept range a parameter is clamped to it (no extrapolation): HJT_OUTSIDE says so.
  bool clamped = false;
  const auto clamp = [&](std::uint32_t k) {
    const double lo = c->param_box[2 * k], hi = c->param_box[2 * k + 1];
    return params[k] < lo ? lo : params[k] > hi ? hi : params[k];
  };
  for (std::uint32_t k = 0; k < p; ++k) clamped = clamped || clamp(k) != params[k];
  // Partial selection sort of the k nearest: situation_count * k work, no allocation.
  for (std::uint32_t s = 0; s < s_count; ++s) {
    double d2 = 0;
    for (std::uint32_t k = 0; k < p; ++k) {
      const double e = clamp(k) - t->params[std::size_t{s} * p + k];
      d2 += e * e;
    }
    c->scratch_index[s] = s;
    c->scratch_distance[s] = std::sqrt(d2);
  }
  std::uint32_t want = c->options.situation_mode == HJT_SITUATION_NEAREST ? 1 : p + 1;
  if (want > s_count) want = s_count;
  if (want > kMaxBlend) want = kMaxBlend;
  for (std::uint32_t i = 0; i < want; ++i) {
    std::uint32_t best = i;
    for (std::uint32_t j = i + 1; j < s_count; ++j)
      if (c->scratch_distance[j] < c->scratch_distance[best]) best = j;
    const double d = c->scratch_distance[i];
    const std::uint32_t x = c->scratch_index[i];
    c->scratch_distance[i] = c->scratch_distance[best];
    c->scratch_index[i] = c->scratch_index[best];
    c->scratch_distance[best] = d;
    c->scratch_index[best] = x;
  }
  const hjt_status done = clamped ? HJT_OUTSIDE : HJT_OK;
  if (want == 1 || c->scratch_distance[0] == 0.0) {
    const hjt_status st = hjt_controller_set_situation(c, c->scratch_index[0]);
    return st == HJT_OK ? done : st;
  }
  double sum = 0;
  for (std::uint32_t i = 0; i < want; ++i) sum += 1.0 / c->scratch_distance[i];
  ++c->blend_generation;
  c->blend_count = want;
  for (std::uint32_t i = 0; i < want; ++i) {
    c->blend_situation[i] = c->scratch_index[i];
    c->blend_weight[i] = (1.0 / c->scratch_distance[i]) / sum;
  }
  update_drift(c);
  return done;
}

hjt_status hjt_controller_set_obstacles(hjt_controller* c, const hjt_obstacle* obstacles,
                                        uint32_t count) {
  if (!c || count > c->options.max_obstacles || (count > 0 && !obstacles)) return HJT_ERR_ARGUMENT;
  for (std::uint32_t i = 0; i < count; ++i)
    if (!(std::isfinite(obstacles[i].x) && std::isfinite(obstacles[i].y) &&
          std::isfinite(obstacles[i].radius) && obstacles[i].radius >= 0))
      return HJT_ERR_ARGUMENT;
  if (count > 0) std::memcpy(c->obstacles, obstacles, count * sizeof(hjt_obstacle));
  c->obstacle_count = count;
  return HJT_OK;
}

double hjt_obstacle_penalty(double weight, double safety_distance, double d) {
  if (d >= safety_distance) return 0.0;
  const double e = (safety_distance - d) / safety_distance;
  return weight * e * e;
}

hjt_status hjt_controller_cloud(const hjt_controller* c, hjt_cloud_info* info) {
  if (!c || !info) return HJT_ERR_ARGUMENT;
  const hjt_cloud_header& h = c->cloud.h;
  *info = {h.state_dim, h.control_dim, h.point_count, h.segment_count, h.alphabet_size,
           h.ras_steps, h.family_dim,  h.cloud_count, h.flags,         h.horizon};
  return HJT_OK;
}

}  // extern "C"
