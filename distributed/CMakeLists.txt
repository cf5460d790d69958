# hjtab::distributed — MPI: the situation work queue, the slab communicator of --decompose and
# the MPI-IO file the slab writer of formats/ writes.
# Built only when MPI is found (HJTAB_WITH_MPI); the CLI links it when the target exists.
file(GLOB HJTAB_DISTRIBUTED_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(hjtab_distributed ${HJTAB_DISTRIBUTED_SOURCES})
target_include_directories(hjtab_distributed PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hjtab_distributed PUBLIC hjtab::hjb hjtab::formats MPI::MPI_CXX)
set_target_properties(hjtab_distributed PROPERTIES EXPORT_NAME distributed)
hjtab_warnings(hjtab_distributed)
add_library(hjtab::distributed ALIAS hjtab_distributed)
