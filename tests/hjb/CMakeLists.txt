# hjb tests: every *_test.cpp in this folder (models, semi-Lagrangian solver, level-set solver).
file(GLOB HJTAB_HJB_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
hjtab_add_test(test_hjb SOURCES ${HJTAB_HJB_TESTS} LIBS hjtab::hjb hjtab::formats
  nlohmann_json::nlohmann_json)
add_dependencies(test_hjb hjtab)
