// 6-D runtime queries (issue 19 item 6) and the AS-MPC step on a 6-D auv3dof table (item 7):
// multilinear and the Proposition 3 simplex against references written here (a 64-corner loop;
// the Kuhn simplex with barycentric weights from a linear solve), on raw f64 / f32 and TILED
// tables; the step against a brute-force argmin over cloud points integrated and moved here.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <vector>

#include "controller_support.hpp"
#include "hjtab/compress/codec.hpp"
#include "hjtab/hjb/models.hpp"

using namespace hjtab;

namespace {

constexpr int D = 6;

// 9 x 9 x 8 x 5 x 5 x 5, heading periodic: the AUV's (x, y, psi, u, v, r).
Grid six_grid() {
  return Grid({{"x", -4.0, 4.0, 9, false, "m"},
               {"y", -4.0, 4.0, 9, false, "m"},
               {"psi", -M_PI, M_PI, 8, true, "rad"},
               {"u", -0.2, 1.8, 5, false, "m/s"},
               {"v", -0.5, 0.5, 5, false, "m/s"},
               {"r", -1.0, 1.0, 5, false, "rad/s"}});
}

// Smooth, coupling psi with u and v with r; periodic in psi.
double smooth(const double* x) {
  return std::sin(0.4 * x[0]) + 0.05 * x[1] * x[1] + 0.5 * std::cos(x[2] - 0.3) + 0.4 * x[3] * x[3] +
         x[4] * x[5] + 0.3 * std::sin(x[3] + x[5]);
}
// Entrywise bound of its Hessian |d2f/dx_k dx_l| over the whole space (by hand from smooth()).
double hessian_bound(int k, int l) {
  static const double H[D][D] = {{0.16, 0, 0, 0, 0, 0},  {0, 0.1, 0, 0, 0, 0},
                                 {0, 0, 0.5, 0, 0, 0},   {0, 0, 0, 1.1, 0, 0.3},
                                 {0, 0, 0, 0, 0, 1.0},   {0, 0, 0, 0.3, 1.0, 0.3}};
  return H[k][l];
}

// One axis of the reference: the cell of x (clamped or wrapped), lower node i, upper i1, fraction.
struct RefCell {
  std::size_t i0[D], i1[D];
  double w[D];
  double outside2 = 0;  // squared distance to the grid's box
};
RefCell ref_cell(const Grid& g, const double* x) {
  RefCell c;
  for (int k = 0; k < D; ++k) {
    const Axis& a = g.axis(k);
    const double h = a.spacing();
    double t;
    if (a.periodic) {
      t = (x[k] - a.lo) / h;
      t -= a.n * std::floor(t / a.n);
      c.i0[k] = std::min<std::size_t>(static_cast<std::size_t>(t), a.n - 1);
      c.i1[k] = (c.i0[k] + 1) % a.n;
    } else {
      const double xc = std::clamp(x[k], a.lo, a.hi);
      c.outside2 += (x[k] - xc) * (x[k] - xc);
      t = (xc - a.lo) / h;
      c.i0[k] = std::min<std::size_t>(static_cast<std::size_t>(t), a.n - 2);
      c.i1[k] = c.i0[k] + 1;
    }
    c.w[k] = t - static_cast<double>(c.i0[k]);
  }
  return c;
}

std::size_t flat(const Grid& g, const std::size_t* idx) {
  std::size_t f = 0;
  for (int k = 0; k < D; ++k) f += idx[k] * g.stride(k);
  return f;
}

// Multilinear by its definition: sum over the 64 corners of prod_k (w_k or 1 - w_k) V(corner).
double ref_multilinear(const Grid& g, const std::vector<double>& v, const RefCell& c) {
  double sum = 0;
  for (int corner = 0; corner < (1 << D); ++corner) {
    std::size_t idx[D];
    double weight = 1;
    for (int k = 0; k < D; ++k) {
      const bool up = (corner >> k) & 1;
      idx[k] = up ? c.i1[k] : c.i0[k];
      weight *= up ? c.w[k] : 1 - c.w[k];
    }
    sum += weight * v[flat(g, idx)];
  }
  return sum;
}

// Solves the (D + 1) x (D + 1) system A lambda = b by Gaussian elimination, partial pivoting.
void solve(double A[D + 1][D + 1], double* b) {
  for (int col = 0; col <= D; ++col) {
    int p = col;
    for (int r = col + 1; r <= D; ++r)
      if (std::abs(A[r][col]) > std::abs(A[p][col])) p = r;
    std::swap(A[p], A[col]);
    std::swap(b[p], b[col]);
    for (int r = col + 1; r <= D; ++r) {
      const double f = A[r][col] / A[col][col];
      for (int k = col; k <= D; ++k) A[r][k] -= f * A[col][k];
      b[r] -= f * b[col];
    }
  }
  for (int r = D; r >= 0; --r) {
    for (int k = r + 1; k <= D; ++k) b[r] -= A[r][k] * b[k];
    b[r] /= A[r][r];
  }
}

// Proposition 3 on the Kuhn (Freudenthal) simplex of the cell: its 7 vertices step from the lower
// corner along the axes in decreasing order of fraction; the point's barycentric coordinates
// there, found by a linear solve (and checked >= 0: the simplex holds the point), weight V.
double ref_simplex(const Grid& g, const std::vector<double>& v, const RefCell& c) {
  int order[D];
  std::iota(order, order + D, 0);
  std::stable_sort(order, order + D, [&](int a, int b) { return c.w[a] > c.w[b]; });
  double corner[D + 1][D] = {};  // vertex offsets in cell units
  std::size_t node[D + 1];
  std::size_t idx[D];
  for (int k = 0; k < D; ++k) idx[k] = c.i0[k];
  node[0] = flat(g, idx);
  for (int i = 1; i <= D; ++i) {
    for (int k = 0; k < D; ++k) corner[i][k] = corner[i - 1][k];
    corner[i][order[i - 1]] = 1;
    idx[order[i - 1]] = c.i1[order[i - 1]];
    node[i] = flat(g, idx);
  }
  double A[D + 1][D + 1], lambda[D + 1];
  for (int k = 0; k < D; ++k) {
    for (int i = 0; i <= D; ++i) A[k][i] = corner[i][k];
    lambda[k] = c.w[k];
  }
  for (int i = 0; i <= D; ++i) A[D][i] = 1;
  lambda[D] = 1;
  solve(A, lambda);
  double sum = 0;
  for (int i = 0; i <= D; ++i) {
    REQUIRE(lambda[i] >= -1e-12);
    sum += lambda[i] * v[node[i]];
  }
  return sum;
}

// Query points: uniform over the box with psi over three turns, plus nodes, faces, the periodic
// seam, the upper ends, and (when `outside`) points beyond the non-periodic ends.
std::vector<std::array<double, D>> query_points(const Grid& g, std::size_t count, bool outside) {
  std::mt19937_64 rng(19);
  std::vector<std::array<double, D>> pts;
  for (std::size_t j = 0; j < count; ++j) {
    std::array<double, D> x;
    for (int k = 0; k < D; ++k) {
      const Axis& a = g.axis(k);
      const double span = a.hi - a.lo;
      std::uniform_real_distribution<double> u(a.periodic ? a.lo - span : a.lo,
                                               a.periodic ? a.hi + span : a.hi);
      x[k] = u(rng);
      if (j % 7 == 1) x[k] = a.coordinate(rng() % a.n);              // on a node
      if (j % 11 == 2 && k == 2) x[k] = a.hi - 1e-13;                // the periodic seam
      if (j % 13 == 3 && !a.periodic) x[k] = a.hi;                   // the upper face
      if (outside && j % 5 == 4 && !a.periodic && k % 2 == 0) x[k] = a.hi + 0.3 * span;
    }
    pts.push_back(x);
  }
  return pts;
}

// A small auv3dof cloud (one member, from rest): 3 x 3 controls over 0.5 s.
std::vector<unsigned char> small_cloud() {
  hjb::CloudOptions co;
  co.horizon = 0.5;
  co.levels = {3, 3};
  return hjb::make_cloud_section(hjb::Auv3dof{}, co);
}

// The table's values as hjt_decode_values gives them (the codec's, or the stored floats).
std::vector<double> decoded(const hjt_table* t) {
  std::vector<double> v(hjt_node_count(t));
  REQUIRE(hjt_decode_values(t, 0, v.data(), v.size()) == HJT_OK);
  return v;
}

hjt_controller* controller(const hjt_table* t, std::uint32_t interp) {
  hjt_controller_options o;
  hjt_controller_default_options(&o);
  o.interpolation = interp;
  hjt_status st;
  hjt_controller* c = hjt_controller_create(t, &o, &st);
  REQUIRE(st == HJT_OK);
  return c;
}

}  // namespace

