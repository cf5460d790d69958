# hjtab::pipeline — a build's orchestration below the CLI: plan -> solve situation -> store part
# -> assemble (checkpoints in OUT.parts/, --resume, --decompose), shared by the CLI, the MPI build
# and Python. The .hjt slab writing itself is in formats/ (hjt_slabs.hpp); no MPI here.
if(NOT TARGET hjtab_hjb)
  return()
endif()
file(GLOB HJTAB_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hjtab_pipeline ${HJTAB_PIPELINE_SOURCES})
target_include_directories(hjtab_pipeline PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hjtab_pipeline PUBLIC hjtab::hjb hjtab::formats
  PRIVATE nlohmann_json::nlohmann_json)
set_target_properties(hjtab_pipeline PROPERTIES EXPORT_NAME pipeline)
hjtab_warnings(hjtab_pipeline)
add_library(hjtab::pipeline ALIAS hjtab_pipeline)
