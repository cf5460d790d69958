// hjt -> every format -> hjt is bit-exact for float64; corrupt and truncated inputs of every
// reader give an hjtab::Error naming the file, and a failed write leaves no output behind.
#include <catch2/catch.hpp>

#include "hjtab/error.hpp"
#include "hjtab/formats/convert.hpp"
#include "sample_set.hpp"
#include "support/temp_dir.hpp"

using namespace hjtab;

namespace {
const char* kExtensions[] = {".npz", ".h5", ".mat", ".xml", ".txt", ".bin"};

std::size_t entries(const std::filesystem::path& d) {
  return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(d), {}));
}

// Reads `path` expecting an hjtab::Error whose message names it; returns the message.
std::string read_error(const std::filesystem::path& path, const formats::ConvertOptions& o = {}) {
  try {
    formats::read_table_set(path, o);
  } catch (const Error& e) {
    const std::string msg = e.what();
    CHECK_THAT(msg, Catch::Contains(path.string()));
    return msg;
  }
  return "";
}
}  // namespace

TEST_CASE("hjt -> each format -> hjt is bit-exact for float64", "[formats][convert]") {
  test::TempDir dir;
  const TableSet a = test::sample_set(7, 3);
  formats::write_table_set(dir / "a.hjt", a);
  const TableSet from_hjt = formats::read_table_set(dir / "a.hjt");
  for (const char* ext : kExtensions) {
    INFO(ext);
    const auto mid = dir / (std::string("m") + ext);
    formats::write_table_set(mid, from_hjt);
    const auto back = dir / (std::string("back") + ext + ".hjt");
    formats::write_table_set(back, formats::read_table_set(mid));
    CHECK(test::same_bits(formats::read_table_set(back), a));
  }
  formats::ConvertOptions v73;
  v73.mat_version = formats::MatVersion::kV73;
  formats::write_table_set(dir / "v73.mat", a, v73);
  CHECK(test::same_bits(formats::read_table_set(dir / "v73.mat"), a));
  formats::ConvertOptions h5z;
  h5z.compression = 6;
  formats::write_table_set(dir / "z.h5", a, h5z);
  formats::write_table_set(dir / "z.npz", a, h5z);
  CHECK(test::same_bits(formats::read_table_set(dir / "z.h5"), a));
  CHECK(test::same_bits(formats::read_table_set(dir / "z.npz"), a));
  formats::ConvertOptions one;
  one.situation = 2;
  formats::write_table_set(dir / "s2.npy", a, one);
  const TableSet s2 = formats::read_table_set(dir / "s2.npy");
  REQUIRE(s2.size() == 1);
  CHECK(s2.parameters(0) == a.parameters(2));
  CHECK(std::memcmp(s2.table(0).values.data(), a.table(2).values.data(), a.grid().size() * 8) == 0);
}

TEST_CASE("float32 output rounds each value once", "[formats][convert]") {
  test::TempDir dir;
  const TableSet a = test::sample_set(8, 2);
  formats::ConvertOptions f32;
  f32.value_type = formats::ValueType::kFloat32;
  for (const char* ext : {".npz", ".h5"}) {
    formats::write_table_set(dir / (std::string("f") + ext), a, f32);
    const TableSet b = formats::read_table_set(dir / (std::string("f") + ext));
    for (std::size_t i = 0; i < a.grid().size(); ++i)
      REQUIRE(b.table(1).values[i] == static_cast<double>(static_cast<float>(a.table(1).values[i])));
  }
}

TEST_CASE("a failed write leaves no output and no temporary", "[formats][convert]") {
  test::TempDir dir;
  TableSet a = test::sample_set(9, 2);
  a.metadata_json = "{not json";
  for (const char* ext : kExtensions) {
    INFO(ext);
    CHECK_THROWS_AS(formats::write_table_set(dir / (std::string("x") + ext), a), Error);
  }
  CHECK_THROWS_WITH(formats::write_table_set(dir / "x.npy", test::sample_set(9, 2)), Catch::Contains("one situation"));
  CHECK_THROWS_WITH(formats::write_table_set(dir / "x.csv", a), Catch::Contains("unknown extension '.csv'"));
  CHECK(entries(dir.path()) == 0);
}