TEST_CASE("6-D multilinear and simplex queries equal independent references", "[runtime][six_d]") {
  test::TempDir dir;
  const Grid g = six_grid();
  TableSet set(g, {});
  set.add({}, test::table_of(g, smooth));
  set.outside_slope = 0.75;
  test::write_with_clouds(dir / "f64.hjt", set, {small_cloud()});
  test::write_with_clouds(dir / "f32.hjt", set, {small_cloud()}, formats::ValueType::kFloat32);
  {  // the same values TILED: the queries read nodes through the codec
    auto sections = formats::table_set_sections(set, {formats::ValueType::kFloat64, "test"});
    for (auto& sec : sections) {
      if (sec.type != HJT_SECTION_VALUES) continue;
      compress::EncodeOptions eo;
      eo.codec = compress::Codec::kTiled;
      eo.tolerance = 1e-4;
      const auto e = compress::encode(g, set.table(0).values, eo);
      sec.codec = e.codec_id, sec.payload = e.payload, sec.decoded_length = g.size() * 8;
    }
    formats::HjtSection cloud;
    cloud.type = HJT_SECTION_CLOUD;
    cloud.payload = small_cloud();
    sections.push_back(std::move(cloud));
    formats::write_container(dir / "tiled.hjt", sections);
  }
  const auto pts = query_points(g, 4000, true);
  for (const char* file : {"f64.hjt", "f32.hjt", "tiled.hjt"}) {
    INFO(file);
    hjt_status st;
    hjt_table* t = hjt_open((dir / file).c_str(), &st);
    REQUIRE(st == HJT_OK);
    const std::vector<double> v = decoded(t);
    hjt_controller* ml = controller(t, HJT_INTERP_MULTILINEAR);
    hjt_controller* sx = controller(t, HJT_INTERP_SIMPLEX);
    double worst_ml = 0, worst_sx = 0, worst_mlc = 0;
    std::size_t outside = 0;
    for (const auto& x : pts) {
      const RefCell c = ref_cell(g, x.data());
      const double out = set.outside_slope * std::sqrt(c.outside2);
      const hjt_status expect = c.outside2 > 0 ? HJT_OUTSIDE : HJT_OK;
      outside += c.outside2 > 0;
      double got;
      REQUIRE(hjt_value(t, 0, x.data(), &got) == expect);
      worst_ml = std::max(worst_ml, std::abs(got - (ref_multilinear(g, v, c) + out)));
      REQUIRE(hjt_controller_value(ml, x.data(), &got) == expect);
      worst_mlc = std::max(worst_mlc, std::abs(got - (ref_multilinear(g, v, c) + out)));
      REQUIRE(hjt_controller_value(sx, x.data(), &got) == expect);
      worst_sx = std::max(worst_sx, std::abs(got - (ref_simplex(g, v, c) + out)));
    }
    INFO("max |runtime - reference|: hjt_value " << worst_ml << ", controller multilinear "
                                                 << worst_mlc << ", simplex " << worst_sx);
    CHECK(outside > 100);
    CHECK(worst_ml <= 1e-12);
    CHECK(worst_mlc <= 1e-12);
    CHECK(worst_sx <= 1e-12);
    hjt_controller_destroy(ml);
    hjt_controller_destroy(sx);
    hjt_close(t);
  }
}

