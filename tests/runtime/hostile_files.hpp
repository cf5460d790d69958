// Files for the hostile-open tests: one situation written by the project's writer (and encoder).
#pragma once
#include <cmath>
#include <cstring>
#include <vector>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "support/temp_dir.hpp"

namespace hjtab::test {

using Layout = compress::EncodeOptions::Layout;

inline Grid grid3() {
  return Grid({{"x", 0.0, 1.0, 9, false, "m"},
               {"y", -1.0, 1.0, 8, false, "m"},
               {"psi", 0.0, 6.0, 8, true, "rad"}});
}

inline std::vector<double> values_of(const Grid& g) {
  std::vector<double> v(g.size());
  std::vector<double> x(g.ndim());
  for (std::size_t i = 0; i < v.size(); ++i) {
    g.node_coordinates(i, x);
    v[i] = std::sin(3.0 * x[0]) + x[1] * x[1] + 0.3 * std::cos(x[2]);
  }
  return v;
}

enum class Kind { kRawF64, kTiledPlain, kTiledLayered, kBlockq, kTt, kRawCloud };

// A one-point TRANSLATE cloud of a 3-D state (header, alphabet, endpoints, cost, sequence).
inline std::vector<unsigned char> small_cloud() {
  hjt_cloud_header h{};
  h.state_dim = 3;
  h.control_dim = h.point_count = h.segment_count = h.alphabet_size = h.cloud_count = 1;
  h.flags = HJT_CLOUD_TRANSLATE;
  h.se2_axes[0] = h.se2_axes[1] = h.se2_axes[2] = -1;
  h.horizon = 0.1;
  std::vector<unsigned char> p(sizeof h + 8 + 3 * 8 + 8 + 8, 0);
  std::memcpy(p.data(), &h, sizeof h);
  const double alphabet = 1.0, end[3] = {0.05, -0.02, 0.1}, cost = 0.1;
  std::memcpy(p.data() + sizeof h, &alphabet, 8);
  std::memcpy(p.data() + sizeof h + 8, end, sizeof end);
  std::memcpy(p.data() + sizeof h + 32, &cost, 8);
  return p;
}

// A one-situation file written by the project's writer (and encoder, for the compressed kinds).
inline std::vector<unsigned char> file_of(Kind kind) {
  const Grid g = grid3();
  const std::vector<double> v = values_of(g);
  TableSet set(g, {});
  set.add({}, Table(g, v));
  auto sections = formats::table_set_sections(set);
  if (kind == Kind::kRawCloud)
    sections.push_back({HJT_SECTION_CLOUD, HJT_CODEC_NONE, HJT_NO_SITUATION, small_cloud(), 0});
  if (kind != Kind::kRawF64 && kind != Kind::kRawCloud) {
    compress::EncodeOptions o;
    o.tolerance = 1e-3;
    o.tile_shape = {4, 4, 4};
    o.codec = kind == Kind::kBlockq ? compress::Codec::kBlockq
              : kind == Kind::kTt   ? compress::Codec::kTt
                                    : compress::Codec::kTiled;
    o.tiled_layout = kind == Kind::kTiledLayered ? Layout::kLayered : Layout::kPlain;
    const compress::Encoded e = compress::encode(g, v, o);
    for (auto& s : sections)
      if (s.type == HJT_SECTION_VALUES) {
        s.codec = e.codec_id;
        s.payload = e.payload;
        s.decoded_length = v.size() * sizeof(double);
      }
  }
  test::TempDir dir;
  formats::write_container(dir / "t.hjt", sections);
  return test::read_bytes(dir / "t.hjt");
}

}  // namespace hjtab::test
