# hjb tests: the semi-Lagrangian solver and models (every *_test.cpp but levelset_*), and the
# level-set solver in its own executable so the two build in parallel.
file(GLOB HJTAB_HJB_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER HJTAB_HJB_TESTS EXCLUDE REGEX "/levelset_[^/]*$")
hjtab_add_test(test_hjb SOURCES ${HJTAB_HJB_TESTS} LIBS hjtab::hjb hjtab::formats
  nlohmann_json::nlohmann_json)
add_dependencies(test_hjb hjtab)
file(GLOB HJTAB_LEVELSET_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/levelset_*_test.cpp)
hjtab_add_test(test_hjb_levelset SOURCES ${HJTAB_LEVELSET_TESTS} LIBS hjtab::hjb)
