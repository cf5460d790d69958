# Google Benchmark programs and comparison harnesses (results go to docs/benchmarks.md with the
# machine and the command). hjtab_benchmark(name LIBS ...) adds name.cpp when its libraries exist.
function(hjtab_benchmark name)
  cmake_parse_arguments(B "" "" "LIBS;SOURCES" ${ARGN})
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
    return()
  endif()
  foreach(lib ${B_LIBS})
    if(lib MATCHES "^hjtab::" AND NOT TARGET ${lib})
      return()
    endif()
  endforeach()
  add_executable(${name} ${name}.cpp ${B_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${B_LIBS})
endfunction()

hjtab_benchmark(sl_benchmark LIBS hjtab::hjb benchmark::benchmark)
hjtab_benchmark(sl_order2_benchmark LIBS hjtab::hjb benchmark::benchmark)
hjtab_benchmark(levelset_benchmark LIBS hjtab::hjb benchmark::benchmark)
hjtab_benchmark(formats_benchmark LIBS hjtab::formats benchmark::benchmark)
hjtab_benchmark(make_fields LIBS hjtab::formats)
hjtab_benchmark(compress_benchmark LIBS hjtab::compress hjtab::formats benchmark::benchmark)

# AS-MPC step latency, with the IPOPT NMPC baseline when coinor-libipopt-dev is installed.
hjtab_benchmark(controller_benchmark LIBS benchmark::benchmark hjtab::runtime hjtab::formats hjtab::hjb hjtab::compress)
if(TARGET controller_benchmark)
  target_link_libraries(controller_benchmark PRIVATE hjtab::runtime_testing)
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

# hjtab report: Hausdorff distances (k-d tree vs all pairs) and an attainable-set study row.
hjtab_benchmark(report_benchmark LIBS hjtab::hjb benchmark::benchmark)

# Closed-loop AS-MPC on compressed tables (tile decodes included) versus raw (issue 6).
hjtab_benchmark(compress_closed_loop_benchmark LIBS benchmark::benchmark hjtab::runtime hjtab::formats hjtab::hjb hjtab::compress)
if(TARGET compress_closed_loop_benchmark)
  target_link_libraries(compress_closed_loop_benchmark PRIVATE hjtab::runtime_testing)
endif()

# Size study of per-heading-slab TILED streams (docs/compression.md, "Limits"); uses compress/ and
# runtime/ internals.
if(TARGET hjtab::compress AND TARGET hjtab::formats)
  add_executable(tiled_slab_study compare/tiled_slab_study.cpp)
  target_include_directories(tiled_slab_study PRIVATE ${PROJECT_SOURCE_DIR}/compress/src)
  target_link_libraries(tiled_slab_study PRIVATE hjtab::compress hjtab::formats hjtab::coding)
endif()

# 6-D queries (multilinear vs simplex), the 6-D auv3dof step and the refined-solve error study
# (issue 19 items 6-7; docs/benchmarks.md "6-D queries and steps").
hjtab_benchmark(six_d_benchmark LIBS hjtab::runtime hjtab::formats hjtab::hjb)
