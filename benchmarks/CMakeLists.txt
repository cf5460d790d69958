# Google Benchmark programs (results go to docs/benchmarks.md with machine and command).

if(TARGET hjtab::hjb)
  add_executable(levelset_benchmark levelset_benchmark.cpp)
  target_link_libraries(levelset_benchmark PRIVATE hjtab::hjb benchmark::benchmark)
endif()
add_executable(formats_benchmark formats_benchmark.cpp)
target_link_libraries(formats_benchmark PRIVATE hjtab::formats benchmark::benchmark)
