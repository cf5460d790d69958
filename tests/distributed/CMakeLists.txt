# MPI end-to-end tests of `mpiexec -n N hjtab build` (only when the distributed/ module is built).
# OpenMPI keeps some allocations until exit, so LeakSanitizer is off for them under ASan.
if(NOT TARGET hjtab_distributed)
  return()
endif()
# The slab writer of formats/ on its own, run under mpiexec by the test (a cmp against write_container).
add_executable(slab_writer_probe slab_writer_probe.cpp)
target_link_libraries(slab_writer_probe PRIVATE hjtab::formats hjtab::pipeline hjtab::distributed)
add_executable(test_distributed mpi_build_test.cpp)
target_link_libraries(test_distributed PRIVATE hjtab_catch_main hjtab::formats nlohmann_json::nlohmann_json)
target_include_directories(test_distributed PRIVATE ${PROJECT_SOURCE_DIR}/tests ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(test_distributed PRIVATE HJTAB_CLI_PATH="$<TARGET_FILE:hjtab>"
  HJTAB_MPIEXEC="${MPIEXEC_EXECUTABLE}" HJTAB_SLAB_PROBE="$<TARGET_FILE:slab_writer_probe>")
add_dependencies(test_distributed hjtab slab_writer_probe)
catch_discover_tests(test_distributed TEST_SPEC "~[slow]" PROPERTIES TIMEOUT 300
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0;OMP_NUM_THREADS=1")
