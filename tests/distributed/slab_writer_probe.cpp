// Run under mpiexec by mpi_build_test: every rank writes its slabs of a fixed TableSet with the
// MPI-IO slab writer, rank 0 also writes the same sections with write_container, for a cmp.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "hjtab/distributed/mpi.hpp"
#include "hjtab/formats/hjt_slabs.hpp"
#include "hjtab/pipeline/build.hpp"

using namespace hjtab;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: slab_writer_probe DIR float64|float32\n");
    return 2;
  }
  distributed::Session session;
  distributed::MpiSlabComm comm(session);
  const std::string dir = argv[1];
  const bool f32 = std::string(argv[2]) == "float32";
  // 7 x 5 x 4 nodes, the first axis periodic, three situations of distinct values.
  const Grid grid({Axis{"x", -1, 1, 7, true, "m"}, Axis{"y", 0, 2, 5, false, ""},
                   Axis{"psi", 0, 6.283185307179586, 4, true, "rad"}});
  TableSet set(grid, {"speed"});
  for (int k = 0; k < 3; ++k) {
    std::vector<double> v(grid.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.37 * static_cast<double>(i) + k);
    set.add({0.5 + k}, Table(grid, v, "{\"k\":" + std::to_string(k) + "}"));
  }
  set.metadata_json = "{\"probe\":true}";
  set.outside_slope = 0.25;
  const formats::HjtWriteOptions opt{f32 ? formats::ValueType::kFloat32 : formats::ValueType::kFloat64,
                                     "slab_writer_probe"};
  std::vector<formats::HjtSection> sections;
  if (comm.rank() == 0) {
    sections = formats::table_set_sections(set, opt);
    formats::write_container(dir + "/reference.hjt", sections);
    for (auto& s : sections)  // the same METADATA bytes (its timestamp) for both files
      if (s.type == HJT_SECTION_VALUES) s.payload.clear();
  }
  const hjb::SlabLayout l =
      hjb::partition_slabs(grid.axis(0).n, grid.stride(0), comm.rank(), comm.size(), true);
  const std::size_t first = l.begin * l.slab, count = l.owned() * l.slab;
  try {
    pipeline::CommRelay ranks(comm);
    formats::write_slab_container(
        ranks, [](const std::filesystem::path& p) { return distributed::open_slab_file(p.string()); },
        dir + "/slabs.hjt", sections, grid.size(), first, count,
        [&](std::size_t k, std::vector<unsigned char>& out, std::vector<unsigned char>&) {
          const double* v = set.table(k).values.data() + first;
          out.resize(count * (f32 ? sizeof(float) : sizeof(double)));
          for (std::size_t i = 0; i < count; ++i) {
            if (f32) {
              const auto f = static_cast<float>(v[i]);
              std::memcpy(out.data() + i * sizeof f, &f, sizeof f);
            } else {
              std::memcpy(out.data() + i * sizeof(double), v + i, sizeof(double));
            }
          }
        });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rank %d: %s\n", comm.rank(), e.what());
    session.abort(1);
  }
  std::printf("rank %d wrote nodes %zu..%zu\n", comm.rank(), first, first + count);
  return 0;
}
