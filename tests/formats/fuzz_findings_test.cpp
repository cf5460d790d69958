// Inputs fuzz_mat and fuzz_h5 found (tests/fuzz/findings.md): each is refused with its reason,
// before matio or libhdf5 allocate what the file declares or dereference what it left null.
#include <catch2/catch.hpp>
#include <string>

#include "hjtab/error.hpp"
#include "hjtab/formats/hdf5.hpp"
#include "hjtab/formats/mat.hpp"

namespace {

std::string corpus(const std::string& name) {
  return std::string(HJTAB_SOURCE_DIR) + "/tests/fuzz/corpus/" + name;
}

constexpr std::uint64_t kLimit = std::uint64_t{1} << 30;

}  // namespace

TEST_CASE("hostile .mat files found by fuzz_mat are refused with their reason",
          "[formats][fuzz_findings]") {
  using hjtab::formats::read_mat;
  // segfaulted in Mat_VarGetStructFieldByName (null field names)
  CHECK_THROWS_WITH(read_mat(corpus("mat/g_struct_null_fields_compressed.mat"), "data", kLimit),
                    Catch::Contains("variable 'g' is a struct whose fields matio could not read"));
  // 34 s and 933 MB inside matio before a refusal
  CHECK_THROWS_WITH(read_mat(corpus("mat/g_struct_without_fields.mat"), "data", kLimit),
                    Catch::Contains("variable 'g' is not a 1 x 1 struct"));
  // 25 M declared values, 24 stored: converted to a 201 MB file of zeros with exit 0
  CHECK_THROWS_WITH(read_mat(corpus("mat/dims_beyond_data.mat"), "data", kLimit),
                    Catch::Contains("declares 2 x 3 x 4194308 values, more than the 328 the "
                                    "file's elements can hold"));
  // the writers' seeds still read
  CHECK(read_mat(corpus("mat/v5.mat"), "data", kLimit).size() == 2);
  CHECK(read_mat(corpus("mat/v5z.mat"), "data", kLimit).size() == 2);
}

TEST_CASE("hostile .h5 files found by fuzz_h5 are refused before H5Dread",
          "[formats][fuzz_findings]") {
  using hjtab::formats::read_h5;
  // 2^40-value dataspaces from 15 KB: an operator new of terabytes
  CHECK_THROWS_WITH(read_h5(corpus("h5/dims_2_8tb_from_15kb.h5"), "", kLimit),
                    Catch::Contains("more than the memory limit of 1 GiB (--max-memory)"));
  CHECK_THROWS_WITH(read_h5(corpus("h5/dims_3_1tb_from_15kb.h5"), "", kLimit),
                    Catch::Contains("more than the memory limit of 1 GiB (--max-memory)"));
  // rank-3 chunks on a rank-2 dataset: libhdf5 inflated 7 GB
  CHECK_THROWS_WITH(read_h5(corpus("h5/bomb_7gb_from_15kb.h5"), "", kLimit),
                    Catch::Contains("dataset 'situation_0' has chunks of rank 3, its data rank 2"));
  // a grid_n of a hostile float layout: read as ~1e79 and cast to long long (UB)
  CHECK_THROWS_WITH(read_h5(corpus("h5/grid_n_8e78.h5"), "", kLimit),
                    Catch::Contains("attribute 'grid_n' is not an IEEE float or whole-byte "
                                    "integer"));
  // chunks of 524292 along a 4-node axis: libhdf5 read past its buffer (ASan SEGV in H5Dread)
  CHECK_THROWS_WITH(read_h5(corpus("h5/chunk_wider_than_data.h5"), "", kLimit),
                    Catch::Contains("has chunks of 524292 along axis 2, wider than its 4 nodes"));
  // a compact dataset with no data bytes: H5Dread copied from a null buffer (ASan SEGV)
  CHECK_THROWS_WITH(read_h5(corpus("h5/compact_without_data.h5"), "", kLimit),
                    Catch::Contains("dataset 'situation_1' is compact with 0 bytes of data for 36 values"));
  CHECK(read_h5(corpus("h5/plain.h5"), "", kLimit).size() >= 1);
  CHECK(read_h5(corpus("h5/deflate.h5"), "", kLimit).size() >= 1);
}
