// Compressed test tables through a file: random access (the runtime's full decode equals `back`,
// node queries through the tile cache return the decoded nodes, off-grid queries equal
// interpolating the decode and stay within tol of the raw table), and payloads hjt_open refuses.
#pragma once
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjtab.h"
#include "support/compressed_file.hpp"
#include "support/temp_dir.hpp"

namespace hjtab::test {

inline void check_random_access(const Table& t, const compress::Encoded& e,
                                const std::vector<double>& back, double tol,
                                std::size_t node_stride, int points, std::uint64_t seed) {
  TempDir dir;
  write_compressed(dir / "c.hjt", t, e);
  const auto table = formats::open_hjt(dir / "c.hjt");
  std::vector<double> full(hjt_node_count(table.get()));
  REQUIRE(hjt_decode_values(table.get(), 0, full.data(), full.size()) == HJT_OK);
  CHECK(full == back);
  std::vector<double> x(3);
  double node_worst = 0.0;
  for (std::size_t i = 0; i < t.grid.size(); i += node_stride) {
    t.grid.node_coordinates(i, x);
    double v;
    REQUIRE(hjt_value(table.get(), 0, x.data(), &v) == HJT_OK);
    node_worst = std::max(node_worst, std::fabs(v - full[i]));
  }
  CHECK(node_worst < 1e-12);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-5.0, 5.0), uth(-4.0, 4.0);
  double worst = 0.0, raw_worst = 0.0;
  for (int i = 0; i < points; ++i) {
    x = {ux(rng), ux(rng), uth(rng)};
    double v;
    REQUIRE(hjt_value(table.get(), 0, x.data(), &v) == HJT_OK);
    worst = std::max(worst, std::fabs(v - t.grid.interpolate(full, x)));
    raw_worst = std::max(raw_worst, std::fabs(v - t(x)));
  }
  CHECK(worst < 1e-12);
  CHECK(raw_worst <= tol * (1 + 1e-12) + 1e-12);  // multilinear weights: a convex combination
}

// Writes t with payload e to `file` and requires hjt_open to refuse it as a layout error whose
// message contains `why`.
inline void check_refused_at_open(const std::filesystem::path& file, const Table& t,
                                  const compress::Encoded& e, const char* why) {
  write_compressed(file, t, e);
  hjt_status st = HJT_OK;
  char detail[256] = {};
  hjt_table* bad = hjt_open_ex(file.c_str(), &st, detail, sizeof detail);
  CHECK(bad == nullptr);
  CHECK(st == HJT_ERR_LAYOUT);
  CHECK_THAT(std::string(detail), Catch::Contains(why));
  hjt_close(bad);
}

}  // namespace hjtab::test
