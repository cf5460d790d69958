# Google Benchmark programs (results go to docs/benchmarks.md with machine and command).

# AS-MPC step latency, with the IPOPT NMPC baseline when coinor-libipopt-dev is installed.
if(TARGET hjtab::hjb)
  add_executable(controller_benchmark controller_benchmark.cpp)
  target_link_libraries(controller_benchmark PRIVATE benchmark::benchmark hjtab::runtime hjtab::formats hjtab::hjb)
  target_include_directories(controller_benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
  endif()
  if(IPOPT_FOUND)
    target_sources(controller_benchmark PRIVATE compare/ipopt_nmpc.cpp)
    target_link_libraries(controller_benchmark PRIVATE PkgConfig::IPOPT)
    target_compile_definitions(controller_benchmark PRIVATE HJTAB_HAVE_IPOPT)
  endif()
endif()
