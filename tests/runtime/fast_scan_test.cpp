// The 3-D fast path of the AS-MPC step (direct table reads and per-step patches, AVX2 and
// portable kernels) against a straightforward evaluation of every cloud point through hjt_value.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "controller_support.hpp"
#include "hjtab/compress/codec.hpp"
#include "hjtab/hjb/models.hpp"
#include "controller/scan_internal.h"
#include "hjtab/runtime_testing.hpp"

using namespace hjtab;
using test::Handle;
using test::open_controller;

namespace {

Grid grid() {
  return Grid({{"x", -5.0, 5.0, 41, false, "m"},
               {"y", -4.0, 4.0, 33, false, "m"},
               {"psi", -M_PI, M_PI, 32, true, "rad"}});
}

double field(const double* x, double shift) {
  return 0.5 * std::hypot(x[0] - 1 - shift, x[1] + 0.5) + 0.3 * (1 - std::cos(x[2] - 0.7)) +
         0.1 * std::sin(3 * x[0] * x[1]);
}

// Two situations (parameter c = 0 and 1) and a cloud of 7 x 5 controls (35 points: a tail).
// translate: an integrator3d cloud (TRANSLATE: z moves along the periodic axis) instead.
// levels / horizon: another unicycle cloud (21 x 5: heading groups of 21 points, which the
// AVX-512F kernel scans group by group; 16 x 5 over 3 s makes groups, and some runs of 8
// points, too wide for a window).
std::filesystem::path write_table(const test::TempDir& dir, const std::string& name, int codec,
                                  bool translate = false, std::vector<std::size_t> levels = {},
                                  double horizon = 1.0) {
  const Grid g = grid();
  TableSet set(g, {"c"});
  set.add({0.0}, test::table_of(g, [](const double* x) { return field(x, 0.0); }));
  set.add({1.0}, test::table_of(g, [](const double* x) { return field(x, 0.8); }));
  set.outside_slope = 2.0;
  hjb::CloudOptions co;
  co.horizon = horizon;
  co.levels = translate ? std::vector<std::size_t>{3, 5, 3} : std::vector<std::size_t>{7, 5};
  if (!levels.empty()) co.levels = levels;
  co.max_step = 0.05;
  co.control_weights =
      translate ? std::vector<double>{0.1, 0.05, 0.05} : std::vector<double>{0.1, 0.05};
  const auto type = codec == 1 ? formats::ValueType::kFloat32 : formats::ValueType::kFloat64;
  auto sections = formats::table_set_sections(set, {type, "test"});
  for (auto& s : sections) {
    if (s.type != HJT_SECTION_VALUES || codec < 2) continue;
    compress::EncodeOptions o;
    o.codec = codec == 2 ? compress::Codec::kTiled : compress::Codec::kBlockq;
    o.tolerance = 1e-3;
    o.tile = 8;
    const auto e = compress::encode(g, set.table(s.situation).values, o);
    s.codec = e.codec_id;
    s.payload = e.payload;
    s.decoded_length = g.size() * sizeof(double);
  }
  formats::HjtSection cloud;
  cloud.type = HJT_SECTION_CLOUD;
  cloud.payload = translate ? hjb::make_cloud_section(hjb::Integrator3{}, co)
                            : hjb::make_cloud_section(hjb::Unicycle{}, co);
  sections.push_back(std::move(cloud));
  const auto path = dir.path() / name;
  formats::write_container(path, sections);
  return path;
}

struct Counts {
  int direct = 0, patch = 0, states = 0;
};

// Every point's score from the fast path equals cost + sum_b w_b hjt_value_b + penalties.
void check_states(bool translate, const Handle& h, const double* weights,
                  const std::vector<hjt_obstacle>& obs, Counts& n) {
  hjt_cloud_info info;
  REQUIRE(hjt_controller_cloud(h.ctrl, &info) == HJT_OK);
  hjt_section_view cs{};
  for (std::uint32_t i = 0; i < hjt_section_count(h.table); ++i)
    if (hjt_section(h.table, i, &cs) == HJT_OK && cs.type == HJT_SECTION_CLOUD) break;
  // The cloud section's endpoint arrays (one family member): header, alphabet, then points.
  const auto* base = static_cast<const unsigned char*>(cs.data) + sizeof(hjt_cloud_header) +
                     std::size_t{info.alphabet_size} * info.control_dim * 8;
  const auto* ends = reinterpret_cast<const double*>(base);
  const double* cost = ends + 3 * info.point_count;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(-6.0, 6.0), uy(-5.0, 5.0), up(-M_PI, M_PI);
  std::vector<double> fast(info.point_count), table_v(info.point_count);
  std::vector<int> outside(info.point_count);
  for (int trial = 0; trial < 150; ++trial) {
    double s[3] = {ux(rng), uy(rng), up(rng)};
    if (trial % 5 == 0) s[2] = (trial % 10 ? 1 : -1) * (M_PI - 0.01 * trial / 5);  // near the seam
    if (trial % 7 == 0) s[0] *= 0.3, s[1] *= 0.3;                                  // well inside
    const int path = runtime::detail::asmpc_fast_scores(h.ctrl, s, fast.data());
    REQUIRE(path != runtime::detail::kFastNone);
    (path == runtime::detail::kFastDirect ? n.direct : n.patch) += 1;
    ++n.states;
    const double cs = std::cos(s[2]), sn = std::sin(s[2]);
    double best = INFINITY;
    for (std::uint32_t j = 0; j < info.point_count; ++j) {
      const double ex = ends[j], ey = ends[info.point_count + j],
                   ep = ends[2 * info.point_count + j];
      const double q[3] = {translate ? s[0] + ex : s[0] + cs * ex - sn * ey,
                           translate ? s[1] + ey : s[1] + sn * ex + cs * ey, s[2] + ep};
      double v = 0.0;
      for (std::uint32_t b = 0; b < 2; ++b) {
        if (weights[b] == 0.0) continue;
        double vb;
        const hjt_status st = hjt_value(h.table, b, q, &vb);
        REQUIRE(st >= 0);
        outside[j] = st == HJT_OUTSIDE;
        v += weights[b] * vb;
      }
      table_v[j] = v;
      double ref = cost[j] + v;
      for (const auto& o : obs)
        ref += hjt_obstacle_penalty(10.0, 0.5, std::hypot(q[0] - o.x, q[1] - o.y) - o.radius);
      INFO("trial " << trial << " j " << j << " path " << path << " s " << s[0] << " " << s[1]
                    << " " << s[2]);
      REQUIRE(fast[j] == Approx(ref).margin(1e-12).epsilon(1e-12));
      best = std::min(best, ref);
    }
    hjt_asmpc_out out;
    REQUIRE(hjt_asmpc_step(h.ctrl, s, &out) >= 0);
    CHECK(out.value == Approx(best).margin(1e-12).epsilon(1e-12));
    CHECK(out.table_value == Approx(table_v[out.point]).margin(1e-12).epsilon(1e-12));
    CHECK((out.status == HJT_OUTSIDE) == (outside[out.point] != 0));
  }
}

void check_table(const std::filesystem::path& path, bool raw, bool translate = false,
                 bool grouped = false) {
  for (const int level : {2, 1, 0}) {  // AVX-512F, AVX2, portable (capped at this CPU's)
    const int was = runtime::testing::scan_simd_level(level);
    hjt_controller_options o;
    hjt_controller_default_options(&o);
    o.situation_mode = HJT_SITUATION_INTERPOLATED;
    Handle h = open_controller(path, &o);
    CHECK(runtime::detail::fast3_grouped(h.ctrl) == grouped);
    Counts n;
    const double one[2] = {1.0, 0.0};
    check_states(translate, h, one, {}, n);
    // A blend of both situations (inverse distance: 0.7 / 0.3) and two obstacles.
    const double c = 0.3;
    REQUIRE(hjt_controller_set_params(h.ctrl, &c) == HJT_OK);
    const std::vector<hjt_obstacle> obs = {{0.5, 0.2, 0.4}, {-1.0, 1.0, 0.3}};
    REQUIRE(hjt_controller_set_obstacles(h.ctrl, obs.data(), 2) == HJT_OK);
    const double blend[2] = {(1 / 0.3) / (1 / 0.3 + 1 / 0.7), (1 / 0.7) / (1 / 0.3 + 1 / 0.7)};
    check_states(translate, h, blend, obs, n);
    runtime::testing::scan_simd_level(was);
    INFO("direct " << n.direct << " patch " << n.patch);
    CHECK(n.patch > 0);
    if (raw)
      CHECK(n.direct > 0);  // single raw situation away from the seam
    else
      CHECK(n.direct == 0);
  }
}

}  // namespace

