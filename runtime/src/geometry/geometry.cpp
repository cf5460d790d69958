// Smallest enclosing circle (Welzl, iterative) and the seed's safe-passage test.
#include <cmath>
#include <cstdint>

#include "hjtab/hjt_geometry.h"

namespace {

constexpr double kSlack = 1e-12;  // relative tolerance for "inside" against rounding

struct P {
  double x, y;
};

inline P at(const double* xy, std::size_t i) { return {xy[2 * i], xy[2 * i + 1]}; }

inline bool inside(const hjt_circle& c, P p) {
  return std::hypot(p.x - c.x, p.y - c.y) <= c.r * (1 + kSlack) + kSlack;
}

hjt_circle from2(P a, P b) {
  return {(a.x + b.x) / 2, (a.y + b.y) / 2, std::hypot(a.x - b.x, a.y - b.y) / 2};
}

// Circumcircle of three points; collinear points fall back to the widest pair.
hjt_circle from3(P a, P b, P c) {
  const double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y;
  const double d = 2 * (bx * cy - by * cx);
  if (std::abs(d) < 1e-300) {
    hjt_circle best = from2(a, b);
    const hjt_circle ac = from2(a, c), bc = from2(b, c);
    if (ac.r > best.r) best = ac;
    if (bc.r > best.r) best = bc;
    return best;
  }
  const double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
  const double ux = (cy * b2 - by * c2) / d, uy = (bx * c2 - cx * b2) / d;
  return {a.x + ux, a.y + uy, std::hypot(ux, uy)};
}

void swap_points(double* xy, std::size_t i, std::size_t j) {
  const double x = xy[2 * i], y = xy[2 * i + 1];
  xy[2 * i] = xy[2 * j];
  xy[2 * i + 1] = xy[2 * j + 1];
  xy[2 * j] = x;
  xy[2 * j + 1] = y;
}

// Segment-segment intersection; returns false when they do not cross (parallel included).
bool intersect(P p, P p2, P q, P q2, P& out) {
  const double rx = p2.x - p.x, ry = p2.y - p.y, sx = q2.x - q.x, sy = q2.y - q.y;
  const double den = rx * sy - ry * sx;
  if (std::abs(den) < 1e-300) return false;
  const double t = ((q.x - p.x) * sy - (q.y - p.y) * sx) / den;
  const double u = ((q.x - p.x) * ry - (q.y - p.y) * rx) / den;
  if (t < 0 || t > 1 || u < 0 || u > 1) return false;
  out = {p.x + t * rx, p.y + t * ry};
  return true;
}

}  // namespace

extern "C" {

hjt_status hjt_enclosing_circle(double* xy, size_t n, hjt_circle* out) {
  if (!xy || !out || n == 0) return HJT_ERR_ARGUMENT;
  for (std::size_t i = 0; i < 2 * n; ++i)
    if (!std::isfinite(xy[i])) return HJT_ERR_ARGUMENT;
  std::uint64_t s = 0x9E3779B97F4A7C15ULL ^ n;  // deterministic xorshift shuffle: same input, same work
  for (std::size_t i = n; i-- > 1;) {
    s ^= s << 13;
    s ^= s >> 7;
    s ^= s << 17;
    swap_points(xy, i, static_cast<std::size_t>(s % (i + 1)));
  }
  hjt_circle c{xy[0], xy[1], 0.0};
  for (std::size_t i = 1; i < n; ++i) {
    if (inside(c, at(xy, i))) continue;
    c = {xy[2 * i], xy[2 * i + 1], 0.0};  // point i is on the boundary
    for (std::size_t j = 0; j < i; ++j) {
      if (inside(c, at(xy, j))) continue;
      c = from2(at(xy, i), at(xy, j));  // i and j on the boundary
      for (std::size_t k = 0; k < j; ++k)
        if (!inside(c, at(xy, k))) c = from3(at(xy, i), at(xy, j), at(xy, k));
    }
  }
  *out = c;
  return HJT_OK;
}

hjt_status hjt_safe_passage(const hjt_circle* c1, const hjt_circle* c2, const double pv[2],
                            const double pl[2], double ds, hjt_passage* out) {
  if (!c1 || !c2 || !pv || !pl || !out || !(ds >= 0) || !(c1->r >= 0) || !(c2->r >= 0)) return HJT_ERR_ARGUMENT;
  *out = {};
  out->gap = std::hypot(c2->x - c1->x, c2->y - c1->y) - c1->r - c2->r - 2 * ds;
  P a{};
  if (!intersect({c1->x, c1->y}, {c2->x, c2->y}, {pv[0], pv[1]}, {pl[0], pl[1]}, a)) return HJT_OK;
  out->crosses = 1;
  out->a[0] = a.x;
  out->a[1] = a.y;
  const double r1 = c1->r, r2 = c2->r;
  out->l1 = std::hypot(a.x - pv[0], a.y - pv[1]) + std::sqrt((r1 + ds) * (r1 + ds) - r1 * r1);
  out->l2 = std::hypot(pl[0] - a.x, pl[1] - a.y);
  out->h1 = std::sqrt(r1 * r1 + out->l1 * out->l1);
  out->h2 = std::sqrt(r2 * r2 + out->l2 * out->l2);
  out->margin = out->h1 + out->h2 - r1 - r2 - 2 * ds;
  out->safe = out->margin > 0 && out->gap > 0;
  return HJT_OK;
}

}  // extern "C"