TEST_CASE("6-D interpolation errors against the analytic function stay within their bounds",
          "[runtime][six_d]") {
  test::TempDir dir;
  const Grid g = six_grid();
  TableSet set(g, {});
  set.add({}, test::table_of(g, smooth));
  test::write_with_clouds(dir / "a.hjt", set, {small_cloud()});
  test::Handle h = test::open_controller(dir / "a.hjt");
  hjt_controller* sx = controller(h.table, HJT_INTERP_SIMPLEX);
  // Multilinear: sum_k h_k^2 / 8 max |f_kk| (axis by axis). Linear on a simplex: the point is a
  // convex blend of vertices x_i with sum lambda_i (x_i - x) = 0, so the error is
  // sum lambda_i (f(x_i) - f(x) - grad f . (x_i - x)) <= 1/2 sum_kl |f_kl| h_k h_l.
  double bound_ml = 0, bound_sx = 0;
  for (int k = 0; k < D; ++k)
    for (int l = 0; l < D; ++l) {
      const double hk = g.axis(k).spacing(), hl = g.axis(l).spacing();
      if (k == l) bound_ml += hk * hk / 8 * hessian_bound(k, k);
      bound_sx += 0.5 * hessian_bound(k, l) * hk * hl;
    }
  double max_ml = 0, max_sx = 0, sum_ml = 0, sum_sx = 0;
  const auto pts = query_points(g, 20000, false);
  for (const auto& x : pts) {
    double a, b;
    REQUIRE(hjt_value(h.table, 0, x.data(), &a) == HJT_OK);
    REQUIRE(hjt_controller_value(sx, x.data(), &b) == HJT_OK);
    const double f = smooth(x.data());
    max_ml = std::max(max_ml, std::abs(a - f)), sum_ml += std::abs(a - f);
    max_sx = std::max(max_sx, std::abs(b - f)), sum_sx += std::abs(b - f);
  }
  std::printf("6-D analytic errors (%zu points): multilinear max %.4g mean %.4g (bound %.4g); "
              "simplex max %.4g mean %.4g (bound %.4g)\n",
              pts.size(), max_ml, sum_ml / pts.size(), bound_ml, max_sx, sum_sx / pts.size(),
              bound_sx);
  CHECK(max_ml <= bound_ml);
  CHECK(max_sx <= bound_sx);
  CHECK(max_ml > 0.01 * bound_ml);  // the bounds are not vacuous for this function and grid
  hjt_controller_destroy(sx);
}

