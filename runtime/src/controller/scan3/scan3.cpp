// The 3-D fast path of the AS-MPC step: per-step bounds of the transformed cloud, then the scan
// kernel on the raw table directly or on a per-step patch of nodes (seams, blends, codecs).
#include <cstdlib>
#include <cstring>

#include "codec/codec_table.h"
#include "controller/scan3/scan3_groups.h"
#include "controller/scan3/scan3_kernel.h"

namespace hjtab::runtime::detail {

namespace {

constexpr std::uint32_t kSlots = 4;            // concurrent steps served by patches
constexpr std::uint64_t kMaxPatch = 1u << 16;  // nodes per patch (512 KiB)
constexpr double kMargin = 1e-7;               // cells of slack on the per-step bounds
constexpr std::uint32_t kReuse = 2;            // nodes a patch may extend past its step's box
constexpr std::uint64_t kMaxCacheTiles = 512;    // a miss scans the slots for the LRU one

}  // namespace

// A patch: the table's nodes over the step's bounding box, periodic axes unwrapped and
// non-periodic axes extended by their boundary nodes, so the kernel never wraps or clips.
struct PatchSlot {
  int busy;  // __atomic try-lock: a step holds the slot while it fills and reads it
  bool valid;
  std::int64_t origin[3];
  std::uint32_t ext[3];
  std::uint64_t generation;
  double* values;
  std::uint32_t* map[3];   // table node index of each patch index, per axis
  std::uint32_t* blk[3];   // its block along the axis (TILED / BLOCKQ fills), scratch
  std::uint32_t* loc[3];   // its index inside that block
  std::uint32_t* bext[3];  // that block's extent (edge blocks are clipped in BLOCKQ)
  std::uint32_t* seg;      // TILED fills: run starts along the last axis, scratch
  hjt_cache* cache;        // private tile cache for TILED situations
  bool memo;               // the cache outnumbers the tiles one fill touches: pointers stay valid
};

struct Fast3 {
  double* emin;  // cloud_count * state_dim: endpoint ranges, for the per-step bounds
  double* emax;
  // SE(2) clouds: each member's planar convex hull, vertices [hull_start[q], hull_start[q + 1])
  // of hull_x / hull_y, so a step's planar bounds are the rotated cloud's, not its radius'.
  std::uint32_t* hull_start;
  double* hull_x;
  double* hull_y;
  std::uint32_t max_ext[3];    // the largest step box
  std::uint32_t patch_ext[3];  // the largest patch: max_ext + 2 kReuse (or max_ext)
  std::uint32_t reuse;         // kReuse, or 0 when patches that large would not fit
  std::uint32_t tile[3];       // the TILED situations' common tile edges (0: not tiled)
  bool patch;
  std::uint32_t slot_count;  // slots in use: kSlots, or 1 for TILED tables (one tile cache)
  PatchSlot slots[kSlots];
  HeadingGroups* groups;  // cloud_count, SE(2) clouds only (count 0: no shared headings)
  std::uint32_t psi_dim;  // the cloud's heading state
};

namespace {

// Adds w times situation `sit`'s nodes over the patch to out (first: stores them).
void fill_member(const hjt_controller* c, PatchSlot& p, std::uint32_t sit, double w, bool first) {
  const hjt_table* t = c->table;
  const ValueArray& va = t->values[sit];
  const std::uint32_t* m0 = p.map[0];
  const std::uint32_t* m1 = p.map[1];
  const std::uint32_t* m2 = p.map[2];
  const std::uint32_t e2 = p.ext[2];
  double* out = p.values;
  auto put = [&](std::uint32_t i, double x) { out[i] = first ? w * x : out[i] + w * x; };
  // TILED: bext holds each index's run of equal blocks along its axis; runs[k] counts them. The
  // cache holds more slots than a patch touches tiles, so memoised pointers stay valid.
  constexpr std::uint32_t kMemo = 64;
  const double* memo[kMemo] = {};
  std::uint32_t runs[3] = {1, 1, 1};
  // seg: the last axis cut where the block changes or the index wraps, so each run is
  // consecutive nodes of one tile, copied at once.
  std::uint32_t* seg = p.seg;
  std::uint32_t segments = 0;
  if (va.codec == HJT_CODEC_TILED) {
    for (int k = 0; k < 3; ++k) {
      p.bext[k][0] = 0;
      for (std::uint32_t i = 1; i < p.ext[k]; ++i)
        p.bext[k][i] = p.bext[k][i - 1] + (p.blk[k][i] != p.blk[k][i - 1]);
      runs[k] = p.bext[k][p.ext[k] - 1] + 1;
    }
    seg[segments++] = 0;
    for (std::uint32_t i = 1; i < e2; ++i)
      if (p.blk[2][i] != p.blk[2][i - 1] || p.loc[2][i] != p.loc[2][i - 1] + 1) seg[segments++] = i;
    seg[segments] = e2;
  }
  for (std::uint32_t i0 = 0; i0 < p.ext[0]; ++i0)
    for (std::uint32_t i1 = 0; i1 < p.ext[1]; ++i1, out += e2) {
      const std::uint64_t row = m0[i0] * t->strides[0] + m1[i1] * t->strides[1];
      if (va.codec == HJT_CODEC_RAW_F64) {
        const double* d = static_cast<const double*>(va.data) + row;
        for (std::uint32_t i = 0; i < e2; ++i) put(i, d[m2[i]]);
      } else if (va.codec == HJT_CODEC_RAW_F32) {
        const float* d = static_cast<const float*>(va.data) + row;
        for (std::uint32_t i = 0; i < e2; ++i) put(i, static_cast<double>(d[m2[i]]));
      } else if (va.codec == HJT_CODEC_TILED) {  // each tile looked up once per fill (memo)
        const std::uint32_t B1 = va.block[1], B2 = va.block[2];
        const std::uint64_t tile01 =
            p.blk[0][i0] * va.block_stride[0] + p.blk[1][i1] * va.block_stride[1];
        const std::uint64_t local01 = (std::uint64_t{p.loc[0][i0]} * B1 + p.loc[1][i1]) * B2;
        const std::uint32_t key01 = (p.bext[0][i0] * runs[1] + p.bext[1][i1]) * runs[2];
        for (std::uint32_t g = 0; g < segments; ++g) {  // contiguous runs inside one tile
          const std::uint32_t i = seg[g], end = seg[g + 1], b2 = p.blk[2][i];
          const std::uint32_t key = key01 + p.bext[2][i];
          const double* tile;
          if (key >= kMemo || !p.memo)
            tile = tile_data(t, p.cache, sit, tile01 + b2 * va.block_stride[2]);
          else if (!(tile = memo[key]))
            tile = memo[key] = tile_data(t, p.cache, sit, tile01 + b2 * va.block_stride[2]);
          const double* src = tile + local01 + p.loc[2][i];
          if (first && w == 1.0)
            std::memcpy(out + i, src, (end - i) * sizeof(double));
          else
            for (std::uint32_t j = i; j < end; ++j) put(j, src[j - i]);
        }
      } else if (va.codec == HJT_CODEC_BLOCKQ) {  // blockq_node with the divisions done per axis
        const auto* base = static_cast<const unsigned char*>(va.data);
        const std::uint64_t b01 =
            p.blk[0][i0] * va.block_stride[0] + p.blk[1][i1] * va.block_stride[1];
        for (std::uint32_t i = 0; i < e2; ++i) {
          const std::uint64_t b = b01 + p.blk[2][i] * va.block_stride[2];
          std::uint32_t o;
          std::memcpy(&o, base + sizeof(hjt_blockq_header) + b * 4, sizeof o);
          const std::uint64_t local =
              (std::uint64_t{p.loc[0][i0]} * p.bext[1][i1] + p.loc[1][i1]) * p.bext[2][i] +
              p.loc[2][i];
          float b0;
          std::memcpy(&b0, base + o, sizeof b0);
          const std::uint32_t bits = base[o + 4];
          const unsigned char* data = base + o + 5;
          double x;
          if (bits == HJT_BLOCKQ_RAW_BITS) {
            std::memcpy(&x, data + local * 8, sizeof x);
          } else if (bits == 0) {
            x = static_cast<double>(b0);
          } else {
            const std::uint64_t bit = local * bits;
            std::uint64_t word;
            std::memcpy(&word, data + bit / 8,
                        sizeof word);  // the payload's tail pad keeps this inside
            const std::uint64_t q = (word >> (bit % 8)) & ((std::uint64_t{1} << bits) - 1);
            x = static_cast<double>(b0) + va.step * static_cast<double>(q);
          }
          put(i, x);
        }
      } else {
        std::uint32_t g[3] = {m0[i0], m1[i1], 0};
        for (std::uint32_t i = 0; i < e2; ++i) g[2] = m2[i], put(i, node_value(t, p.cache, sit, g));
      }
    }
}

// How far a patch may reach from box node g (a patch index: periodic axes unwrapped, others
// possibly past the edge) without leaving g's tile of edge B: its first node (high: its last).
// Nodes past a non-periodic edge repeat the edge node, in the edge tile: no limit there.
std::int64_t patch_limit(const RuntimeAxis& a, std::uint32_t B, std::int64_t g, bool high) {
  const std::int64_t n = a.n;
  if (!a.periodic && (high ? g >= n - 1 : g <= 0)) return high ? INT64_MAX / 4 : INT64_MIN / 4;
  const std::int64_t w = a.periodic ? ((g % n) + n) % n : g;  // g's node
  const std::int64_t first = w / B * B, last = first + B - 1 < n - 1 ? first + B - 1 : n - 1;
  return high ? g + (last - w) : g - (w - first);
}

// The patch's nodes: the blend of the controller's situations at the clamped / wrapped indices.
void fill_patch(const hjt_controller* c, PatchSlot& p) {
  const hjt_table* t = c->table;
  for (int k = 0; k < 3; ++k) {
    const RuntimeAxis& a = t->axes[k];
    const std::int64_t n = a.n;
    for (std::uint32_t i = 0; i < p.ext[k]; ++i) {
      std::int64_t g = p.origin[k] + i;
      if (a.periodic)
        g = ((g % n) + n) % n;
      else
        g = g < 0 ? 0 : (g >= n ? n - 1 : g);
      p.map[k][i] = static_cast<std::uint32_t>(g);
    }
  }
  for (std::uint32_t b = 0; b < c->blend_count; ++b) {
    const ValueArray& va = t->values[c->blend_situation[b]];
    if (va.codec == HJT_CODEC_TILED || va.codec == HJT_CODEC_BLOCKQ)
      for (int k = 0; k < 3; ++k)
        for (std::uint32_t i = 0; i < p.ext[k]; ++i) {
          const std::uint32_t g = p.map[k][i], B = va.block[k], bk = g / B,
                              left = t->axes[k].n - bk * B;
          p.blk[k][i] = bk, p.loc[k][i] = g - bk * B, p.bext[k][i] = left < B ? left : B;
        }
    fill_member(c, p, c->blend_situation[b], c->blend_weight[b], b == 0);
  }
}

}  // namespace

hjt_status fast3_create(hjt_controller* c) {
  const hjt_table* t = c->table;
  const CloudView& v = c->cloud;
  const std::uint32_t n = v.h.state_dim, P = v.h.point_count, C = v.h.cloud_count;
  if (t->ndim != 3 || c->options.interpolation != HJT_INTERP_MULTILINEAR ||
      t->node_count >= (1ull << 31) || std::uint64_t{C} * n > (1u << 22))
    return HJT_OK;
  for (std::uint32_t k = 0; k < 3; ++k)
    if (t->axes[k].n < 2) return HJT_OK;
  auto* F = static_cast<Fast3*>(std::calloc(1, sizeof(Fast3)));
  if (!F) return HJT_ERR_NO_MEMORY;
  c->fast3 = F;
  F->emin = static_cast<double*>(std::malloc(std::uint64_t{C} * n * sizeof(double)));
  F->emax = static_cast<double*>(std::malloc(std::uint64_t{C} * n * sizeof(double)));
  if (!F->emin || !F->emax) return HJT_ERR_NO_MEMORY;
  const bool se2 = v.h.flags == HJT_CLOUD_SE2;
  if (se2) {
    F->hull_start = static_cast<std::uint32_t*>(std::malloc((C + 1) * sizeof(std::uint32_t)));
    F->hull_x = static_cast<double*>(std::malloc(std::uint64_t{C} * P * sizeof(double)));
    F->hull_y = static_cast<double*>(std::malloc(std::uint64_t{C} * P * sizeof(double)));
    if (!F->hull_start || !F->hull_x || !F->hull_y) return HJT_ERR_NO_MEMORY;
    std::uint32_t at = 0;
    for (std::uint32_t q = 0; q < C; ++q) {
      F->hull_start[q] = at;
      const std::uint32_t m = planar_hull(v.endpoints(q, v.h.se2_axes[0]),
                                          v.endpoints(q, v.h.se2_axes[1]), P, F->hull_x + at,
                                          F->hull_y + at);
      if (m == 0 && P > 0) return HJT_ERR_NO_MEMORY;
      at += m;
    }
    F->hull_start[C] = at;
  }
  double width_state[HJT_MAX_DIMS] = {}, rmax = 0.0;  // rmax: planar reach, bounds any rotation
  for (std::uint32_t q = 0; q < C; ++q) {
    for (std::uint32_t d = 0; d < n; ++d) {
      const double* e = v.endpoints(q, d);
      double lo = e[0], hi = e[0];
      for (std::uint32_t j = 1; j < P; ++j) lo = e[j] < lo ? e[j] : lo, hi = e[j] > hi ? e[j] : hi;
      F->emin[q * n + d] = lo;
      F->emax[q * n + d] = hi;
      if (hi - lo > width_state[d]) width_state[d] = hi - lo;
    }
    if (se2) {
      const double* ex = v.endpoints(q, v.h.se2_axes[0]);
      const double* ey = v.endpoints(q, v.h.se2_axes[1]);
      for (std::uint32_t j = 0; j < P; ++j) {
        const double r = std::sqrt(ex[j] * ex[j] + ey[j] * ey[j]);
        rmax = r > rmax ? r : rmax;
      }
    }
  }
  if (se2 && n == 3) {  // heading groups: turn-rate levels shared by many points
    F->psi_dim = 3 - v.h.se2_axes[0] - v.h.se2_axes[1];
    F->groups = static_cast<HeadingGroups*>(std::calloc(C, sizeof(HeadingGroups)));
    if (!F->groups) return HJT_ERR_NO_MEMORY;
    for (std::uint32_t q = 0; q < C; ++q)
      if (!heading_groups_build(v, q, F->psi_dim, F->groups[q])) return HJT_ERR_NO_MEMORY;
  }
  // Patch extents bound every step's box: planar axes by the rotated radius, others by ranges.
  std::uint64_t capacity = 1;
  for (std::uint32_t k = 0; k < 3; ++k) {
    const int d = static_cast<int>(c->table_axes[k]);
    const bool planar = se2 && (d == v.h.se2_axes[0] || d == v.h.se2_axes[1]);
    const double width =
        (planar ? 2.0 * rmax : width_state[d]) * t->axes[k].inv_spacing + 2 * kMargin;
    if (!(width < 1e6)) return HJT_OK;
    F->max_ext[k] = static_cast<std::uint32_t>(width) + 3;
    capacity *= F->max_ext[k] + 2 * kReuse;
  }
  F->reuse = capacity <= kMaxPatch ? kReuse : 0;
  if (!F->reuse) {
    capacity = 1;
    for (std::uint32_t k = 0; k < 3; ++k) capacity *= F->max_ext[k];
  }
  for (std::uint32_t k = 0; k < 3; ++k) F->patch_ext[k] = F->max_ext[k] + 2 * F->reuse;
  bool tiled = false, decodable = true;
  for (std::uint32_t s = 0; s < t->situation_count; ++s) {
    const std::uint32_t codec = t->values[s].codec;
    tiled = tiled || codec == HJT_CODEC_TILED;
    decodable = decodable && t->values[s].ops->patch;  // the codec table's patch flag
  }
  if (capacity > kMaxPatch || !decodable) return HJT_OK;
  // TILED: one patch slot with its own tile cache (concurrent steps beyond it take the general
  // path) of a quarter of the raw table's bytes (compressed tables are for small memories), and
  // never fewer tiles than one fill needs.
  std::uint64_t tiles = 1, tile_bytes = sizeof(double);
  for (std::uint32_t s = 0; s < t->situation_count; ++s) {
    const ValueArray& va = t->values[s];
    if (va.codec != HJT_CODEC_TILED) continue;
    for (std::uint32_t k = 0; k < 3; ++k) {  // patches stay inside the tiles their box touches
      if (F->tile[k] && F->tile[k] != va.block[k]) F->reuse = 0;  // unequal tilings: no reuse
      F->tile[k] = va.block[k];
    }
    std::uint64_t touch = 1, bytes = sizeof(double);
    for (std::uint32_t k = 0; k < 3; ++k) {
      touch *= (F->max_ext[k] + va.block[k] - 2) / va.block[k] + 1;
      bytes *= va.block[k];
    }
    tiles = touch > tiles ? touch : tiles;
    tile_bytes = bytes > tile_bytes ? bytes : tile_bytes;
  }
  const bool memo = tiles + 1 <= 64;  // wrapped rows may touch one block more
  // A quarter of the raw bytes of all situations: small layered bricks then hold whole regions
  // (a vehicle moving about, or switching currents, keeps hitting), in at most kMaxCacheTiles.
  const std::uint64_t budget =
      t->node_count * t->situation_count * sizeof(double) / 4 / tile_bytes;
  std::uint64_t want = budget < kMaxCacheTiles ? budget : kMaxCacheTiles;
  if (c->options.tile_cache_tiles) want = c->options.tile_cache_tiles;  // the caller's choice
  tiles = want > tiles + 1 ? want : tiles + 1;
  F->slot_count = tiled ? 1 : kSlots;
  for (std::uint32_t i = 0; i < F->slot_count; ++i) {
    PatchSlot& p = F->slots[i];
    p.values = static_cast<double*>(std::malloc(capacity * sizeof(double)));
    bool ok = true;
    for (std::uint32_t k = 0; k < 3; ++k) {
      std::uint32_t** arrays[4] = {&p.map[k], &p.blk[k], &p.loc[k], &p.bext[k]};
      for (std::uint32_t** a : arrays)
        *a = static_cast<std::uint32_t*>(std::malloc(F->patch_ext[k] * sizeof(std::uint32_t)));
      ok = ok && p.map[k] && p.blk[k] && p.loc[k] && p.bext[k];
    }
    p.seg = static_cast<std::uint32_t*>(std::malloc((F->patch_ext[2] + 1) * sizeof(std::uint32_t)));
    if (tiled) p.cache = cache_create(t, static_cast<std::uint32_t>(tiles));
    p.memo = memo;
    if (!p.values || !ok || !p.seg || (tiled && !p.cache)) return HJT_ERR_NO_MEMORY;
  }
  F->patch = true;
  return HJT_OK;
}

void fast3_destroy(hjt_controller* c) {
  Fast3* F = c->fast3;
  if (!F) return;
  for (PatchSlot& p : F->slots) {
    std::free(p.values);
    for (int k = 0; k < 3; ++k)
      std::free(p.map[k]), std::free(p.blk[k]), std::free(p.loc[k]), std::free(p.bext[k]);
    std::free(p.seg);
    cache_destroy(p.cache);
  }
  if (F->groups)
    for (std::uint32_t q = 0; q < c->cloud.h.cloud_count; ++q) heading_groups_free(F->groups[q]);
  std::free(F->groups);
  std::free(F->emin);
  std::free(F->emax);
  std::free(F->hull_start), std::free(F->hull_x), std::free(F->hull_y);
  std::free(F);
  c->fast3 = nullptr;
}


bool fast3_grouped(const hjt_controller* c) {
  return c->fast3 && c->fast3->groups && c->fast3->groups[0].count > 0;
}

int fast3_scan(const hjt_controller* c, std::uint32_t cloud, const Frame& f, Best& best,
               double* scores) {
  Fast3* F = c->fast3;
  if (!F) return kFastNone;
  const hjt_table* t = c->table;
  const CloudView& v = c->cloud;
  const std::uint32_t n = v.h.state_dim;
  const double* ends0 = v.endpoints(cloud, 0);
  KArgs k;
  double tmin[3], tmax[3];
  bool out = false, seam = false;
  for (int a = 0; a < 3; ++a) {
    const RuntimeAxis& ra = t->axes[a];
    const Form& fm = f.table[a];
    KAxis& x = k.ax[a];
    x.a = (fm.a - ra.lo) * ra.inv_spacing;
    x.b = fm.b * ra.inv_spacing;
    x.c = fm.c * ra.inv_spacing;
    x.e1 = fm.e1;
    x.e2 = fm.e2;
    x.h = ra.spacing;
    if (!(std::fabs(x.a) < 1e9)) return kFastNone;  // far off the grid: the general scan
    const double nn = ra.n;
    if (ra.periodic) x.a -= nn * std::floor(x.a / nn);  // once per step: the base wraps to [0, n)
    double lo, hi;
    if (fm.e1 != fm.e2) {  // rotated planar coordinate (e1 = x, e2 = y): extremes on the hull
      double plo = INFINITY, phi = -INFINITY;
      for (std::uint32_t j = F->hull_start[cloud]; j < F->hull_start[cloud + 1]; ++j) {
        const double s = x.b * F->hull_x[j] + x.c * F->hull_y[j];
        plo = s < plo ? s : plo, phi = s > phi ? s : phi;
      }
      lo = x.a + plo, hi = x.a + phi;
    } else {
      const std::uint64_t d = static_cast<std::uint64_t>(fm.e1 - ends0) / v.h.point_count;
      const double s = x.b + x.c, p = s * F->emin[cloud * n + d], q = s * F->emax[cloud * n + d];
      lo = x.a + (p < q ? p : q), hi = x.a + (p < q ? q : p);
    }
    lo -= kMargin, hi += kMargin;
    // A cloud spread far beyond any grid (a hostile CLOUD section): the general scan, whose
    // locate stays finite, instead of int64 conversions that overflow below.
    if (!(std::fabs(lo) < 1e9 && std::fabs(hi) < 1e9)) return kFastNone;
    if (ra.periodic) {
      if (hi > nn - 1 && lo - nn >= 0) x.a -= nn, lo -= nn, hi -= nn;
      if (lo < 0 && hi + nn <= nn - 1) x.a += nn, lo += nn, hi += nn;
      seam = seam || lo < 0 || hi > nn - 1;
      x.glo = -INFINITY, x.ghi = INFINITY;
    } else {
      out = out || lo < 0 || hi > nn - 1;
      x.glo = 0.0, x.ghi = nn - 1;
    }
    x.top = nn - 1, x.cell_max = nn - 2;
    tmin[a] = lo, tmax[a] = hi;
  }
  k.s0 = static_cast<std::int64_t>(t->strides[0]);
  k.s1 = static_cast<std::int64_t>(t->strides[1]);
  k.ds0 = static_cast<double>(k.s0), k.ds1 = static_cast<double>(k.s1);
  k.cost = v.cost(cloud);
  k.cw = c->options.cost_weight;
  k.vw = c->options.value_weight;
  k.slope = t->outside_slope;
  k.P = v.h.point_count;
  if (F->groups && F->groups[cloud].count && kernel_shape(k) == kShapeSe2 &&
      k.ax[2].e1 == v.endpoints(cloud, F->psi_dim) && k.ax[0].e1 != k.ax[0].e2) {
    const HeadingGroups& g = F->groups[cloud];
    const auto dim = [&](const double* e) {
      return static_cast<std::uint64_t>(e - ends0) / v.h.point_count;
    };
    k.grp = &g;
    k.gx = g.dims + dim(k.ax[0].e1) * g.padded;
    k.gy = g.dims + dim(k.ax[0].e2) * g.padded;
    const bool swapped = dim(k.ax[0].e1) != static_cast<std::uint64_t>(v.h.se2_axes[0]);
    k.hx = swapped ? g.hull_y : g.hull_x;
    k.hy = swapped ? g.hull_x : g.hull_y;
  }
  if (c->raw && c->blend_count == 1 && !seam) {
    const ValueArray& va = t->values[c->blend_situation[0]];
    best = va.codec == HJT_CODEC_RAW_F64
               ? scan3_run(c, k, static_cast<const double*>(va.data), f, out, scores)
               : scan3_run(c, k, static_cast<const float*>(va.data), f, out, scores);
    return kFastDirect;
  }
  if (!F->patch) return kFastNone;
  std::int64_t origin[3];
  std::uint32_t ext[3];
  for (int a = 0; a < 3; ++a) {
    origin[a] = static_cast<std::int64_t>(std::floor(tmin[a]));
    const std::int64_t e = static_cast<std::int64_t>(std::floor(tmax[a])) - origin[a] + 2;
    if (e < 2 || e > F->max_ext[a]) return kFastNone;
    ext[a] = static_cast<std::uint32_t>(e);
  }
  PatchSlot* p = nullptr;
  for (std::uint32_t i = 0; i < F->slot_count; ++i)
    if (!__atomic_exchange_n(&F->slots[i].busy, 1, __ATOMIC_ACQUIRE)) {
      p = &F->slots[i];
      break;
    }
  if (!p) return kFastNone;  // more concurrent steps than slots: the general scan
  bool inside = p->valid && p->generation == c->blend_generation;
  for (int a = 0; a < 3; ++a)
    inside = inside && origin[a] >= p->origin[a] && origin[a] + ext[a] <= p->origin[a] + p->ext[a];
  if (!inside) {  // a new patch: the box plus F->reuse nodes a side, within the box's tiles
    for (int a = 0; a < 3; ++a) {
      std::int64_t lo = origin[a] - F->reuse, hi = origin[a] + ext[a] - 1 + F->reuse;
      if (F->tile[a]) {
        const std::int64_t g0 = origin[a], g1 = origin[a] + ext[a] - 1;
        const std::int64_t lim0 = patch_limit(t->axes[a], F->tile[a], g0, false);
        const std::int64_t lim1 = patch_limit(t->axes[a], F->tile[a], g1, true);
        lo = lo > lim0 ? lo : lim0, hi = hi < lim1 ? hi : lim1;
      }
      p->origin[a] = lo, p->ext[a] = static_cast<std::uint32_t>(hi - lo + 1);
    }
    p->generation = c->blend_generation;
    fill_patch(c, *p);
    p->valid = true;
  }
  for (int a = 0; a < 3; ++a) {
    KAxis& x = k.ax[a];
    const double o = static_cast<double>(p->origin[a]);
    x.a -= o, x.glo -= o, x.ghi -= o;
    x.top = p->ext[a] - 1.0, x.cell_max = p->ext[a] - 2.0;
  }
  k.s0 = std::int64_t{p->ext[1]} * p->ext[2];
  k.s1 = p->ext[2];
  k.ds0 = static_cast<double>(k.s0), k.ds1 = static_cast<double>(k.s1);
  best = scan3_run(c, k, static_cast<const double*>(p->values), f, out, scores);
  __atomic_store_n(&p->busy, 0, __ATOMIC_RELEASE);
  return kFastPatch;
}

}  // namespace hjtab::runtime::detail
