// Files for the hostile-open tests: one situation written by the project's writer (and encoder).
#pragma once
#include <cmath>
#include <vector>

#include "hjtab/compress/codec.hpp"
#include "hjtab/formats/hjt.hpp"
#include "hjtab/hjt_layout.h"
#include "support/temp_dir.hpp"

namespace hjtab::test {

using Layout = compress::EncodeOptions::Layout;

inline Grid grid3() {
  return Grid({{"x", 0.0, 1.0, 9, false, "m"}, {"y", -1.0, 1.0, 8, false, "m"},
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

enum class Kind { kRawF64, kTiledPlain, kTiledLayered, kBlockq, kTt };

// A one-situation file written by the project's writer (and encoder, for the compressed kinds).
inline std::vector<unsigned char> file_of(Kind kind) {
  const Grid g = grid3();
  const std::vector<double> v = values_of(g);
  TableSet set(g, {});
  set.add({}, Table(g, v));
  auto sections = formats::table_set_sections(set);
  if (kind != Kind::kRawF64) {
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