namespace {

// An analytic minimum-time-like table on the 6-D grid: distance to (3, 1), heading error, and
// terms in (u, v, r).
double auv_value(const double* x) {
  const double dx = 3.0 - x[0], dy = 1.0 - x[1];
  const double err = std::remainder(std::atan2(dy, dx) - x[2], 2 * M_PI);
  return std::hypot(dx, dy) / 1.5 + 0.8 * (1 - std::cos(err)) + 0.3 * (x[3] - 1.2) * (x[3] - 1.2) +
         0.5 * x[4] * x[4] + 0.2 * (x[5] - 0.3 * std::sin(err)) * (x[5] - 0.3 * std::sin(err));
}

}  // namespace

TEST_CASE("AS-MPC step on a 6-D auv3dof table equals a brute-force argmin", "[runtime][six_d]") {
  test::TempDir dir;
  const Grid g = six_grid();
  TableSet set(g, {});
  set.add({}, test::table_of(g, auv_value));
  const hjb::Auv3dof m;
  hjb::CloudOptions co;
  co.horizon = 1.0;
  co.reference = {0, 0, 0, 0.8, 0.05, 0.1};  // one member, moving
  co.control_weights = {0.002, 0.01};
  for (double tu : {0.0, 2.5, 5.0, 7.5, 10.0})
    for (double tr : {-5.0, -3.0, -1.0, 0.0, 1.0, 3.0, 5.0}) co.alphabet.push_back({tu, tr});
  const auto cloud = hjb::make_cloud_section(m, co);
  test::write_with_clouds(dir / "f64.hjt", set, {cloud});
  test::write_with_clouds(dir / "f32.hjt", set, {cloud}, formats::ValueType::kFloat32);
  {
    auto sections = formats::table_set_sections(set, {formats::ValueType::kFloat64, "test"});
    for (auto& sec : sections) {
      if (sec.type != HJT_SECTION_VALUES) continue;
      compress::EncodeOptions eo;
      eo.codec = compress::Codec::kTiled;
      eo.tolerance = 1e-4;
      const auto e = compress::encode(g, set.table(0).values, eo);
      sec.codec = e.codec_id, sec.payload = e.payload, sec.decoded_length = g.size() * 8;
    }
    formats::HjtSection s;
    s.type = HJT_SECTION_CLOUD;
    s.payload = cloud;
    sections.push_back(std::move(s));
    formats::write_container(dir / "tiled.hjt", sections);
  }
  // The cloud's points in its own frame (from the origin pose), integrated here as hjb does.
  const std::size_t P = co.alphabet.size();
  std::vector<std::array<double, D>> end(P);
  std::vector<double> cost(P);
  for (std::size_t j = 0; j < P; ++j)
    hjb::detail::integrate<hjb::Auv3dof>(&m, co.reference.data(), co.alphabet[j].data(), 1,
                                         co.horizon, 0.5 / m.lipschitz_bound(), co, end[j].data(),
                                         &cost[j]);
  const hjt_obstacle obstacle{1.2, 0.4, 0.3};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> px(-2.5, 2.5), ppsi(-M_PI, M_PI);
  for (const char* file : {"f64.hjt", "f32.hjt", "tiled.hjt"})
    for (std::uint32_t interp : {HJT_INTERP_MULTILINEAR, HJT_INTERP_SIMPLEX}) {
      INFO(file << (interp == HJT_INTERP_SIMPLEX ? " simplex" : " multilinear"));
      hjt_controller_options o;
      hjt_controller_default_options(&o);
      o.interpolation = interp;
      o.value_weight = 1.3;
      o.cost_weight = 0.7;
      test::Handle h = test::open_controller(dir / file, &o);
      REQUIRE(hjt_controller_set_obstacles(h.ctrl, &obstacle, 1) == HJT_OK);
      const std::vector<double> v = decoded(h.table);
      for (int trial = 0; trial < 20; ++trial) {
        const double s[D] = {px(rng), px(rng), ppsi(rng), 0.8, 0.05, 0.1};
        const double cs = std::cos(s[2]), sn = std::sin(s[2]);
        double best = INFINITY;
        std::vector<double> J(P), V(P);
        std::vector<std::array<double, D>> world(P);
        for (std::size_t j = 0; j < P; ++j) {
          auto& z = world[j];
          z = end[j];  // body velocities are stored absolute
          z[0] = s[0] + cs * end[j][0] - sn * end[j][1];
          z[1] = s[1] + sn * end[j][0] + cs * end[j][1];
          z[2] = s[2] + end[j][2];
          const RefCell c = ref_cell(g, z.data());
          REQUIRE(c.outside2 == 0);  // the grid holds every point: no outside term to mirror
          V[j] = interp == HJT_INTERP_SIMPLEX ? ref_simplex(g, v, c) : ref_multilinear(g, v, c);
          const double d = std::hypot(z[0] - obstacle.x, z[1] - obstacle.y) - obstacle.radius;
          J[j] = o.cost_weight * cost[j] + o.value_weight * V[j] +
                 hjt_obstacle_penalty(o.obstacle_weight, o.safety_distance, d);
          best = std::min(best, J[j]);
        }
        hjt_asmpc_out out;
        REQUIRE(hjt_asmpc_step(h.ctrl, s, &out) == HJT_OK);
        // Ties within rounding may pick another point of the same score.
        CHECK(std::abs(J[out.point] - best) <= 1e-12);
        CHECK(std::abs(out.value - best) <= 1e-12);
        const std::size_t j = out.point;
        CHECK(std::abs(out.table_value - V[j]) <= 1e-12);
        CHECK(std::abs(out.running_cost - cost[j]) <= 1e-12);
        for (int k = 0; k < D; ++k) CHECK(std::abs(out.predicted[k] - world[j][k]) <= 1e-12);
        CHECK(out.control[0] == co.alphabet[j][0]);
        CHECK(out.control[1] == co.alphabet[j][1]);
      }
    }
}
