hjtab_add_test(test_runtime SOURCES xxh64_test.cpp open_test.cpp value_test.cpp geometry_test.cpp
  LIBS hjtab::runtime hjtab::formats ${XXHASH_LIBRARY})
target_include_directories(test_runtime PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src ${XXHASH_INCLUDE_DIR})
