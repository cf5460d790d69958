# Google Benchmark programs (results go to docs/benchmarks.md with machine and command).
add_executable(formats_benchmark formats_benchmark.cpp)
target_link_libraries(formats_benchmark PRIVATE hjtab::formats benchmark::benchmark)
