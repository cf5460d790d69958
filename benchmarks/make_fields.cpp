// Writes the closed-form benchmark tables (min-time with kinks, smooth) as raw .hjt files, until
// `hjtab build` tables exist: make_fields OUT_DIR [nx ny nheading].
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "hjtab/formats/hjt.hpp"
#include "support/fields.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: make_fields OUT_DIR [nx ny nheading]\n");
    return 1;
  }
  const std::filesystem::path dir = argv[1];
  const std::size_t nx = argc > 2 ? std::strtoul(argv[2], nullptr, 10) : 101;
  const std::size_t ny = argc > 3 ? std::strtoul(argv[3], nullptr, 10) : 101;
  const std::size_t nt = argc > 4 ? std::strtoul(argv[4], nullptr, 10) : 64;
  std::filesystem::create_directories(dir);
  const auto write = [&](const char* name, const hjtab::Table& t) {
    hjtab::formats::write_hjt(dir / (std::string(name) + ".hjt"), t);
    // The bare float64 values too, for the zfp and zstd command-line tools.
    std::ofstream raw(dir / (std::string(name) + ".f64"), std::ios::binary);
    raw.write(reinterpret_cast<const char*>(t.values.data()), static_cast<std::streamsize>(t.values.size() * sizeof(double)));
  };
  write("min_time", hjtab::test::min_time_field(nx, ny, nt));
  write("smooth", hjtab::test::smooth_field(nx, ny, nt));
  std::printf("wrote %s/{min_time,smooth}.hjt (%zux%zux%zu)\n", dir.c_str(), nx, ny, nt);
  return 0;
}
