# hjtab::hjb — offline solvers: models, problems, semi-Lagrangian value/policy iteration,
# level-set PDE solver, attainable-set clouds. Sources are globbed so each solver adds files only.
file(GLOB_RECURSE HJTAB_HJB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(HJTAB_HJB_SOURCES)
  find_package(Eigen3 3.4 CONFIG REQUIRED)
  find_package(OpenMP REQUIRED)
  find_package(SuiteSparse REQUIRED)
  find_package(tomlplusplus CONFIG REQUIRED)
  find_package(nanoflann CONFIG REQUIRED)  # k-d trees of the report's Hausdorff distances
  add_library(hjtab_hjb ${HJTAB_HJB_SOURCES})
  target_include_directories(hjtab_hjb PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_BINARY_DIR}/generated
    ${PROJECT_SOURCE_DIR}/runtime/include)  # the CLOUD layout header only (cloud.cpp writes it)
  target_link_libraries(hjtab_hjb PUBLIC hjtab::tables Eigen3::Eigen OpenMP::OpenMP_CXX
    PRIVATE SuiteSparse::umfpack tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
    nanoflann::nanoflann)
  set_target_properties(hjtab_hjb PROPERTIES EXPORT_NAME hjb)
  hjtab_warnings(hjtab_hjb)
  add_library(hjtab::hjb ALIAS hjtab_hjb)
  # Custom models (src/custom/): the compile cache's XXH3 hash and dlopen of the compiled model.
  target_include_directories(hjtab_hjb PRIVATE ${XXHASH_INCLUDE_DIR})
  target_link_libraries(hjtab_hjb PRIVATE ${XXHASH_LIBRARY} ${CMAKE_DL_LIBS})
endif()
