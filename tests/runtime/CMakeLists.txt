hjtab_add_test(test_runtime SOURCES xxh64_test.cpp open_test.cpp value_test.cpp geometry_test.cpp
  automaton_test.cpp
  LIBS hjtab::runtime hjtab::formats ${XXHASH_LIBRARY})
target_include_directories(test_runtime PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src ${XXHASH_INCLUDE_DIR})

# Controller tests build clouds with hjb's generator (offline side) and fly them with the runtime.
if(TARGET hjtab::hjb)
  hjtab_add_test(test_runtime_controller SOURCES controller_test.cpp closed_loop_test.cpp closed_loop_solved_test.cpp
    attainable_test.cpp
    ras_switch_test.cpp
    cloud_drift_test.cpp
    LIBS hjtab::runtime hjtab::formats hjtab::hjb)
  # The fast scan against a reference, on raw and compressed tables (internal entry points).
  if(TARGET hjtab::compress)
    hjtab_add_test(test_runtime_fast_scan SOURCES fast_scan_test.cpp
      LIBS hjtab::runtime hjtab::formats hjtab::hjb hjtab::compress hjtab::runtime_testing)
    target_include_directories(test_runtime_fast_scan PRIVATE ${PROJECT_SOURCE_DIR}/runtime/src)
  endif()
  # Its own executable: it replaces malloc to count allocations.
  hjtab_add_test(test_runtime_alloc SOURCES alloc_test.cpp LIBS hjtab::runtime hjtab::formats hjtab::hjb)
  if(TARGET hjtab::compress)
    target_link_libraries(test_runtime_alloc PRIVATE hjtab::compress)
    target_compile_definitions(test_runtime_alloc PRIVATE HJTAB_TEST_COMPRESS)
  endif()
endif()

# Hostile files with valid checksums (issue 23), crafted from the writer's and encoders' output.
if(TARGET hjtab::compress)
  hjtab_add_test(test_runtime_hostile SOURCES hostile_open_test.cpp hostile_sweep_test.cpp
    LIBS hjtab::runtime hjtab::formats hjtab::compress ${XXHASH_LIBRARY})
  target_include_directories(test_runtime_hostile PRIVATE ${XXHASH_INCLUDE_DIR})
endif()

# The embedded example users copy, built against this tree's runtime (C99, the project's C
# warnings) and run by embedded_example_test.cpp on a good table and on unusable clouds.
add_executable(hjtab_embedded_example ${PROJECT_SOURCE_DIR}/examples/embedded/main.c)
set_target_properties(hjtab_embedded_example PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_link_libraries(hjtab_embedded_example PRIVATE hjtab::runtime m)
hjtab_c_warnings(hjtab_embedded_example)

# Issue 23: huge coordinates, the shared cache under SCHED_FIFO threads, status texts, the
# embedded example.
if(TARGET hjtab::hjb AND TARGET hjtab::compress)
  hjtab_add_test(test_runtime_reliability SOURCES huge_coordinate_test.cpp shared_cache_rt_test.cpp
    status_message_test.cpp embedded_example_test.cpp
    LIBS hjtab::runtime hjtab::formats hjtab::hjb hjtab::compress)
  target_compile_definitions(test_runtime_reliability PRIVATE
    HJTAB_EMBEDDED_EXAMPLE="$<TARGET_FILE:hjtab_embedded_example>")
  add_dependencies(test_runtime_reliability hjtab_embedded_example)
endif()

# Issue 20 item 3: the Proposition 1 study (hjb/report/closed_loop) flown with the runtime controller.
if(TARGET hjtab::hjb)
  hjtab_add_test(test_runtime_prop1 SOURCES prop1_closed_loop_test.cpp
    LIBS hjtab::runtime hjtab::formats hjtab::hjb)
endif()

# Issue 19 items 6-7: 6-D multilinear / simplex queries and the 6-D auv3dof step against references.
if(TARGET hjtab::hjb AND TARGET hjtab::compress)
  hjtab_add_test(test_runtime_six_d SOURCES six_d_query_test.cpp
    LIBS hjtab::runtime hjtab::formats hjtab::hjb hjtab::compress)
endif()
