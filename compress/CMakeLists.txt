# hjtab::compress — error-bounded codecs with a verified L-infinity bound. Sources are globbed; one
# encoder file per codec, listed in the codec table (src/codec_table.cpp).
file(GLOB_RECURSE HJTAB_COMPRESS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(HJTAB_COMPRESS_SOURCES)
  find_package(Eigen3 3.4 CONFIG REQUIRED)
  find_package(zfp CONFIG REQUIRED)
  find_package(zstd CONFIG REQUIRED)
  # The TILED encoder (src/tiled/) predicts as the runtime decoder does, bit for bit: it is
  # compiled with hjtab::coding (the shared order, predictor and coder model, and no FMA).
  file(GLOB_RECURSE tiled_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/tiled/*.cpp)
  list(REMOVE_ITEM HJTAB_COMPRESS_SOURCES ${tiled_sources})
  add_library(hjtab_compress_tiled OBJECT ${tiled_sources})
  add_library(hjtab_compress ${HJTAB_COMPRESS_SOURCES} $<TARGET_OBJECTS:hjtab_compress_tiled>)
  foreach(t hjtab_compress hjtab_compress_tiled)
    target_include_directories(${t} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(${t} PUBLIC hjtab::tables PRIVATE Eigen3::Eigen zfp::zfp zstd::libzstd_shared
      nlohmann_json::nlohmann_json hjtab::runtime)
    hjtab_warnings(${t})
  endforeach()
  target_link_libraries(hjtab_compress_tiled PRIVATE hjtab::coding)
  set_target_properties(hjtab_compress PROPERTIES EXPORT_NAME compress)
  add_library(hjtab::compress ALIAS hjtab_compress)
endif()
