// Verification is NaN-aware (issue 23, item 1): a decode that yields NaN at a node, a table that
// holds NaN, or a train whose error is NaN is refused with the node named, never measured as 0.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "hjtab/compress/codec.hpp"
#include "hjtab/error.hpp"
#include "hjtab/hjt_layout.h"

using namespace hjtab;
using namespace hjtab::compress;
using Catch::Matchers::Contains;

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

Grid grid() { return Grid({{"x", 0.0, 1.0, 6, false, ""}, {"y", 0.0, 1.0, 5, false, ""}}); }

std::vector<double> ramp(const Grid& g) {
  std::vector<double> v(g.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = 0.1 * static_cast<double>(i);
  return v;
}

}  // namespace

TEST_CASE("verify refuses a payload that decodes to NaN, naming the node", "[compress][nan]") {
  const Grid g = grid();
  const std::vector<double> v = ramp(g);
  std::vector<double> bad = v;
  bad[13] = kNan;  // node (2, 3): the decode of this payload has NaN there
  Encoded e;
  e.codec = Codec::kLossless;
  e.codec_id = HJT_CODEC_ZSTD;
  e.tolerance = 0.0;
  e.payload = encode_lossless(bad);
  CHECK_THROWS_WITH(verify(g, v, e),
                    "codec lossless: node 13 [2, 3] decodes to NaN (the table holds 1.300000); "
                    "refusing this encoding");
  // The same payload against its own (NaN) values: the NaN is in the table itself.
  CHECK_THROWS_WITH(verify(g, bad, e), Contains("node 13 [2, 3] holds NaN in the table itself"));
  // A clean payload still verifies, with the error measured.
  e.payload = encode_lossless(v);
  verify(g, v, e);
  CHECK(e.max_error == 0.0);
}

TEST_CASE("encode refuses non-finite values before any codec runs", "[compress][nan]") {
  const Grid g = grid();
  std::vector<double> v = ramp(g);
  v[7] = kNan;
  EncodeOptions o;
  o.tolerance = 1e-3;
  for (Codec c : {Codec::kAuto, Codec::kTiled, Codec::kBlockq, Codec::kTt, Codec::kZfp}) {
    o.codec = c;
    CHECK_THROWS_WITH(encode(g, v, o), "encode: node 7 [1, 2] holds nan, expected a finite value");
  }
  v[7] = -INFINITY;
  o.codec = Codec::kLossless;
  CHECK_THROWS_WITH(encode(g, v, o), "encode: node 7 [1, 2] holds -inf, expected a finite value");
}

TEST_CASE("the tensor train refuses a NaN error instead of accepting it", "[compress][nan]") {
  const Grid g = grid();
  std::vector<double> v = ramp(g);
  v[4] = kNan;  // every train of a NaN table has NaN errors, which std::max measured as 0
  std::string params;
  CHECK_THROWS_WITH(encode_tt(g, v, 1e-3, params),
                    "tt codec: even the untruncated train misses the tolerance");
}
