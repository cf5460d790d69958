# hjtab::compress — error-bounded codecs with a verified L-infinity bound. Sources are globbed.
file(GLOB_RECURSE HJTAB_COMPRESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(HJTAB_COMPRESS_SOURCES)
  find_package(Eigen3 3.4 CONFIG REQUIRED)
  find_package(zfp CONFIG REQUIRED)
  find_package(zstd CONFIG REQUIRED)
  # The TILED encoder's predictions must equal the runtime decoder's bit for bit (no FMA).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/tiled.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/tiled_layered.cpp PROPERTIES
    COMPILE_OPTIONS -ffp-contract=off)
  add_library(hjtab_compress ${HJTAB_COMPRESS_SOURCES})
  target_include_directories(hjtab_compress PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(hjtab_compress PUBLIC hjtab::tables PRIVATE Eigen3::Eigen zfp::zfp zstd::libzstd_shared
  nlohmann_json::nlohmann_json hjtab::runtime)
# The TILED encoder shares the runtime's coding order and range-coder model headers (one definition).
target_include_directories(hjtab_compress PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
  set_target_properties(hjtab_compress PROPERTIES EXPORT_NAME compress)
  hjtab_warnings(hjtab_compress)
  add_library(hjtab::compress ALIAS hjtab_compress)
endif()
