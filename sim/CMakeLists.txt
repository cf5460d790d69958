# hjtab::sim — closed-loop simulation: plants, disturbances, range finder, the runtime's automaton and
# controller per vehicle, leader-follower formations, scenario files. Sources are globbed.
file(GLOB_RECURSE HJTAB_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(HJTAB_SIM_SOURCES)
  find_package(tomlplusplus CONFIG REQUIRED)
  add_library(hjtab_sim ${HJTAB_SIM_SOURCES})
  target_include_directories(hjtab_sim PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(hjtab_sim PUBLIC hjtab::runtime hjtab::hjb hjtab::tables
    PRIVATE hjtab::formats tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
  target_compile_definitions(hjtab_sim PRIVATE
    HJTAB_SIM_PLOT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/plot.py")
  set_target_properties(hjtab_sim PROPERTIES EXPORT_NAME sim)
  hjtab_warnings(hjtab_sim)
  add_library(hjtab::sim ALIAS hjtab_sim)
endif()
