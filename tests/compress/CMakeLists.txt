hjtab_add_test(test_compress SOURCES codec_test.cpp runtime_access_test.cpp tiled_test.cpp zfp_runtime_test.cpp
  tiled_decode_test.cpp tiled_layered_test.cpp tiled_huge_test.cpp nan_verify_test.cpp
  LIBS hjtab::compress hjtab::formats hjtab::runtime hjtab::coding)
# tiled_decode_test calls the runtime's internal tile decoders (runtime/src) directly.
target_include_directories(test_compress PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
