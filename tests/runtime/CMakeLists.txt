hjtab_add_test(test_runtime SOURCES xxh64_test.cpp open_test.cpp value_test.cpp geometry_test.cpp
  automaton_test.cpp
  LIBS hjtab::runtime hjtab::formats ${XXHASH_LIBRARY})
target_include_directories(test_runtime PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src ${XXHASH_INCLUDE_DIR})

# Controller tests build clouds with hjb's generator (offline side) and fly them with the runtime.
if(TARGET hjtab::hjb)
  hjtab_add_test(test_runtime_controller SOURCES controller_test.cpp closed_loop_test.cpp closed_loop_solved_test.cpp
    attainable_test.cpp
    LIBS hjtab::runtime hjtab::formats hjtab::hjb)
  # Its own executable: it replaces malloc to count allocations.
  hjtab_add_test(test_runtime_alloc SOURCES alloc_test.cpp LIBS hjtab::runtime hjtab::formats hjtab::hjb)
endif()