TEST_CASE("fast AS-MPC scan equals a point-by-point reference on raw tables",
          "[runtime][fast_scan]") {
  test::TempDir dir;
  check_table(write_table(dir, "f64.hjt", 0), true);
  check_table(write_table(dir, "f32.hjt", 1), true);
  check_table(write_table(dir, "translate.hjt", 0, true), true, true);
  check_table(write_table(dir, "groups.hjt", 0, false, {21, 5}), true, false, true);
  check_table(write_table(dir, "groups32.hjt", 1, false, {21, 5}), true, false, true);
  check_table(write_table(dir, "wide.hjt", 0, false, {16, 5}, 3.0), true, false, true);
}

TEST_CASE("fast AS-MPC scan equals a point-by-point reference on compressed tables",
          "[runtime][fast_scan]") {
  test::TempDir dir;
  check_table(write_table(dir, "tiled.hjt", 2), false);
  check_table(write_table(dir, "blockq.hjt", 3), false);
  check_table(write_table(dir, "tiled_groups.hjt", 2, false, {21, 5}), false, false, true);
}

TEST_CASE("a larger tile cache for the fast path changes speed, not the step's result",
          "[runtime][fast_scan]") {
  test::TempDir dir;
  const auto path = write_table(dir, "tiled.hjt", 2, false, {21, 5});
  hjt_controller_options big;
  hjt_controller_default_options(&big);
  big.tile_cache_tiles = 200;
  Handle a = open_controller(path), b = open_controller(path, &big);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-3.0, 3.0), p(-M_PI, M_PI);
  for (int i = 0; i < 300; ++i) {  // a wandering walk: revisits hit in the big cache
    const double s[3] = {u(rng), u(rng), p(rng)};
    hjt_asmpc_out oa, ob;
    REQUIRE(hjt_asmpc_step(a.ctrl, s, &oa) >= 0);
    REQUIRE(hjt_asmpc_step(b.ctrl, s, &ob) >= 0);
    CHECK(oa.point == ob.point);
    CHECK(oa.value == ob.value);  // the same decoded nodes and kernel: bit-identical
  }
  big.tile_cache_tiles = (1u << 16) + 1;  // more than the create accepts
  hjt_status st;
  CHECK(hjt_controller_create(a.table, &big, &st) == nullptr);
  CHECK(st == HJT_ERR_ARGUMENT);
}

