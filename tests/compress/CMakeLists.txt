hjtab_add_test(test_compress SOURCES codec_test.cpp runtime_access_test.cpp tiled_test.cpp zfp_runtime_test.cpp
  LIBS hjtab::compress hjtab::formats hjtab::runtime)
