# hjtab::runtime — the onboard library: C API, no dependency beyond libc/libm, no exceptions, no RTTI.
# Optional: hjt_value on ZFP-coded tables through libzfp (docs/compression.md). OFF keeps the
# runtime dependency-free; ZFP tables then open but answer HJT_ERR_CODEC.
option(HJTAB_RUNTIME_ZFP "runtime decodes ZFP-coded tables through libzfp" OFF)
if(HJTAB_RUNTIME_ZFP)
  find_package(zfp CONFIG REQUIRED)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/shared/HjtabCoding.cmake)

# src/ by concern: table/ (open, queries, cache), codec/ (decoders), controller/ (AS-MPC step,
# scan kernels in controller/scan3/), geometry/ (obstacles, automaton). The decoders in codec/ are
# compiled with hjtab::coding (its floating-point rule); the rest as usual.
file(GLOB_RECURSE HJTAB_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE HJTAB_RUNTIME_CODEC_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/codec/*.cpp)
list(REMOVE_ITEM HJTAB_RUNTIME_SOURCES ${HJTAB_RUNTIME_CODEC_SOURCES})

# The simplex scan's block loops select between computed values; without trapping math GCC
# if-converts and vectorises them (nothing in the runtime reads the FP exception flags).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/controller/scan_simplex.cpp PROPERTIES
  COMPILE_OPTIONS -fno-trapping-math)

# The settings every runtime object shares (the library and its codec objects).
function(hjtab_runtime_settings name)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
    ${CMAKE_CURRENT_SOURCE_DIR}/shared/include)
  target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti)
  if(HJTAB_RUNTIME_ZFP)
    target_link_libraries(${name} PRIVATE zfp::zfp)
    target_compile_definitions(${name} PUBLIC HJTAB_RUNTIME_ZFP=1)
  endif()
  hjtab_warnings(${name})
endfunction()

function(hjtab_runtime_target name kind)
  # The codec objects go in by their objects, not a link, so the export set needs no coding target.
  add_library(${name}_codec OBJECT ${HJTAB_RUNTIME_CODEC_SOURCES})
  hjtab_runtime_settings(${name}_codec)
  target_link_libraries(${name}_codec PRIVATE hjtab_coding)
  if(kind STREQUAL "SHARED")
    set_target_properties(${name}_codec PROPERTIES POSITION_INDEPENDENT_CODE ON)
  endif()
  set_target_properties(${name}_codec PROPERTIES VISIBILITY_INLINES_HIDDEN ON)
  add_library(${name} ${kind} ${HJTAB_RUNTIME_SOURCES} $<TARGET_OBJECTS:${name}_codec>)
  hjtab_runtime_settings(${name})
  target_link_libraries(${name} PRIVATE m)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME hjtab_runtime VISIBILITY_INLINES_HIDDEN ON)
endfunction()

hjtab_runtime_target(hjtab_runtime STATIC)
hjtab_runtime_target(hjtab_runtime_shared SHARED)
set_target_properties(hjtab_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(hjtab_runtime_shared PROPERTIES EXPORT_NAME runtime_shared
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
add_library(hjtab::runtime ALIAS hjtab_runtime)
add_library(hjtab::runtime_shared ALIAS hjtab_runtime_shared)

# hjtab::runtime_testing: test and benchmark support (a process-wide tile-decode counter, the scan
# kernel switch), kept out of the onboard library. Not installed.
add_library(hjtab_runtime_testing STATIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/runtime_testing.cpp)
target_include_directories(hjtab_runtime_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hjtab_runtime_testing PUBLIC hjtab_runtime)
hjtab_warnings(hjtab_runtime_testing)
add_library(hjtab::runtime_testing ALIAS hjtab_runtime_testing)