TEST_CASE("a step's patch spans the rotated cloud, not a disc of its radius",
          "[runtime][fast_scan]") {
  // 8-node tiles of 0.25 m cells; the unicycle cloud (v in [0, 1], 1 s) lies ahead of the
  // vehicle: up to 4 cells forward, 1.9 sideways, +-5.1 heading nodes. At node (8.5, 11.5, 16)
  // facing +x its box is x 8..13, y 9..14, heading 10..22: tiles {1} x {1} x {1, 2}. A disc of
  // the cloud's radius would also reach back to x 4.5 and out to y 7.5 (tile 0 of each): 8.
  test::TempDir dir;
  Handle h = open_controller(write_table(dir, "tiled.hjt", 2));
  const double s[3] = {-5.0 + 8.5 * 0.25, -4.0 + 11.5 * 0.25, 0.0};
  const std::uint64_t before = runtime::testing::tile_decode_count();
  hjt_asmpc_out out;
  REQUIRE(hjt_asmpc_step(h.ctrl, s, &out) >= 0);
  CHECK(runtime::testing::tile_decode_count() - before == 2);
  std::vector<double> fast(35);
  CHECK(runtime::detail::asmpc_fast_scores(h.ctrl, s, fast.data()) == runtime::detail::kFastPatch);
  CHECK(runtime::testing::tile_decode_count() - before == 2);  // the same box: the patch is reused
}
