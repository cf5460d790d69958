# Google Benchmark programs (results go to docs/benchmarks.md with machine and command).
add_executable(make_fields make_fields.cpp)
target_include_directories(make_fields PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(make_fields PRIVATE hjtab::formats)
if(TARGET hjtab_compress)
  add_executable(compress_benchmark compress_benchmark.cpp)
  target_include_directories(compress_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(compress_benchmark PRIVATE hjtab::compress hjtab::formats benchmark::benchmark)
endif()
