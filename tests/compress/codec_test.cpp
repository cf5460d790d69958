// Every codec at 1e-2, 1e-3, 1e-4 of the range on a kinked and a smooth field: the measured max
// error meets eps at every node and at 10^5 random off-grid points (through the runtime).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjtab.h"
#include "support/compressed_file.hpp"
#include "support/fields.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;
using namespace hjtab::test;

namespace {

// Max |interp(V') - interp(V)| at n random points (heading beyond its range exercises the wrap).
double off_grid_error(const Table& raw, const compress::Encoded& e, int n) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-5.0, 5.0), uth(-4.0, 4.0);
  double worst = 0.0;
  std::vector<double> x(3);
  if (compress::runtime_decodable(e.codec)) {
    TempDir dir;
    write_compressed(dir / "c.hjt", raw, e);
    const auto t = formats::open_hjt(dir / "c.hjt");
    for (int i = 0; i < n; ++i) {
      x = {ux(rng), ux(rng), uth(rng)};
      double v = 0.0;
      REQUIRE(hjt_value(t.get(), 0, x.data(), &v) == HJT_OK);
      worst = std::max(worst, std::fabs(v - raw(x)));
    }
  } else {
    const auto back = compress::decode(raw.grid, e.codec_id, e.payload);
    for (int i = 0; i < n; ++i) {
      x = {ux(rng), ux(rng), uth(rng)};
      worst = std::max(worst, std::fabs(raw.grid.interpolate(back, x) - raw(x)));
    }
  }
  return worst;
}

void check_bounds(int off_grid_points) {
  const Table kinked = min_time_field(25, 27, 16);
  const Table smooth = smooth_field(25, 27, 16);
  const auto codec = GENERATE(compress::Codec::kTiled, compress::Codec::kBlockq, compress::Codec::kTt,
                              compress::Codec::kZfp, compress::Codec::kLossless);
  const double rel = GENERATE(1e-2, 1e-3, 1e-4);
  for (const Table* table : {&kinked, &smooth}) {
    compress::EncodeOptions o;
    o.codec = codec;
    o.tolerance = rel * range_of(table->values);
    o.tile = 8;  // several tiles, clipped ones at the edges
    o.zfp_block = 8;
    const compress::Encoded e = compress::encode(table->grid, table->values, o);
    const double eps = codec == compress::Codec::kLossless ? 0.0 : o.tolerance;
    INFO(compress::codec_name(codec) << " rel " << rel << (table == &kinked ? " kinked" : " smooth") << " bytes "
                                     << e.payload.size() << " error " << e.max_error);
    const auto back = compress::decode(table->grid, e.codec_id, e.payload);
    double worst = 0.0;
    for (std::size_t i = 0; i < back.size(); ++i) worst = std::max(worst, std::fabs(back[i] - table->values[i]));
    CHECK(worst <= eps);
    CHECK(worst == e.max_error);
    CHECK(e.payload.size() < table->values.size() * sizeof(double));  // it does compress
    // Interpolation is a convex combination of node values, so the bound carries off the grid.
    CHECK(off_grid_error(*table, e, off_grid_points) <= eps * (1 + 1e-12) + 1e-12);
  }
}

}  // namespace

TEST_CASE("every codec meets its bound on nodes and 2x10^4 off-grid points", "[compress][codec]") {
  check_bounds(20000);
}

TEST_CASE("every codec meets its bound on nodes and 10^5 off-grid points", "[compress][codec][slow]") {
  check_bounds(100000);
}

TEST_CASE("auto picks the smallest runtime-decodable encoding", "[compress][codec]") {
  const Table t = min_time_field(25, 27, 16);
  compress::EncodeOptions o;
  o.tolerance = 1e-3 * range_of(t.values);
  o.tile = 16;
  const auto best = compress::encode(t.grid, t.values, o);
  CHECK(compress::runtime_decodable(best.codec));
  for (auto c : {compress::Codec::kTiled, compress::Codec::kBlockq, compress::Codec::kTt}) {
    o.codec = c;
    CHECK(best.payload.size() <= compress::encode(t.grid, t.values, o).payload.size());
  }
}

TEST_CASE("tiled reaches a high ratio on a smooth field, and rejects bad tolerances", "[compress][codec]") {
  const Table t = smooth_field(33, 33, 32);
  compress::EncodeOptions o;
  o.codec = compress::Codec::kTiled;
  o.tolerance = 1e-3 * range_of(t.values);
  const auto e = compress::encode(t.grid, t.values, o);
  const double ratio = static_cast<double>(t.values.size() * 8) / static_cast<double>(e.payload.size());
  INFO("ratio " << ratio);
  CHECK(ratio > 30.0);
  o.tolerance = 0.0;
  CHECK_THROWS_AS(compress::encode(t.grid, t.values, o), Error);
  o.tolerance = std::nan("");
  CHECK_THROWS_AS(compress::encode(t.grid, t.values, o), Error);
}
