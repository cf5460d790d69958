# Google Benchmark programs (results go to docs/benchmarks.md with machine and command).

if(TARGET hjtab_hjb)
  add_executable(sl_benchmark sl_benchmark.cpp)
  target_link_libraries(sl_benchmark PRIVATE hjtab::hjb benchmark::benchmark)
endif()
