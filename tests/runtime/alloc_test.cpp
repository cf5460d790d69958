// No heap allocation after hjt_controller_create or hjt_automaton_create (malloc counted).
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>

#include "controller_support.hpp"
#include "hjtab/hjb/models.hpp"
#include "hjtab/hjt_automaton.h"
#ifdef HJTAB_TEST_COMPRESS
#include "hjtab/compress/codec.hpp"
#endif

#if defined(__SANITIZE_ADDRESS__)
// From <sanitizer/allocator_interface.h> (libasan exports it; GCC does not ship the header).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
// ASan owns malloc: its hooks see every allocation.
static void on_malloc(const volatile void*, size_t) {
  if (g_counting.load()) ++g_allocations;
}
static void on_free(const volatile void*) {}
static const int kHooked = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
#else
extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* malloc(size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  return __libc_realloc(p, n);
}
#endif

using namespace hjtab;

TEST_CASE("steps, sub-steps and settings never allocate", "[runtime][alloc]") {
  test::TempDir dir;
  Grid g({{"x", -5.0, 5.0, 21, false, "m"},
          {"y", -5.0, 5.0, 21, false, "m"},
          {"psi", -M_PI, M_PI, 16, true, "rad"}});
  TableSet set(g, {"w"});
  for (double w : {0.0, 1.0, 2.0})
    set.add({w}, test::table_of(g, [w](const double* x) {
              return std::hypot(x[0] - w, x[1]) + std::cos(x[2]);
            }));
  hjb::CloudOptions co;
  co.horizon = 0.5;
  co.levels = {3, 5};
  co.ras_steps = 3;
  test::write_with_clouds(dir / "a.hjt", set, {hjb::make_cloud_section(hjb::Unicycle{}, co)});
  std::vector<std::string> files = {"a.hjt"};
#ifdef HJTAB_TEST_COMPRESS
  // The same table TILED: the step fills its patches through private tile caches; and ZFP when
  // the runtime decodes it (blocks into the shared cache, libzfp's state allocated with it).
  std::vector<compress::Codec> codecs = {compress::Codec::kTiled};
#ifdef HJTAB_RUNTIME_ZFP
  codecs.push_back(compress::Codec::kZfp);
#endif
  for (const compress::Codec codec : codecs) {
    auto sections = formats::table_set_sections(set, {formats::ValueType::kFloat64, "test"});
    for (auto& sec : sections) {
      if (sec.type != HJT_SECTION_VALUES) continue;
      compress::EncodeOptions eo;
      eo.codec = codec;
      eo.tolerance = 1e-3;
      eo.tile = 8;
      eo.zfp_block = 8;
      const auto e = compress::encode(g, set.table(sec.situation).values, eo);
      sec.codec = e.codec_id, sec.payload = e.payload, sec.decoded_length = g.size() * 8;
    }
    formats::HjtSection cloud;
    cloud.type = HJT_SECTION_CLOUD;
    cloud.payload = hjb::make_cloud_section(hjb::Unicycle{}, co);
    sections.push_back(std::move(cloud));
    const std::string name = std::string(compress::codec_name(codec)) + ".hjt";
    formats::write_container(dir / name, sections);
    files.push_back(name);
  }
#endif
  for (const auto& file : files) {
    INFO(file);
    hjt_status st;
    hjt_table* t = hjt_open((dir / file).c_str(), &st);
    REQUIRE(st == HJT_OK);
    for (std::uint32_t interp : {HJT_INTERP_MULTILINEAR, HJT_INTERP_SIMPLEX}) {
      hjt_controller_options o;
      hjt_controller_default_options(&o);
      o.interpolation = interp;
      o.situation_mode = HJT_SITUATION_INTERPOLATED;
      hjt_controller* c = hjt_controller_create(t, &o, &st);
      REQUIRE(st == HJT_OK);
      // Sanity of the counter itself: an allocation while counting is seen.
      g_allocations = 0;
      g_counting = true;
      void* volatile probe = std::malloc(16);  // volatile: the pair must not be optimised away
      g_counting = false;
      std::free(probe);
      REQUIRE(g_allocations.load() >= 1);

      const hjt_obstacle obs[2] = {{1, 1, 0.5}, {-2, 0, 0.3}};
      const double params = 0.7;
      double s[3] = {0.5, -1.0, 0.2};
      double sum = 0;
      g_allocations = 0;
      g_counting = true;
      hjt_controller_set_params(c, &params);
      hjt_controller_set_obstacles(c, obs, 2);
      for (int k = 0; k < 100; ++k) {
        hjt_asmpc_out out;
        hjt_asmpc_step(c, s, &out);
        for (std::uint32_t i = 1; i <= 3; ++i) {
          hjt_ras_out ro;
          hjt_rasmpc_substep(c, &out, i, s, &ro);
          sum += ro.miss;
        }
        double v;
        hjt_value(t, 0, s, &v);
        hjt_controller_value(c, s, &v);
        sum += out.value + v;
        s[0] += 0.01;
      }
      g_counting = false;
      CHECK(std::isfinite(sum));
      CHECK(g_allocations.load() == 0);
      hjt_controller_destroy(c);
    }
    hjt_close(t);
  }
}

TEST_CASE("the automaton never allocates after create", "[runtime][alloc][automaton]") {
  hjt_automaton_options o;
  hjt_automaton_default_options(&o);
  o.event_capacity = 4;  // wraps: overwriting the ring must not allocate either
  hjt_status st;
  hjt_automaton* a = hjt_automaton_create(&o, nullptr, &st);
  REQUIRE(a);
  const double goal[2] = {0, 8}, origin[2] = {0.5, 0.5};
  g_allocations = 0;
  g_counting = true;
  hjt_automaton_set_goal(a, goal);
  hjt_automaton_set_origin(a, origin);
  double w[2], checksum = 0;
  hjt_circle circles[8];
  for (int k = 0; k < 2000; ++k) {
    const double y = 0.002 * k, angle = o.delta_max * std::sin(0.05 * k);
    const double pose[3] = {0, y, M_PI / 2};
    // A wall of hits 2 m ahead of a moving vehicle: obstacles are created, refitted, cleared.
    hjt_automaton_measure(a, 0.02 * k, pose, angle, 2.0, (k / 300) % 2 == 0);
    hjt_event e;
    while (hjt_automaton_poll(a, &e)) checksum += e.time;
    checksum += hjt_automaton_waypoint(a, pose, 0.9, w);
    checksum += hjt_automaton_penalties(a, circles, 8);
  }
  g_counting = false;
  CHECK(checksum > 0);
  CHECK(g_allocations.load() == 0);
  hjt_automaton_destroy(a);
}
