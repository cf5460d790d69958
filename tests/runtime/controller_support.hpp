// Test fixtures for the controller: closed-form tables written with a CLOUD section, plants.
#pragma once
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <functional>
#include <vector>

#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjb/cloud.hpp"
#include "hjtab/hjtab.h"
#include "support/temp_dir.hpp"

namespace hjtab::test {

inline Table table_of(const Grid& g, const std::function<double(const double*)>& f) {
  std::vector<double> v(g.size());
  std::vector<double> x(g.ndim());
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.node_coordinates(i, x);
    v[i] = f(x.data());
  }
  return Table(g, std::move(v));
}

// Writes `set` plus one CLOUD section per entry of `clouds`.
inline void write_with_clouds(const std::filesystem::path& path, const TableSet& set,
                              const std::vector<std::vector<unsigned char>>& clouds,
                              formats::ValueType type = formats::ValueType::kFloat64) {
  auto sections = formats::table_set_sections(set, {type, "test"});
  for (const auto& c : clouds) {
    formats::HjtSection s;
    s.type = HJT_SECTION_CLOUD;
    s.codec = HJT_CODEC_NONE;
    s.payload = c;
    sections.push_back(std::move(s));
  }
  formats::write_container(path, sections);
}

// A unicycle-like pose table: time to turn toward the target disk and drive there (an upper
// bound of the minimum time when the vehicle may stop, vmin = 0).
inline double turn_then_go(const double* x, double tx, double ty, double r, double vmax, double wmax) {
  const double dx = tx - x[0], dy = ty - x[1];
  const double rho = std::hypot(dx, dy);
  if (rho <= r) return 0.0;
  const double err = std::abs(std::remainder(std::atan2(dy, dx) - x[2], 2 * M_PI));
  return (rho - r) / vmax + err / wmax;
}

struct Handle {
  hjt_table* table = nullptr;
  hjt_controller* ctrl = nullptr;
  ~Handle() {
    hjt_controller_destroy(ctrl);
    hjt_close(table);
  }
};

// Opens a table and a controller on it; both must succeed.
inline Handle open_controller(const std::filesystem::path& path,
                              const hjt_controller_options* o = nullptr) {
  Handle h;
  hjt_status st;
  h.table = hjt_open(path.c_str(), &st);
  REQUIRE(st == HJT_OK);
  h.ctrl = hjt_controller_create(h.table, o, &st);
  REQUIRE(st == HJT_OK);
  return h;
}

}  // namespace hjtab::test