TEST_CASE("truncated and corrupted inputs of every reader give named errors", "[formats][convert]") {
  test::TempDir dir;
  const TableSet a = test::sample_set(10, 2);
  std::vector<std::string> names = {"c.hjt", "c.npz", "c.h5", "c.mat", "c.xml", "c.txt", "c.bin"};
  formats::write_table_set(dir / "c.hjt", a);
  for (std::size_t k = 1; k < names.size(); ++k) formats::write_table_set(dir / names[k], a);
  formats::write_table_set(dir / "c.npy", test::sample_set(10, 1));
  names.push_back("c.npy");
  formats::ConvertOptions v73;
  v73.mat_version = formats::MatVersion::kV73;
  formats::write_table_set(dir / "d.mat", a, v73);
  names.push_back("d.mat");
  std::size_t errors = 0, cases = 0;
  for (const auto& name : names) {
    INFO(name);
    const auto bytes = test::read_bytes(dir / name);
    REQUIRE(bytes.size() > 64);
    const auto bad = dir / ("bad" + std::filesystem::path(name).extension().string());
    if (name == "c.npy") std::filesystem::copy_file(dir / "c.npy.json", dir / "bad.npy.json");
    // The last 2 bytes of the text archives are the end tag / newline after the end marker.
    const std::size_t last = name == "c.xml" || name == "c.txt" ? bytes.size() - 3 : bytes.size() - 1;
    for (std::size_t len : {std::size_t{0}, std::size_t{7}, bytes.size() / 3, bytes.size() / 2, last}) {
      test::write_bytes(bad, {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(len)});
      ++cases;
      INFO("truncated to " << len << " of " << bytes.size());
      const bool refused = !read_error(bad).empty();
      CHECK(refused);
      if (refused) ++errors;
    }
  }
  CHECK(errors == cases);  // every truncation of every format is refused
  // Byte flips where the reader checks content (hjt checksums, npy header, zip CRC, archives).
  for (const auto& name : {"c.hjt", "c.npz", "c.xml", "c.txt", "c.bin", "c.npy"}) {
    INFO(name);
    const auto bytes = test::read_bytes(dir / name);
    const auto bad = dir / (std::string("flip") + std::filesystem::path(name).extension().string());
    if (std::string(name) == "c.npy") std::filesystem::copy_file(dir / "c.npy.json", dir / "flip.npy.json");
    for (std::size_t at : {std::size_t{3}, std::size_t{9}, std::size_t{40}, bytes.size() / 2, bytes.size() * 3 / 4}) {
      auto b = bytes;
      b[at] ^= 0x5A;
      test::write_bytes(bad, b);
      INFO("flipped byte " << at << " of " << bytes.size());
      try {
        const TableSet r = formats::read_table_set(bad);
        // Accepted flips hit bytes without a checksum (npy/archive text, zip metadata); .hjt has none.
        CHECK(std::string(name) != "c.hjt");
        CHECK(r.size() == (std::string(name) == "c.npy" ? 1u : a.size()));
      } catch (const Error& e) {
        CHECK_THAT(std::string(e.what()), Catch::Contains(bad.string()));
      }
    }
  }
  CHECK_THAT(read_error(dir / "missing.h5"), Catch::Contains("no such file"));
  CHECK_THAT(read_error(dir / "c.npz", [] { formats::ConvertOptions o; o.variable = "nope"; return o; }()),
             Catch::Contains("no array named 'nope'"));
  CHECK_THAT(read_error(dir / "c.mat", [] { formats::ConvertOptions o; o.variable = "nope"; return o; }()),
             Catch::Contains("variable 'nope'"));
}
