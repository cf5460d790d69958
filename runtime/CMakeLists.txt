# hjtab::runtime — the onboard library: C API, no dependency beyond libc/libm, no exceptions, no RTTI.
# Optional: hjt_value on ZFP-coded tables through libzfp (docs/compression.md). OFF keeps the
# runtime dependency-free; ZFP tables then open but answer HJT_ERR_CODEC.
option(HJTAB_RUNTIME_ZFP "runtime decodes ZFP-coded tables through libzfp" OFF)
if(HJTAB_RUNTIME_ZFP)
  find_package(zfp CONFIG REQUIRED)
endif()

file(GLOB HJTAB_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# The TILED decoder must repeat the encoder's float64 operations exactly: no fused multiply-add
# contraction (GCC contracts by default where the target has FMA: -march=native, ARM).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/codecs.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/tiled_decode.cpp ${CMAKE_CURRENT_SOURCE_DIR}/src/brick_decode.cpp
  PROPERTIES
  COMPILE_OPTIONS -ffp-contract=off)

function(hjtab_runtime_target name kind)
  add_library(${name} ${kind} ${HJTAB_RUNTIME_SOURCES})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti)
  target_link_libraries(${name} PRIVATE m)
  if(HJTAB_RUNTIME_ZFP)
    target_link_libraries(${name} PRIVATE zfp::zfp)
    target_compile_definitions(${name} PUBLIC HJTAB_RUNTIME_ZFP=1)
  endif()
  set_target_properties(${name} PROPERTIES OUTPUT_NAME hjtab_runtime VISIBILITY_INLINES_HIDDEN ON)
  hjtab_warnings(${name})
endfunction()

hjtab_runtime_target(hjtab_runtime STATIC)
hjtab_runtime_target(hjtab_runtime_shared SHARED)
set_target_properties(hjtab_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(hjtab_runtime_shared PROPERTIES EXPORT_NAME runtime_shared
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
add_library(hjtab::runtime ALIAS hjtab_runtime)
add_library(hjtab::runtime_shared ALIAS hjtab_runtime_shared)

# The simplex scan's block loops select between computed values; without trapping math GCC
# if-converts and vectorises them (nothing in the runtime reads the FP exception flags).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/scan_simplex.cpp PROPERTIES
  COMPILE_OPTIONS -fno-trapping-math)
