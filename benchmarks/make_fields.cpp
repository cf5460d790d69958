// Writes the closed-form benchmark tables (min-time with kinks, smooth) as raw .hjt files, until
// `hjtab build` tables exist: make_fields OUT_DIR [nx ny nheading].
#include <cstdio>
#include <cstdlib>
#include <filesystem>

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
  hjtab::formats::write_hjt(dir / "min_time.hjt", hjtab::test::min_time_field(nx, ny, nt));
  hjtab::formats::write_hjt(dir / "smooth.hjt", hjtab::test::smooth_field(nx, ny, nt));
  std::printf("wrote %s/{min_time,smooth}.hjt (%zux%zux%zu)\n", dir.c_str(), nx, ny, nt);
  return 0;
}
